"""An experiment's output folder: episodes.csv (one row per autonomous
aircraft per episode, appended and flushed as each episode ends), with
pilot-model aircraft (self_play humans:=K) humans.csv (one row per such
aircraft per episode: outcome and disturbance, HUMAN_COLUMNS), the
episodes/ folder (tracks CSV, LCM log, PNG per episode) and metrics.json
(aggregates with 95 % intervals). Re-opening a folder continues where a run
stopped: finished episodes are kept and skipped, an unfinished one is run
again from its start. interrupted.csv (INTERRUPTED_COLUMNS) lists each time
an episode was interrupted by a simulator restart and flown again."""

import collections
import csv
import glob
import json
import os
import time

import numpy as np

from sorts.experiments import metrics

COLUMNS = ["episode", "seed", "scenario", "planner", "agents", "aircraft", "runway", "entry", "outcome", "detail",
           "time_s", "steps", "closest_approach_m", "time_below_d_s", "reference_error_km",
           "reference_error_aligned_km", "decision_ms_median", "decision_ms_p95", "intent_fallbacks", "task", "exit"]
# Columns added since the first version, with what an older file meant by them.
ADDED_COLUMNS = {"task": "arrival", "exit": ""}
NUMERIC = {"time_s", "closest_approach_m", "time_below_d_s", "reference_error_km", "reference_error_aligned_km",
           "decision_ms_median", "decision_ms_p95"}
INTEGER = {"episode", "seed", "agents", "aircraft", "steps", "intent_fallbacks"}
HUMAN_COLUMNS = ["episode", "seed", "scenario", "planner", "agents", "aircraft", "profile", "runway", "entry", "route",
                 "outcome", "detail", "time_s", "distance_m", "closest_approach_m", "alone_outcome", "alone_time_s",
                 "alone_distance_m", "delay_s", "extra_distance_m", "go_arounds", "go_arounds_alone",
                 "go_arounds_caused"]
HUMAN_NUMERIC = {"time_s", "distance_m", "closest_approach_m", "alone_time_s", "alone_distance_m", "delay_s",
                 "extra_distance_m"}
HUMAN_INTEGER = {"episode", "seed", "agents", "aircraft", "go_arounds", "go_arounds_alone", "go_arounds_caused"}
INTERRUPTED_COLUMNS = ["episode", "attempt", "wall_time", "reason"]
# Arguments a resumed run must share with the one it continues, and what a
# folder written before an argument existed meant by it.
CONFIG_KEYS = {"agents": None, "planner": None, "seed": None, "scenario": None, "separation_m": None,
               "runway": None, "compass": None, "max_episode_s": None, "budget": None, "separation_margin_m": None,
               "humans": 0, "human_profile": "average", "decision_period_s": 10.0,
               "planner_config": "", "wind_kt": 0.0, "wind_from_deg": 0.0, "gust_kt": 0.0, "random_wind": False,
               "adsb": False, "departures": 0.0, "dynamics": "point_mass",
               "runway_margin_s": 0.0, "terrain_clearance_m": 0.0, "terrain_threshold_height_m": 0.0,
               "pattern_max_airspeed_kt": 0.0, "pattern_speed_radius_m": 3000.0,
               "field_crossing_above_pattern_m": 0.0,
               # Folders from before the key escaped straight on.
               "cornered_escape": "straight_on", "yield_risk_weight": 0.0, "decision_order": "independent",
               "root_move": "whole"}

# The package's own planner constants, as roslaunch's $(find sorts) names
# them in an installed workspace (config.json records "" for them).
INSTALLED_PLANNER_CONFIG = os.path.join("share", "sorts", "config", "planner.yaml")


def planner_config_name(path, package_file):
    """How config.json records the planners' constants file `path`: "" for
    the package's own (`package_file`, the config/planner.yaml the Python
    side reads, or its installed copy that roslaunch finds), else the file's
    absolute path. Folders written before the installed copy counted as the
    package's recorded its path; this reads them alike."""
    if not path:
        return ""
    real = os.path.realpath(path)
    if real == os.path.realpath(package_file) or real.endswith(os.sep + INSTALLED_PLANNER_CONFIG):
        return ""
    return real


