"""Labelling traffic tracks: arrival / departure / other, runway, and the
compass sector an arrival came from or a departure left towards.

A ``Track`` (``sorts.traffic.trajair``) is labelled from its geometry alone, with the
airport model's own definitions loosened for ADS-B noise:

* **arrival**: the track ends low (below ``ARRIVAL_END_AGL_M``) within
  ``ARRIVAL_END_RANGE_M`` of a runway threshold, and one of its samples of
  the last ``ARRIVAL_TAIL_S`` of flight (up to when it was last above
  ``AIRBORNE_AGL_M``) or after lies in a loosened goal region of that runway (``airport.goal`` with the
  along-track range stretched over the runway itself, the cross-track limit
  and the heading tolerance widened), flying its landing direction;
* **departure**: the track starts low (below ``DEPARTURE_START_AGL_M``) over
  or close to a runway, its first ground-track heading is that runway's
  take-off direction, and it climbs away (ends at least
  ``DEPARTURE_CLIMB_M`` higher and ``DEPARTURE_AWAY_M`` farther out);
* **other**: anything else (overflights, tracks cut off mid-air). A
  closed-pattern circuit that takes off and lands again is an arrival whose
  direction is ``None`` (it never gets ``DIRECTION_RADIUS_M`` out).

The direction is the compass sector (of ``airport.entry_directions``: 8
sectors of 45 degrees around ``airport.reference_point``) of the first sample
at least ``DIRECTION_RADIUS_M`` from the reference point for arrivals, and of
the last such sample for departures; ``None`` when the track never gets that
far out.
"""

import dataclasses
import math

import numpy as np

DIRECTION_RADIUS_M = 5000.0
ARRIVAL_END_AGL_M = 300.0
ARRIVAL_END_RANGE_M = 3500.0
ARRIVAL_TAIL_S = 120.0          # look for the goal region in the last two minutes of flight
AIRBORNE_AGL_M = 30.0           # above this an aircraft is flying (roll-out and taxi are below)
GOAL_CROSS_FACTOR = 2.0         # loosened goal region: cross-track limit x this
GOAL_HEADING_TOL_RAD = math.radians(45.0)
DEPARTURE_START_AGL_M = 300.0
DEPARTURE_NEAR_RUNWAY_M = 1000.0
DEPARTURE_HEADING_TOL_RAD = math.radians(45.0)
DEPARTURE_CLIMB_M = 100.0
DEPARTURE_AWAY_M = 2000.0
HEADING_BASE_M = 100.0          # ground-track headings from points this far apart

ARRIVAL, DEPARTURE, OTHER = "arrival", "departure", "other"


@dataclasses.dataclass(frozen=True)
class TrackLabel:
    """What a track is: ``kind`` (arrival / departure / other), ``runway``
    name ("08", "26") and ``direction`` name ("N", "NE", ...), the last two
    ``None`` when they do not apply or are unknown."""
    kind: str
    runway: str = None
    direction: str = None

    def key(self):
        """(kind, runway, direction): the reference-path group of the track."""
        return (self.kind, self.runway, self.direction)


def wrap(a):
    """Angles wrapped to (-pi, pi]."""
    return np.pi - np.mod(np.pi - np.asarray(a, dtype=float), 2.0 * np.pi)


def ground_track_headings(xyz, t=None):
    """Ground-track heading [rad, CCW from +x] at every sample from finite
    differences (central inside, one-sided at the ends, over time when ``t``
    is given). Samples that do not move horizontally get NaN."""
    xy = np.asarray(xyz, dtype=float)[:, :2]
    if len(xy) < 2:
        return np.full(len(xy), np.nan)
    coords = np.asarray(t, dtype=float) if t is not None else None
    if coords is not None and len(np.unique(coords)) != len(coords):
        coords = None  # repeated times: fall back to sample spacing
    v = np.gradient(xy, axis=0) if coords is None else np.gradient(xy, coords, axis=0)
    heading = np.arctan2(v[:, 1], v[:, 0])
    heading[np.hypot(v[:, 0], v[:, 1]) < 1e-6] = np.nan
    return heading


def heading_between(xyz, i, forward=True, base=HEADING_BASE_M):
    """Ground-track heading at sample ``i`` from the first point at least
    ``base`` metres away ahead of it (``forward``) or behind it; robust to
    ADS-B jitter of a few metres. NaN when the track never gets that far."""
    xy = np.asarray(xyz, dtype=float)[:, :2]
    d = np.hypot(*(xy - xy[i]).T)
    idx = np.arange(len(xy))
    far = np.nonzero((d >= base) & ((idx > i) if forward else (idx < i)))[0]
    if not len(far):
        return float("nan")
    j = far[0] if forward else far[-1]
    a, b = (xy[i], xy[j]) if forward else (xy[j], xy[i])
    return math.atan2(b[1] - a[1], b[0] - a[0])


