"""How close generated traffic comes to real tracks.

For each real arrival ``arrival_from_<DIR>_to_<RWY>.csv``: among the generated
arrivals with the same entry direction and runway, the one whose samples lie
closest to the real track, measured as the mean over the real samples of the
horizontal distance to the nearest sample of the generated track. Real
departures ``departure_<RWY>_to_<DIR>.csv`` are compared the same way with
generated departures of that runway and exit direction (reported apart).
"""

import glob
import os
import re

import numpy as np
from scipy.spatial import cKDTree

from sorts.traffic import trajair
from sorts.traffic.dataset import load_manifest

_ARRIVAL = re.compile(r"^arrival_from_(?P<direction>[A-Z]+)_to_(?P<runway>\d+)$")
_DEPARTURE = re.compile(r"^departure_(?P<runway>\d+)_to_(?P<direction>[A-Z]+)$")


def mean_nearest_distance(real_xy, generated_xy):
    """Mean over real samples of the distance to the nearest generated sample [m]."""
    d, _ = cKDTree(generated_xy).query(real_xy)
    return float(d.mean())


def generated_tracks(folder):
    """{(kind, direction, runway): [xy arrays]} of the tracks of a generated data set."""
    manifest = load_manifest(folder)
    out = {}
    for scene in manifest["scenes"]:
        labels = {a["id"]: a for a in scene["aircraft"]}
        if not labels:
            continue
        tracks = trajair.read_scene(os.path.join(folder, scene["file"])).tracks
        for ident, label in labels.items():
            if ident in tracks:
                key = (label["kind"], label["direction"], label["runway"])
                out.setdefault(key, []).append(tracks[ident].xyz[:, :2])
    return out


def _compare_kind(files, pattern, kind, candidates):
    rows = []
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0]
        m = pattern.match(name)
        if not m:
            continue
        real = trajair.read_csv_track(path).xyz[:, :2]
        pool = candidates.get((kind, m.group("direction"), m.group("runway")), [])
        best = min((mean_nearest_distance(real, g) for g in pool), default=None)
        rows.append({"track": name, "generated_candidates": len(pool),
                     "mean_distance_km": None if best is None else round(best / 1000.0, 4)})
    found = [r["mean_distance_km"] for r in rows if r["mean_distance_km"] is not None]
    summary = {"mean_km": round(float(np.mean(found)), 4) if found else None,
               "max_km": round(float(np.max(found)), 4) if found else None,
               "missing": len(rows) - len(found)}
    return rows, summary


def compare(generated_folder, real_folder):
    """The comparison as a dict: per real arrival, then mean and max [km];
    departures under "departures" when the real folder has them."""
    arrivals = sorted(glob.glob(os.path.join(real_folder, "arrival_from_*_to_*.csv")))
    if not arrivals:
        raise FileNotFoundError("%s: no real arrival tracks (arrival_from_<DIR>_to_<RWY>.csv)" % real_folder)
    candidates = generated_tracks(generated_folder)
    rows, summary = _compare_kind(arrivals, _ARRIVAL, "arrival", candidates)
    result = {"arrivals": rows, **summary}
    departures = sorted(glob.glob(os.path.join(real_folder, "departure_*_to_*.csv")))
    if departures:
        rows, summary = _compare_kind(departures, _DEPARTURE, "departure", candidates)
        result["departures"] = {"tracks": rows, **summary}
    return result


def _table(rows, summary, title):
    lines = ["%-26s %10s %12s" % (title, "candidates", "distance km")]
    for r in rows:
        d = "-" if r["mean_distance_km"] is None else "%.3f" % r["mean_distance_km"]
        lines.append("%-26s %10d %12s" % (r["track"], r["generated_candidates"], d))
    if summary["mean_km"] is not None:
        lines.append("mean %.3f km, max %.3f km over %d tracks%s" % (
            summary["mean_km"], summary["max_km"], len(rows) - summary["missing"],
            (", %d without candidates" % summary["missing"]) if summary["missing"] else ""))
    return lines


def format_table(result):
    """The comparison for people: arrivals first (the calibration target), then departures."""
    lines = _table(result["arrivals"], result, "real arrival")
    if "departures" in result:
        lines += [""] + _table(result["departures"]["tracks"], result["departures"], "real departure")
    return "\n".join(lines)