def read_rows(path, columns, numeric, integer):
    """The parsed rows of a results CSV with exactly these columns; a file of
    another version or a mangled row is an error naming the file (and row)."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        older = [c for c in columns if c not in ADDED_COLUMNS] if columns is COLUMNS else None
        if older is not None and reader.fieldnames == older:   # written before departures: all arrivals
            try:
                return [dict(_parse(_whole(r, len(older)), numeric, integer), **ADDED_COLUMNS) for r in reader]
            except ValueError as e:
                raise ValueError("%s, row %d: %s (an edited or truncated results file; use another out folder "
                                 "or mend the row)" % (path, reader.line_num, e)) from None
        if reader.fieldnames != columns:
            raise ValueError("%s: columns %s are not this version's %s; use another out folder"
                             % (path, reader.fieldnames, columns))
        try:
            return [_parse(_whole(r, len(columns)), numeric, integer) for r in reader]
        except ValueError as e:
            raise ValueError("%s, row %d: %s (an edited or truncated results file; use another out folder "
                             "or mend the row)" % (path, reader.line_num, e)) from None


def _whole(row, size):
    """A row with every column and no more (csv fills a short row with None
    and puts extra fields under None)."""
    fields = sum(v is not None for k, v in row.items() if k is not None) + len(row.get(None) or [])
    if fields != size:
        raise ValueError("%d fields where there are %d columns" % (fields, size))
    return row


def _csv_row(row, columns):
    return {k: ("" if row.get(k) is None else row.get(k)) for k in columns}


def _parse(row, numeric=NUMERIC, integer=INTEGER):
    out = dict(row)
    for key in numeric | integer:
        value = row.get(key, "")
        if value in ("", "None", None):
            out[key] = None
        else:
            out[key] = int(value) if key in integer else float(value)
    return out


class ResultStore:
    def __init__(self, folder, config):
        self.folder = folder
        self.config = config
        os.makedirs(os.path.join(folder, "episodes"), exist_ok=True)
        self.csv_path = os.path.join(folder, "episodes.csv")
        self.humans_path = os.path.join(folder, "humans.csv")
        self.rows = []
        self.human_rows = []
        if os.path.isfile(self.csv_path):
            self.rows = read_rows(self.csv_path, COLUMNS, NUMERIC, INTEGER)
            self._check_config()
            self._upgrade_csv()
        else:
            with open(self.csv_path, "w", newline="") as f:
                csv.DictWriter(f, COLUMNS).writeheader()
        self._load_humans()
        with open(os.path.join(folder, "config.json"), "w") as f:
            json.dump(config, f, indent=2, sort_keys=True)

    def _upgrade_csv(self):
        """An episodes.csv of a version before ADDED_COLUMNS is rewritten with
        them (atomically), so that the rows a resumed run appends fit it."""
        with open(self.csv_path, newline="") as f:
            header = next(csv.reader(f), None)
        if header == COLUMNS:
            return
        tmp = self.csv_path + ".tmp"
        with open(tmp, "w", newline="") as f:
            writer = csv.DictWriter(f, COLUMNS)
            writer.writeheader()
            writer.writerows(_csv_row(r, COLUMNS) for r in self.rows)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, self.csv_path)

    def _check_config(self):
        """A resumed run must use the same arguments, or its numbers would mix."""
        path = os.path.join(self.folder, "config.json")
        if not os.path.isfile(path):
            return
        with open(path) as f:
            old = json.load(f)
        def recorded(config, k):
            v = config.get(k, CONFIG_KEYS[k])
            # An older folder may name the package's installed constants file.
            return "" if k == "planner_config" and str(v).endswith(os.sep + INSTALLED_PLANNER_CONFIG) else v

        diff = {k: (recorded(old, k), recorded(self.config, k)) for k in CONFIG_KEYS
                if recorded(old, k) != recorded(self.config, k)}
        if diff:
            raise ValueError("%s holds a run with other arguments %s; resume with the same ones or use another "
                             "out folder" % (self.folder, diff))

    def _load_humans(self):
        """humans.csv's rows of finished episodes. Rows of an episode that
        did not finish (written just before a stop) are dropped from the file:
        that episode runs again."""
        if not os.path.isfile(self.humans_path):
            return
        rows = read_rows(self.humans_path, HUMAN_COLUMNS, HUMAN_NUMERIC, HUMAN_INTEGER)
        done = set(self.done_episodes())
        self.human_rows = [r for r in rows if r["episode"] in done]
        if len(self.human_rows) != len(rows):
            tmp = self.humans_path + ".tmp"
            with open(tmp, "w", newline="") as f:
                writer = csv.DictWriter(f, HUMAN_COLUMNS)
                writer.writeheader()
                writer.writerows(_csv_row(r, HUMAN_COLUMNS) for r in self.human_rows)
            os.replace(tmp, self.humans_path)

    def done_episodes(self):
        return sorted({r["episode"] for r in self.rows})

    def episode_path(self, episode, suffix):
        return os.path.join(self.folder, "episodes", "ep_%04d%s" % (episode, suffix))

    def add_episode(self, rows, human_rows=()):
        """Append one finished episode's rows (flushed to disk at once): its
        pilot-model rows to humans.csv first, then its autonomous rows to
        episodes.csv, which mark the episode done."""
        if human_rows:
            new = not os.path.isfile(self.humans_path)
            with open(self.humans_path, "a", newline="") as f:
                writer = csv.DictWriter(f, HUMAN_COLUMNS)
                if new:
                    writer.writeheader()
                writer.writerows(_csv_row(r, HUMAN_COLUMNS) for r in human_rows)
                f.flush()
                os.fsync(f.fileno())
            self.human_rows.extend(human_rows)
        with open(self.csv_path, "a", newline="") as f:
            writer = csv.DictWriter(f, COLUMNS)
            writer.writerows(_csv_row(r, COLUMNS) for r in rows)
            f.flush()
            os.fsync(f.fileno())
        self.rows.extend(rows)

    def add_interruption(self, episode, attempt, reason, wall_time=None):
        """Note that an episode's attempt was interrupted (it is flown again)."""
        path = os.path.join(self.folder, "interrupted.csv")
        new = not os.path.isfile(path)
        with open(path, "a", newline="") as f:
            writer = csv.DictWriter(f, INTERRUPTED_COLUMNS)
            if new:
                writer.writeheader()
            writer.writerow({"episode": episode, "attempt": attempt, "reason": reason,
                             "wall_time": wall_time or time.strftime("%Y-%m-%dT%H:%M:%S%z")})
            f.flush()
            os.fsync(f.fileno())

    def metrics(self):
        """metrics.json's content for every row so far (written atomically)."""
        episodes = sorted({r["episode"] for r in self.rows})
        out = dict(self.config)
        out["episodes"] = len(episodes)
        out.update(metrics.aggregate(self.rows))
        if self.human_rows or self.config.get("humans"):
            out["pilots"] = metrics.aggregate_humans(self.human_rows)
        path = os.path.join(self.folder, "metrics.json")
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(out, f, indent=2, sort_keys=True)
        os.replace(tmp, path)
        return out