def sector_of(airport, x, y):
    """Index of the entry direction whose bearing from the reference point is
    closest to that of (x, y): the 45-degree compass sector."""
    ref = np.asarray(airport.reference_point)
    bearing = math.atan2(y - ref[1], x - ref[0])
    diffs = [abs(float(wrap(bearing - d.bearing))) for d in airport.entry_directions]
    return int(np.argmin(diffs))


def _runway_frame(airport, runway, xy):
    """(along, cross) of points in a runway's frame: along > 0 before the
    threshold on the approach side, as in ``airport.goal``."""
    rwy = airport.runways[runway]
    d = np.asarray(rwy.direction())
    rel = np.asarray(xy, dtype=float) - np.asarray(rwy.threshold)
    return -(rel @ d), np.abs(d[0] * rel[:, 1] - d[1] * rel[:, 0])


def _arrival_runway(airport, track):
    """The runway a track lands on, or None."""
    xyz, t = track.xyz, track.t
    agl_end = xyz[-1, 2] - airport.field_elevation
    if agl_end > ARRIVAL_END_AGL_M:
        return None
    g = airport.goal
    # The last two minutes before the track was last airborne, and all after:
    # a long roll-out or taxi at the end does not hide the final approach.
    airborne = np.nonzero(xyz[:, 2] - airport.field_elevation > AIRBORNE_AGL_M)[0]
    t_air = t[airborne[-1]] if len(airborne) else t[-1]
    tail = np.nonzero(t >= t_air - ARRIVAL_TAIL_S)[0]
    best, best_index = None, -1  # the runway whose loosened goal the track was in last
    for r, rwy in enumerate(airport.runways):
        if np.hypot(*(xyz[-1, :2] - np.asarray(rwy.threshold))) > ARRIVAL_END_RANGE_M:
            continue
        along, cross = _runway_frame(airport, r, xyz[tail, :2])
        agl = xyz[tail, 2] - airport.field_elevation
        inside = ((along >= -rwy.length) & (along <= g.along_max) & (cross <= GOAL_CROSS_FACTOR * g.cross_max)
                  & (agl >= g.agl_min) & (agl <= g.agl_max))
        for k in np.nonzero(inside)[0][::-1]:
            if tail[k] <= best_index:
                break
            h = heading_between(xyz, tail[k], forward=False)
            if math.isfinite(h) and abs(float(wrap(h - rwy.landing_heading))) <= GOAL_HEADING_TOL_RAD:
                best, best_index = r, tail[k]
                break
    return best


def _departure_runway(airport, track):
    """The runway a track takes off from, or None."""
    xyz = track.xyz
    if xyz[0, 2] - airport.field_elevation > DEPARTURE_START_AGL_M:
        return None
    if xyz[-1, 2] - xyz[0, 2] < DEPARTURE_CLIMB_M:
        return None
    ref = np.asarray(airport.reference_point)
    if np.hypot(*(xyz[-1, :2] - ref)) - np.hypot(*(xyz[0, :2] - ref)) < DEPARTURE_AWAY_M:
        return None
    h = heading_between(xyz, 0, forward=True)
    if not math.isfinite(h):
        return None
    for r, rwy in enumerate(airport.runways):
        # Near the runway: within the margin of the segment threshold -> departure end.
        along, cross = _runway_frame(airport, r, xyz[:1, :2])
        on_segment = -rwy.length - DEPARTURE_NEAR_RUNWAY_M <= along[0] <= DEPARTURE_NEAR_RUNWAY_M
        if on_segment and cross[0] <= DEPARTURE_NEAR_RUNWAY_M \
                and abs(float(wrap(h - rwy.landing_heading))) <= DEPARTURE_HEADING_TOL_RAD:
            return r
    return None


def _direction(airport, xyz, first):
    """Sector name of the first (or last) sample beyond DIRECTION_RADIUS_M."""
    ref = np.asarray(airport.reference_point)
    far = np.nonzero(np.hypot(*(xyz[:, :2] - ref).T) >= DIRECTION_RADIUS_M)[0]
    if not len(far):
        return None
    i = far[0] if first else far[-1]
    return airport.entry_directions[sector_of(airport, xyz[i, 0], xyz[i, 1])].name


def label_track(airport, track):
    """The ``TrackLabel`` of one track (see the module docstring for the rules)."""
    if len(track) < 2 or not np.isfinite(track.xyz).all():
        return TrackLabel(OTHER)
    arr = _arrival_runway(airport, track)
    dep = _departure_runway(airport, track)
    if arr is not None and dep is None:
        return TrackLabel(ARRIVAL, airport.runways[arr].name, _direction(airport, track.xyz, first=True))
    if dep is not None and arr is None:
        return TrackLabel(DEPARTURE, airport.runways[dep].name, _direction(airport, track.xyz, first=False))
    return TrackLabel(OTHER)
