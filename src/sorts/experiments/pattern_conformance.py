"""How a landing was flown, read from its track, and how far it lies from
the real pilots' arrival of the same entry direction and runway.

The reference error says how far a track strays from its reference path; it
does not say whether the approach looks like the pattern pilots expect
(FAA AC 90-66C: a 45-degree entry to downwind, base, then a stabilised
final; cross the field 500 ft above pattern altitude when entering from the
other side). Per landed track (map frame [m], z MSL, 1 Hz as the
experiments write them and TrajAir records them):

- **entry kind**: a *straight-in* when the entry direction's bearing from
  the airport reference point is less than 45 deg from the reciprocal of the
  landing heading, i.e. the aircraft arrives from behind the final approach
  course and needs no pattern. With the 8 entry sectors 45 deg apart that is
  one sector per runway (E for 26, W for 08); the neighbours, centred
  exactly 45 deg off, are pattern entries. Decided from the scenario, not
  the track, so a planner that skips the downwind is not excused by it.
- **downwind seconds**: time on a downwind as the reference paths' checks
  define it (`reference_paths.downwind_mask`: abeam the runway give or take
  1 km, 0.5-3 km from the centreline, flying within 20 deg of the
  reciprocal of the landing heading), each 1 Hz step judged where it starts.
  A landing "flew a downwind" with 20 s or more (about 1 km at pattern
  speed). The share that flew one is taken over the non-straight-ins.
- **established final**: the stabilised-approach landing's own length
  (`sorts.maps.landing.track_landing`, the judge's and the planner's
  definition): along-track distance from the first sample of the unbroken
  established run to the gate, ``ApproachProgress.established_since -
  landing.gate_along``, at the sample that completes the landing (the
  figure the judge writes as "after a X km established final"). None when
  the track does not land by that definition (runs judged by the older goal
  region end before the threshold). Real tracks are judged with
  ``recorded=True`` (continued to the gate where ADS-B coverage ends early).
- **downwind altitude deviation**: mean |z - pattern altitude MSL| [m] over
  the samples on the downwind (`airport.pattern_altitude_msl()`); None
  without downwind samples.
- **crossed the field low**: some 1 Hz step, before the final approach,
  crosses the runway's extended centreline (a sign change of the signed
  cross-track offset, the crossing point interpolated on the step) between
  500 m before one threshold and 500 m past the other, on a course more
  than 45 deg from the runway axis (|cross step| > |along step|), with its
  interpolated altitude below pattern altitude + 500 ft (152.4 m) MSL
  (AC 90-66C: cross midfield 500 ft above pattern altitude). "Before the
  final approach" means both ends of the step lie before the first sample
  of the established run that ends the landing (or, for a track that does
  not land by the definition, the run it ends in, if any): turning onto
  final is not a crossing, and established samples are never more than
  15 deg off the runway heading anyway.
- **missed approaches**: 1 Hz steps, before the one that completes the
  landing, that cross the landing threshold in the landing direction (the
  crossing point interpolated on the step) within 300 m of the centreline
  and below pattern altitude: a go-around or a low pass over the runway
  that the landing definition did not accept (not established over the
  last 1/4 mile, or the runway occupied). A landing "went around" with one
  or more. Real pilots almost never do (0 of the 16 real arrivals).
- **distance to the real arrival** (with real tracks): the mean, over the
  track's samples within 4 km (horizontally) of the airport reference
  point, of the horizontal distance to the real arrival
  ``arrival_from_<entry>_to_<runway>.csv`` taken as a polyline
  (point-to-segment distances), that polyline continued to the gate like
  the landing judges it (4 of the 16 real arrivals end 0.4-1.2 km out,
  where a track on short final would otherwise be measured to the real
  track's last point). None without a real arrival for the pair or without
  samples within 4 km.
- **the real pilots' own spread** (the reference row): each real arrival's
  distance, by the same measure, to the real arrival of the *other*
  runway whose picture is the same - its entry direction and track turned
  onto this runway's final (`runway_transform`: the same along-track and
  pattern-side offsets from the threshold; for KBTP's 08/26, both left
  traffic, a half turn about the runway's midpoint, so N to 26 meets S to
  08). Two pilots flying the same approach: the distance a planner that
  flew "like a pilot", but not like that one pilot, would be expected to
  keep (on TrajAir median 0.64 km, p90 1.03 km).

Every figure is computed on the track up to the sample where it lands by
the definition (a roll-out after it does not count); a track that does not
land by it is used whole. All of it is computed after the fact from the
tracks an experiment wrote (`episodes/ep_NNNN_tracks.csv`), so it applies to
any finished run; `summarise` and `reference_row` give the per-folder and
real-pilot figures that `sorts report` tabulates.
"""