def write_tracks_csv(path, episode, tracks, roles):
    """Tracks of one episode: episode, aircraft, role, t, x, y, z (SI)."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["episode", "aircraft", "role", "t_s", "x_m", "y_m", "z_m"])
        for ident in sorted(tracks):
            for t, x, y, z in tracks[ident]:
                w.writerow([episode, ident, roles.get(ident, ""), "%.2f" % t, "%.2f" % x, "%.2f" % y, "%.2f" % z])


def read_tracks_csv(folder):
    """{(episode, aircraft): (t [s] (n,), xyz [m] (n, 3), z MSL)}, in time order, from
    the episodes/ep_NNNN_tracks.csv files of an experiment folder
    (write_tracks_csv's format)."""
    samples = collections.defaultdict(list)
    for path in sorted(glob.glob(os.path.join(folder, "episodes", "ep_*_tracks.csv"))):
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                samples[(int(row["episode"]), int(row["aircraft"]))].append(
                    (float(row["t_s"]), float(row["x_m"]), float(row["y_m"]), float(row["z_m"])))
    out = {}
    for key, rows in samples.items():
        a = np.array(sorted(rows))
        out[key] = (a[:, 0], a[:, 1:4])
    return out


def read_interruptions(folder):
    """interrupted.csv's rows of a results folder ([] without one)."""
    path = os.path.join(folder, "interrupted.csv")
    if not os.path.isfile(path):
        return []
    return read_rows(path, INTERRUPTED_COLUMNS, set(), {"episode", "attempt"})
