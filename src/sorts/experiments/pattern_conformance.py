"""How a landing was flown, read from its track: did the aircraft fly a
downwind leg, and how far out was it established on final?

The reference error says how far a track strays from its reference path; it
does not say whether the approach looks like the pattern pilots expect
(FAA AC 90-66C: a 45-degree entry to downwind, base, then a final of about
a mile). These two figures do:

- **downwind seconds**: time spent on a downwind as the reference paths'
  checks define it (`reference_paths.downwind_mask`: abeam the runway give
  or take 1 km, 0.5-3 km from the centreline, flying within 20 degrees of
  the reciprocal of the landing heading). A landing "flew a downwind" with
  20 s or more (about 1 km at pattern speed).
- **final length**: the distance before the threshold at which the aircraft
  joined the extended centreline for good, i.e. the start of its last
  stretch within the goal region's half-width of the centreline, flying
  within the goal's heading tolerance of the landing heading; at least where
  it entered the goal region.

Both are computed after the fact from the tracks an experiment wrote
(`episodes/ep_NNNN_tracks.csv`), so they can be applied to any finished run.
"""

import csv
import dataclasses
import math
import os

import numpy as np

from sorts.experiments import metrics, results
from sorts.maps import reference_paths

FLEW_DOWNWIND_S = 20.0


@dataclasses.dataclass(frozen=True)
class Approach:
    downwind_s: float  # seconds on the downwind leg
    final_m: float     # distance before the threshold where the last stretch on final began

    @property
    def flew_downwind(self):
        return self.downwind_s >= FLEW_DOWNWIND_S


def approach(airport, runway, t, xy):
    """The Approach of one landed track: t [s] (n,), xy [m] (n, 2) in the map
    frame, ending where the aircraft entered the goal region of runway index
    `runway` of `airport`; None for a track of fewer than two samples."""
    t, xy = np.asarray(t, float), np.asarray(xy, float)
    if len(t) < 2:
        return None
    rwy = airport.runways[runway]
    d = np.asarray(rwy.direction())
    along = (xy - np.asarray(rwy.threshold)) @ d  # past the threshold in the landing direction
    dt = np.diff(t)
    on_downwind, side = reference_paths.downwind_mask(airport, runway, xy)
    downwind_s = float(dt[on_downwind[:-1]].sum())  # each step judged where it starts

    # Sample i (i >= 1) is on final when it is within the goal region's width
    # of the extended centreline, not past the region's far end, and the step
    # that reached it is within the goal's heading tolerance of the runway.
    # The last sample is in the goal region (that is what ended the track),
    # even where its 1 Hz step still shows the end of the turn.
    step = np.diff(xy, axis=0)
    speed = np.linalg.norm(step, axis=1)
    cos_landing = np.where(speed > 1e-6, (step @ d) / np.maximum(speed, 1e-6), -1.0)
    on_final = np.zeros(len(t), dtype=bool)
    on_final[1:] = ((np.abs(side[1:]) <= airport.goal.cross_max) & (along[1:] <= -airport.goal.along_min)
                    & (cos_landing >= math.cos(airport.goal.heading_tolerance)))
    on_final[-1] = True
    k = len(t) - 1
    while k > 1 and on_final[k - 1]:
        k -= 1
    return Approach(downwind_s, float(max(0.0, -along[k])))


def summarise(airport, folder):
    """Downwind and final figures of the folder's successful aircraft, or None
    when it holds no tracks: {"landed", "flew_downwind": {value, ci95},
    "final_km": {value, ci95} (mean, t interval), "final_km_median"}."""
    rows_path = os.path.join(folder, "episodes.csv")
    if not os.path.isfile(rows_path):
        return None
    tracks = results.read_tracks_csv(folder)
    if not tracks:
        return None
    runways = {r.name: i for i, r in enumerate(airport.runways)}
    found = []
    with open(rows_path, newline="") as f:
        for row in csv.DictReader(f):
            key = (int(row["episode"]), int(row["aircraft"]))
            if row["outcome"] != "success" or key not in tracks or row["runway"] not in runways:
                continue
            a = approach(airport, runways[row["runway"]], *tracks[key])
            if a is not None:
                found.append(a)
    if not found:
        return None
    lo, hi = metrics.wilson_interval(sum(a.flew_downwind for a in found), len(found))
    finals = [a.final_m / 1e3 for a in found]
    mean, f_lo, f_hi = metrics.mean_interval(finals)
    return {"landed": len(found),
            "flew_downwind": {"value": sum(a.flew_downwind for a in found) / len(found), "ci95": [lo, hi]},
            "final_km": {"value": mean, "ci95": [f_lo, f_hi]},
            "final_km_median": float(np.median(finals))}