import csv
import dataclasses
import glob
import math
import os
import re
import warnings

import numpy as np

from sorts.experiments import metrics, results
from sorts.maps import landing, reference_paths
from sorts.traffic import trajair, track_labels

FLEW_DOWNWIND_S = 20.0             # [s] a downwind at all: about 1 km at pattern speed
STRAIGHT_IN_MAX_DEG = 45.0         # entry bearing within this of the final approach course
NEAR_FIELD_M = 4000.0              # distance to the real arrival over samples within this of the field
SHORT_FINAL_M = 500.0              # established finals under this are counted apart
CROSSING_ABOVE_PATTERN_M = 152.4   # AC 90-66C: cross the field 500 ft above pattern altitude
CROSSING_MARGIN_M = 500.0          # the field spans the runway and this much beyond each threshold
CROSSING_MIN_ANGLE_DEG = 45.0      # a crossing, not a shallow drift over the centreline
MISSED_APPROACH_CROSS_M = 300.0    # a pass over the threshold this near the centreline, below pattern altitude

REAL_HEADER = "x_km,y_km,z_km"     # the real tracks' CSV form (trajair.read_csv_track)
_REAL_ARRIVAL = re.compile(r"^arrival_from_(?P<entry>[A-Z]+)_to_(?P<runway>\d+)\.csv$")


@dataclasses.dataclass(frozen=True)
class Approach:
    downwind_s: float                  # seconds on the downwind leg
    established_final_m: float         # established run length at the landing; None: no landing by the definition
    downwind_altitude_dev_m: float     # mean |z - pattern altitude| on the downwind; None: no downwind samples
    crossed_field_low: bool            # crossed the field below pattern altitude + 500 ft before the final
    straight_in: bool                  # entry from behind the final approach course; None: entry unknown
    real_distance_m: float = None      # mean distance to the real arrival within 4 km; None: not measured
    missed_approaches: int = 0         # low passes over the threshold before the landing

    @property
    def flew_downwind(self):
        return self.downwind_s >= FLEW_DOWNWIND_S

    @property
    def lands(self):
        """Lands by the stabilised-approach definition."""
        return self.established_final_m is not None


def is_straight_in(airport, runway, entry):
    """Whether entry direction `entry` (a name, e.g. "E") is a straight-in to
    runway index `runway`: its bearing from the reference point is less than
    STRAIGHT_IN_MAX_DEG from the final approach course's reciprocal (where a
    straight-in comes from). None for an unknown entry name."""
    names = {e.name: e.bearing for e in airport.entry_directions}
    if entry not in names:
        return None
    approach_side = airport.runways[runway].landing_heading + math.pi
    return abs(float(track_labels.wrap(names[entry] - approach_side))) < math.radians(STRAIGHT_IN_MAX_DEG)


