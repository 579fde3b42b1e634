"""How close generated arrivals come to real ones.

For each real arrival ``arrival_from_<DIR>_to_<RWY>.csv``: among the generated
arrivals with the same entry direction and runway, the one whose samples lie
closest to the real track, measured as the mean over the real samples of the
horizontal distance to the nearest sample of the generated track.
"""

import glob
import os
import re

import numpy as np
from scipy.spatial import cKDTree

from sorts import trajair
from sorts.traffic_dataset import load_manifest

_NAME = re.compile(r"^arrival_from_([A-Z]+)_to_(\d+)$")


def mean_nearest_distance(real_xy, generated_xy):
    """Mean over real samples of the distance to the nearest generated sample [m]."""
    d, _ = cKDTree(generated_xy).query(real_xy)
    return float(d.mean())


def generated_arrivals(folder):
    """{(direction, runway): [xy arrays]} of the arrivals in a generated data set."""
    manifest = load_manifest(folder)
    out = {}
    for scene in manifest["scenes"]:
        wanted = {a["id"]: a for a in scene["aircraft"] if a["kind"] == "arrival"}
        if not wanted:
            continue
        tracks = trajair.read_scene(os.path.join(folder, scene["file"])).tracks
        for ident, label in wanted.items():
            if ident in tracks:
                out.setdefault((label["direction"], label["runway"]), []).append(tracks[ident].xyz[:, :2])
    return out


def compare(generated_folder, real_folder):
    """The comparison as a dict: per real arrival, then mean and max [km]."""
    files = sorted(glob.glob(os.path.join(real_folder, "arrival_from_*_to_*.csv")))
    if not files:
        raise FileNotFoundError("%s: no real arrival tracks (arrival_from_<DIR>_to_<RWY>.csv)" % real_folder)
    candidates = generated_arrivals(generated_folder)
    rows = []
    for path in files:
        name = os.path.splitext(os.path.basename(path))[0]
        m = _NAME.match(name)
        if not m:
            continue
        real = trajair.read_csv_track(path).xyz[:, :2]
        pool = candidates.get((m.group(1), m.group(2)), [])
        best = min((mean_nearest_distance(real, g) for g in pool), default=None)
        rows.append({"track": name, "generated_candidates": len(pool),
                     "mean_distance_km": None if best is None else round(best / 1000.0, 4)})
    found = [r["mean_distance_km"] for r in rows if r["mean_distance_km"] is not None]
    return {"arrivals": rows,
            "mean_km": round(float(np.mean(found)), 4) if found else None,
            "max_km": round(float(np.max(found)), 4) if found else None,
            "missing": sum(r["mean_distance_km"] is None for r in rows)}


def format_table(result):
    lines = ["%-26s %10s %12s" % ("real arrival", "candidates", "distance km")]
    for r in result["arrivals"]:
        d = "-" if r["mean_distance_km"] is None else "%.3f" % r["mean_distance_km"]
        lines.append("%-26s %10d %12s" % (r["track"], r["generated_candidates"], d))
    if result["mean_km"] is not None:
        lines.append("mean %.3f km, max %.3f km over %d tracks%s" % (
            result["mean_km"], result["max_km"], len(result["arrivals"]) - result["missing"],
            (", %d without candidates" % result["missing"]) if result["missing"] else ""))
    return "\n".join(lines)
