"""When a departure has left (include/sorts/departure.h; numbers in
config/airport.yaml, ``departure``), from Python: the judge decides
departures with the planner's own terminal test.

A departure leaves when it crosses the exit ring (the 10 km spawn ring)
outward: through its exit direction's sector and at or above
``airport.departure.min_height`` above the field it has left; anywhere else,
or lower, it has left the wrong way. The runway rules around its take-off
roll (not while an aircraft is on short final, on the runway or close to
it) are ``runway_clear_for_takeoff``.
"""

import math

import numpy as np

from sorts import _core
from sorts.maps import landing

NONE, EXIT, WRONG_SECTOR, TOO_LOW = 0, 1, 2, 3
departure_crossing = _core.departure_crossing   # (airport, exit, x0, y0, z0, x1, y1, z1) -> one of the above


def crossing(airport, exit_index, before, after):
    """departure_crossing of the segment `before` -> `after` ((3,) each, map, z MSL)."""
    return departure_crossing(airport, int(exit_index), *(float(v) for v in before[:3]),
                              *(float(v) for v in after[:3]))


def describe(airport, exit_index, code, position):
    """The judge's words for a crossing at `position`."""
    bearing = math.degrees(math.atan2(position[1] - airport.reference_point[1],
                                      position[0] - airport.reference_point[0]))
    height = float(position[2]) - airport.field_elevation
    name = airport.entry_directions[exit_index].name
    if code == EXIT:
        return "left towards %s at %.0f m above the field" % (name, height)
    if code == TOO_LOW:
        return "left the %.0f km ring %.0f m above the field, below the %.0f m of a departure" % (
            airport.departure.exit_radius / 1000.0, height, airport.departure.min_height)
    return "left the %.0f km ring at bearing %.0f deg (map), outside exit %s's sector" % (
        airport.departure.exit_radius / 1000.0, bearing, name)


def on_short_final(airport, runway, state, short_final_m, cross_m, course_deg):
    """Is a flying aircraft (a picture's state dict: position, heading,
    velocity) on short final of runway index `runway`: within short_final_m
    before its threshold or over the runway, within cross_m of the extended
    centreline, below pattern altitude, its ground track within course_deg of
    the landing direction?"""
    x, y, z = (float(v) for v in state["position"][:3])
    v = state.get("velocity")
    course = math.atan2(v[1], v[0]) if v is not None and math.hypot(v[0], v[1]) > 1.0 else float(state["heading"])
    c = landing.final_coordinates(airport, runway, x, y, z, course)
    rwy = airport.runways[runway]
    return (-rwy.length <= c.along <= short_final_m and abs(c.cross) <= cross_m
            and c.height <= airport.pattern_altitude_agl and abs(math.degrees(c.course_error)) <= course_deg)


def distance_to_runway(airport, runway, x, y):
    """Horizontal distance [m] from (x, y) to the runway's centreline segment."""
    rwy = airport.runways[runway]
    t0 = np.asarray(rwy.threshold, dtype=float)
    d = np.asarray(rwy.direction(), dtype=float)
    along = float(np.clip((np.array([x, y]) - t0) @ d, 0.0, rwy.length))
    return float(np.hypot(*(np.array([x, y]) - (t0 + along * d))))


def runway_clear_for_takeoff(airport, runway, states, short_final_m, cross_m, course_deg, clear_m):
    """May a departure start its roll on runway index `runway` now? (True,
    "") or (False, why): not while an aircraft is on that runway's strip
    (landing, rolling out or taking off), nor while one is on short final of
    it or of its reciprocal (the same strip, landing towards us), nor while a
    flying one is within clear_m of the runway (a departure just airborne
    ahead, or climbing out towards us off the reciprocal, or one low over the
    field): for the half minute of its roll the departure cannot give way."""
    strip = [r for r in range(len(airport.runways)) if airport.same_strip(r, runway)]
    for s in states:
        x, y = (float(v) for v in s["position"][:2])
        if s.get("on_runway"):
            if any(airport.on_runway(r, x, y) for r in strip):
                return False, "aircraft %d is on the runway" % s["id"]
            continue
        for r in strip:
            if on_short_final(airport, r, s, short_final_m, cross_m, course_deg):
                return False, "aircraft %d is on short final of runway %s" % (s["id"], airport.runways[r].name)
        near = distance_to_runway(airport, runway, x, y)
        if near < clear_m:
            return False, "aircraft %d is %.0f m from the runway" % (s["id"], near)
    return True, ""