def runway_transform(airport, from_runway, to_runway):
    """(move, entry): `move` maps map-frame points (N, 2+) around runway index
    `from_runway` to the same place relative to `to_runway` - the same
    distance along its landing direction from its threshold and the same
    distance towards its pattern side (a rotation, or a reflection where the
    two runways' traffic sides differ); other columns (altitude) are kept.
    `entry` maps an entry direction's name to the name whose bearing the
    moved bearing matches within 1 deg, or None."""
    a, b = airport.runways[from_runway], airport.runways[to_runway]
    frame_a = np.array([a.direction(), a.pattern_normal()], float)  # rows: along, towards the pattern
    frame_b = np.array([b.direction(), b.pattern_normal()], float)
    turn = frame_b.T @ frame_a                                       # map offsets -> map offsets
    thr_a, thr_b = np.asarray(a.threshold, float), np.asarray(b.threshold, float)

    def move(points):
        out = np.array(points, float, copy=True)
        out[:, :2] = (out[:, :2] - thr_a) @ turn.T + thr_b
        return out

    bearings = {e.name: e.bearing for e in airport.entry_directions}

    def entry(name):
        if name not in bearings:
            return None
        d = turn @ np.array([math.cos(bearings[name]), math.sin(bearings[name])])
        moved = math.atan2(d[1], d[0])
        for other, bearing in bearings.items():
            if abs(float(track_labels.wrap(bearing - moved))) < math.radians(1.0):
                return other
        return None

    return move, entry


def counterparts(airport, real):
    """{(entry, runway): (name of the counterpart, distance [m])} over the
    real arrivals (`real`: load_real_arrivals' dict): for each, the real
    arrival to another runway whose entry direction `runway_transform`
    turns into this one's, moved onto this runway, and its distance to this
    arrival (real_distance_m, to this arrival continued to the gate). Pairs
    without a counterpart, or whose distance is not measured, are left out."""
    runways = range(len(airport.runways))
    transforms = {(a, b): runway_transform(airport, a, b) for a in runways for b in runways if a != b}
    by_name = sorted(real.items(), key=lambda kv: kv[1].name)
    out = {}
    for (entry, r), arrival in real.items():
        for (other_entry, other_r), other in by_name:
            if other_r == r:
                continue
            move, turn_entry = transforms[(other_r, r)]
            if turn_entry(other_entry) != entry:
                continue
            d = real_distance_m(airport, move(other.xyz), arrival.judged)
            if d is not None:
                out[(entry, r)] = (other.name, d)
                break
    return out


def _final_frame(airport, runway, xy):
    """(along, cross) [m] of map points: along past the landing threshold in
    the landing direction, cross signed to the left of it."""
    rwy = airport.runways[runway]
    d = np.asarray(rwy.direction())
    rel = np.asarray(xy)[:, :2] - np.asarray(rwy.threshold)
    return rel @ d, d[0] * rel[:, 1] - d[1] * rel[:, 0]


def low_crossings(airport, runway, xyz, before=None):
    """Crossing points (K, 3) [m] (along past the landing threshold, cross 0,
    altitude MSL) of the steps that cross the field low (module docstring),
    among the steps whose both ends lie before sample index `before` (all
    steps when None)."""
    xyz = np.asarray(xyz, float)
    n = len(xyz) if before is None else min(int(before), len(xyz))
    if n < 2:
        return np.zeros((0, 3))
    along, cross = _final_frame(airport, runway, xyz[:n])
    a0, a1, c0, c1, z0, z1 = along[:-1], along[1:], cross[:-1], cross[1:], xyz[:n - 1, 2], xyz[1:n, 2]
    crosses = (c0 > 0.0) != (c1 > 0.0)
    steep = np.abs(c1 - c0) > np.abs(a1 - a0) * math.tan(math.radians(CROSSING_MIN_ANGLE_DEG))
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(crosses, c0 / np.where(crosses, c0 - c1, 1.0), 0.0)
    at_along, at_z = a0 + u * (a1 - a0), z0 + u * (z1 - z0)
    length = airport.runways[runway].length
    over_field = (at_along >= -CROSSING_MARGIN_M) & (at_along <= length + CROSSING_MARGIN_M)
    low = at_z < airport.pattern_altitude_msl() + CROSSING_ABOVE_PATTERN_M
    hit = crosses & steep & over_field & low
    return np.column_stack([at_along[hit], np.zeros(int(hit.sum())), at_z[hit]])


