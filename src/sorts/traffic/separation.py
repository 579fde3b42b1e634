"""Separation between aircraft: the distances a pilot would not accept.

Two aircraft are in conflict at an instant when they are closer than
``horizontal_m`` horizontally *and* ``vertical_m`` vertically. Flights and
tracks are sampled on whole seconds, so instants are compared by index.
"""

import dataclasses

import numpy as np


@dataclasses.dataclass
class SeparationRule:
    horizontal_m: float = 500.0
    vertical_m: float = 150.0

    def widened(self, margin_h, margin_v):
        return SeparationRule(self.horizontal_m + margin_h, self.vertical_m + margin_v)


def _overlap(t_a, t_b):
    """Index slices of two 1 Hz time arrays over their common seconds."""
    start, end = max(t_a[0], t_b[0]), min(t_a[-1], t_b[-1])
    if end < start:
        return None
    ia, ib = int(round(start - t_a[0])), int(round(start - t_b[0]))
    n = int(round(end - start)) + 1
    return slice(ia, ia + n), slice(ib, ib + n)


def first_conflict(t_a, xyz_a, t_b, xyz_b, rule):
    """Time of the first conflict between two evenly 1 Hz sampled flights, or None."""
    sl = _overlap(t_a, t_b)
    if sl is None:
        return None
    a, b = xyz_a[sl[0]], xyz_b[sl[1]]
    horizontal = np.hypot(a[:, 0] - b[:, 0], a[:, 1] - b[:, 1])
    bad = np.flatnonzero((horizontal < rule.horizontal_m) & (np.abs(a[:, 2] - b[:, 2]) < rule.vertical_m))
    return None if bad.size == 0 else float(t_a[sl[0]][bad[0]])


def closest_approach(tracks, rule):
    """Smallest horizontal distance [m] among pairs of tracks (dicts of id ->
    (t, xyz), any sampling with whole-second times) at instants when they are
    also within ``rule.vertical_m`` vertically; inf when none."""
    best = np.inf
    items = [(np.asarray(t), np.asarray(x)) for t, x in tracks.values()]
    for i in range(len(items)):
        for j in range(i + 1, len(items)):
            (ta, xa), (tb, xb) = items[i], items[j]
            common, ia, ib = np.intersect1d(ta, tb, assume_unique=True, return_indices=True)
            if common.size == 0:
                continue
            a, b = xa[ia], xb[ib]
            close = np.abs(a[:, 2] - b[:, 2]) < rule.vertical_m
            if close.any():
                best = min(best, float(np.hypot(a[close, 0] - b[close, 0], a[close, 1] - b[close, 1]).min()))
    return best