def missed_approaches(airport, runway, xyz, before=None):
    """How many 1 Hz steps of `xyz` (N, 3) [m] cross runway index `runway`'s
    threshold in its landing direction within MISSED_APPROACH_CROSS_M of the
    centreline and below pattern altitude (module docstring), among the steps
    whose both ends lie before sample index `before` (all steps when None)."""
    xyz = np.asarray(xyz, float)
    n = len(xyz) if before is None else min(int(before), len(xyz))
    if n < 2:
        return 0
    along, cross = _final_frame(airport, runway, xyz[:n])
    a0, a1 = along[:-1], along[1:]
    crosses = (a0 < 0.0) & (a1 >= 0.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(crosses, -a0 / np.where(crosses, a1 - a0, 1.0), 0.0)
    at_cross = cross[:-1] + u * (cross[1:] - cross[:-1])
    at_z = xyz[:n - 1, 2] + u * (xyz[1:n, 2] - xyz[:n - 1, 2])
    hit = crosses & (np.abs(at_cross) <= MISSED_APPROACH_CROSS_M) & (at_z < airport.pattern_altitude_msl())
    return int(hit.sum())


def real_distance_m(airport, xy, real_xy):
    """Mean horizontal distance [m] from the samples of `xy` (N, 2+) within
    NEAR_FIELD_M of the reference point to the polyline `real_xy` (M, 2+);
    None when no sample is that close."""
    xy = np.asarray(xy, float)[:, :2]
    near = np.hypot(*(xy - np.asarray(airport.reference_point)).T) <= NEAR_FIELD_M
    if not near.any():
        return None
    path = np.asarray(real_xy, float)[:, :2]
    if len(path) < 2:
        path = np.vstack([path, path])  # one point: the distance to it
    # The real tracks have a few hundred vertices and a landing a few hundred
    # samples near the field: the full point x segment table is small.
    return float(reference_paths.closest_distances(xy[near], path).mean())


def _run_start(airport, runway, judged, progress, upto):
    """Index of the first sample of the established run that `progress`
    describes (its ``established_since`` is that sample's along-track
    distance), searched back from sample `upto`; None when not established."""
    if not progress.established:
        return None
    along = -_final_frame(airport, runway, judged[:upto + 1])[0]  # before the threshold, as landing.h
    hits = np.nonzero(np.abs(along - progress.established_since) < 1e-6)[0]
    return int(hits[-1]) if len(hits) else None


def approach(airport, runway, t, xyz, entry=None, real_xy=None, recorded=False):
    """The Approach of one landed track on runway index `runway`: t [s] (n,),
    xyz [m] (n, 3) map frame, z MSL; `entry` the entry direction's name (for
    the straight-in test); `real_xy` the real arrival (M, 2+) to measure the
    distance to; `recorded` for real (ADS-B) tracks, continued to the gate
    before the landing is judged. None for a track of fewer than two samples."""
    t, xyz = np.asarray(t, float), np.asarray(xyz, float)
    if len(t) < 2:
        return None
    dt = float(np.median(np.diff(t)))
    index, progress, judged = landing.track_landing(airport, runway, xyz, dt=dt, recorded=recorded)
    judged = np.asarray(judged).T
    if index is not None:
        established_m = progress.established_since - airport.landing.gate_along
        # Up to the landing sample (a roll-out after it is not the approach);
        # a real track's continuation to the gate is not flown, so it is left out.
        end = min(index + 1, len(t))
        start = _run_start(airport, runway, judged, progress, index)
    else:
        established_m, end = None, len(t)
        start = _run_start(airport, runway, judged, progress, len(judged) - 1)
    t, xyz = t[:end], xyz[:end]
    # Not the step that lands (it crosses the gate, by default the threshold).
    missed = missed_approaches(airport, runway, xyz, before=end - 1 if index is not None else None)

    on_downwind, _ = reference_paths.downwind_mask(airport, runway, xyz)
    downwind_s = float(np.diff(t)[on_downwind[:-1]].sum())
    altitude_dev = (float(np.abs(xyz[on_downwind, 2] - airport.pattern_altitude_msl()).mean())
                    if on_downwind.any() else None)
    crossed = len(low_crossings(airport, runway, xyz, before=start)) > 0
    distance = real_distance_m(airport, xyz, real_xy) if real_xy is not None else None
    return Approach(downwind_s, established_m, altitude_dev, crossed,
                    is_straight_in(airport, runway, entry) if entry is not None else None, distance, missed)


@dataclasses.dataclass(frozen=True)
class RealArrival:
    name: str           # file name without .csv, e.g. arrival_from_NE_to_26
    entry: str
    runway: int         # runway index
    xyz: np.ndarray     # (N, 3) [m] as recorded, 1 Hz
    judged: np.ndarray  # (M, 3) [m] continued to the gate (landing.continue_to_gate)


def load_real_arrivals(airport, folder):
    """{(entry name, runway index): RealArrival} of the arrival_from_<DIR>_to_<RWY>.csv
    files in `folder`. Raises FileNotFoundError for a missing folder or one
    without such files, ValueError naming the file for a malformed one or an
    entry / runway the airport does not have."""
    if not os.path.isdir(folder):
        raise FileNotFoundError("real tracks: %s is not a folder (expected a folder of "
                                "arrival_from_<DIR>_to_<RWY>.csv tracks, e.g. ../shared/reference/trajair_paths)"
                                % folder)
    files = sorted(glob.glob(os.path.join(folder, "arrival_from_*_to_*.csv")))
    if not files:
        raise FileNotFoundError("real tracks: %s holds no arrival_from_<DIR>_to_<RWY>.csv files" % folder)
    entries = {e.name for e in airport.entry_directions}
    runways = {r.name: i for i, r in enumerate(airport.runways)}
    out = {}
    for path in files:
        m = _REAL_ARRIVAL.match(os.path.basename(path))
        if not m or m.group("entry") not in entries or m.group("runway") not in runways:
            raise ValueError("real tracks: %s: not arrival_from_<DIR>_to_<RWY>.csv with DIR one of %s and RWY one "
                             "of %s" % (path, ", ".join(sorted(entries)), ", ".join(sorted(runways))))
        try:
            with open(path) as f:
                header = f.readline().strip()
        except UnicodeDecodeError:
            raise ValueError("real tracks: %s: not a text file" % path) from None
        # read_csv_track takes the first line for the header whatever it says;
        # a track in metres under another header would be read 1000 times too far.
        if header != REAL_HEADER:
            raise ValueError("real tracks: %s: header %r, expected %r" % (path, header[:60], REAL_HEADER))
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # numpy's "input contained no data": the error below says it
                xyz = trajair.read_csv_track(path).xyz
        except ValueError as e:
            raise ValueError("real tracks: %s" % e) from None
        if len(xyz) < 2:
            raise ValueError("real tracks: %s: fewer than two samples" % path)
        r = runways[m.group("runway")]
        judged = np.asarray(landing.track_landing(airport, r, xyz, recorded=True)[2]).T
        out[(m.group("entry"), r)] = RealArrival(os.path.basename(path)[:-4], m.group("entry"), r, xyz, judged)
    return out


def distribution(values):
    """{"n", "median", "p10", "p90", "value" (mean), "ci95" (t interval)} of
    the values that are not None; Nones (JSON null) when there are none."""
    v = [float(x) for x in values if x is not None]
    mean, lo, hi = metrics.mean_interval(v)
    if not v:
        return {"n": 0, "median": None, "p10": None, "p90": None, "value": None, "ci95": [None, None]}
    return {"n": len(v), "median": float(np.median(v)), "p10": float(np.percentile(v, 10)),
            "p90": float(np.percentile(v, 90)), "value": mean, "ci95": [lo, hi]}


def share(flags):
    """{"value", "ci95" (Wilson), "count", "n"} of the flags that are not None."""
    f = [bool(x) for x in flags if x is not None]
    lo, hi = metrics.wilson_interval(sum(f), len(f))
    return {"value": sum(f) / len(f) if f else None, "ci95": [lo, hi], "count": sum(f), "n": len(f)}


def figures(approaches):
    """The summary of a list of Approach (see summarise)."""
    pattern = [a for a in approaches if a.straight_in is not True]  # unknown entries count as pattern entries
    finals = [a.established_final_m for a in approaches if a.lands]
    return {"landed": len(approaches),
            "lands_by_definition": len(finals),
            "straight_in": sum(1 for a in approaches if a.straight_in),
            "real_distance_km": distribution(
                [a.real_distance_m / 1e3 for a in approaches if a.real_distance_m is not None]),
            "flew_downwind": share([a.flew_downwind for a in pattern]),
            "downwind_s": distribution([a.downwind_s for a in pattern]),
            "established_final_km": distribution([f / 1e3 for f in finals]),
            "established_final_short": share([f < SHORT_FINAL_M for f in finals]),
            "downwind_altitude_dev_m": distribution([a.downwind_altitude_dev_m for a in approaches]),
            "crossed_field_low": share([a.crossed_field_low for a in approaches]),
            "went_around": share([a.missed_approaches > 0 for a in approaches]),
            "missed_approaches": distribution([float(a.missed_approaches) for a in approaches])}


def _as_row(a, **keys):
    row = dict(keys)
    row.update(dataclasses.asdict(a))
    row["flew_downwind"] = a.flew_downwind
    return row


def summarise(airport, folder, real=None, per_aircraft=False):
    """Figures of the folder's successful aircraft (rows of episodes.csv with
    outcome "success" and a track), or None when there are none: "landed",
    "lands_by_definition", "straight_in" (counts); "real_distance_km",
    "downwind_s" (non-straight-ins), "established_final_km",
    "downwind_altitude_dev_m" (distributions, see `distribution`);
    "flew_downwind" (non-straight-ins), "established_final_short" (under
    0.5 km, of those that land by the definition), "crossed_field_low"
    (shares, see `share`). `real`: load_real_arrivals' dict, or None (no
    distances). per_aircraft: also "aircraft", one dict per aircraft."""
    rows_path = os.path.join(folder, "episodes.csv")
    if not os.path.isfile(rows_path):
        return None
    tracks = results.read_tracks_csv(folder)
    if not tracks:
        return None
    runways = {r.name: i for i, r in enumerate(airport.runways)}
    found, rows = [], []
    with open(rows_path, newline="") as f:
        for row in csv.DictReader(f):
            key = (int(row["episode"]), int(row["aircraft"]))
            if (row["outcome"] != "success" or (row.get("task") or "arrival") != "arrival" or key not in tracks
                    or row["runway"] not in runways):
                continue
            r = runways[row["runway"]]
            arrival = real.get((row["entry"], r)) if real else None
            a = approach(airport, r, *tracks[key], entry=row["entry"],
                         real_xy=arrival.judged if arrival is not None else None)
            if a is not None:
                found.append(a)
                rows.append(_as_row(a, episode=key[0], aircraft=key[1], runway=row["runway"], entry=row["entry"]))
    if not found:
        return None
    out = figures(found)
    if per_aircraft:
        out["aircraft"] = rows
    return out


def reference_row(airport, real, per_track=False):
    """The same figures for the real arrivals themselves (`real`:
    load_real_arrivals' dict): each judged with recorded=True. Its distance
    to itself would be 0, so "real_distance_km" is the real pilots' spread
    instead: each arrival's distance to its counterpart on the other runway
    (`counterparts`; n counts the arrivals that have one). per_track: also
    "tracks", one dict each, with "counterpart" (a track name or None)."""
    found, rows = [], []
    pairs = counterparts(airport, real)
    for (entry, r), arrival in sorted(real.items(), key=lambda kv: kv[1].name):
        xyz = arrival.xyz
        a = approach(airport, r, np.arange(len(xyz), dtype=float), xyz, entry=entry, recorded=True)
        other, distance = pairs.get((entry, r), (None, None))
        a = dataclasses.replace(a, real_distance_m=distance)
        found.append(a)
        rows.append(_as_row(a, track=arrival.name, runway=airport.runways[r].name, entry=entry, counterpart=other))
    out = figures(found)
    if per_track:
        out["tracks"] = rows
    return out
