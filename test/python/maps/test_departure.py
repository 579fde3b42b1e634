"""When a departure has left, and when it may roll (sorts.maps.departure):
the judge's and the planner's terminal test (include/sorts/departure.h)."""
import math

import numpy as np
import pytest

from sorts.maps import departure


def ring_point(kbtp, bearing_deg, radius, height):
    b = math.radians(bearing_deg)
    ref = np.asarray(kbtp.reference_point)
    return (ref[0] + radius * math.cos(b), ref[1] + radius * math.sin(b), kbtp.field_elevation + height)


def test_leaving_through_the_exit_sector_high_enough(kbtp):
    r = kbtp.departure.exit_radius
    west = kbtp.entry_index("W")
    assert r == pytest.approx(kbtp.spawn_ring_radius)
    assert departure.crossing(kbtp, west, ring_point(kbtp, 180, r - 50, 500), ring_point(kbtp, 180, r + 50, 500)) \
        == departure.EXIT
    # Inward, or not across the ring at all: nothing.
    assert departure.crossing(kbtp, west, ring_point(kbtp, 180, r + 50, 500), ring_point(kbtp, 180, r - 50, 500)) \
        == departure.NONE
    assert departure.crossing(kbtp, west, ring_point(kbtp, 180, 5000, 500), ring_point(kbtp, 180, 5100, 500)) \
        == departure.NONE
    # Through the north-west sector, 45 deg off: the wrong way; too low: a failed departure too.
    assert departure.crossing(kbtp, west, ring_point(kbtp, 135, r - 50, 500), ring_point(kbtp, 135, r + 50, 500)) \
        == departure.WRONG_SECTOR
    low = kbtp.departure.min_height - 20
    assert departure.crossing(kbtp, west, ring_point(kbtp, 180, r - 50, low), ring_point(kbtp, 180, r + 50, low)) \
        == departure.TOO_LOW
    # Exit unknown (-1): any sector.
    assert departure.crossing(kbtp, -1, ring_point(kbtp, 135, r - 50, 500), ring_point(kbtp, 135, r + 50, 500)) \
        == departure.EXIT
    nan = (float("nan"),) * 3
    assert departure.crossing(kbtp, west, nan, ring_point(kbtp, 180, r + 50, 500)) == departure.NONE


def state(ident, x, y, z, heading, speed=40.0, on_runway=False):
    return {"id": ident, "position": (x, y, z), "heading": heading,
            "velocity": (speed * math.cos(heading), speed * math.sin(heading)), "on_runway": on_runway}


def test_no_take_off_roll_while_the_runway_is_occupied_or_someone_is_on_short_final(kbtp):
    r26, fe = kbtp.runway_index("26"), kbtp.field_elevation
    x26 = kbtp.runways[r26].threshold[0]
    clear = lambda states: departure.runway_clear_for_takeoff(
        kbtp, r26, states, 1852.0, 300.0, 45.0, 1000.0)
    # A downwind and an aircraft far out on final: clear.
    assert clear([state(1, 700.0, 1400.0, fe + 300, 0.0), state(2, x26 + 4000.0, 0.0, fe + 250, math.pi)]) == (True, "")
    # Rolling out on the runway (either direction's): not clear.
    ok, why = clear([state(3, 800.0, 0.0, fe, math.pi, 15.0, on_runway=True)])
    assert not ok and "aircraft 3 is on the runway" in why
    # On short final of 26, and of 08 landing towards us: not clear.
    ok, why = clear([state(4, x26 + 1500.0, 30.0, fe + 80, math.pi)])
    assert not ok and "short final of runway 26" in why
    ok, why = clear([state(5, -1200.0, 0.0, fe + 60, 0.0)])
    assert not ok and "short final of runway 08" in why
    # Over the approach but flying away from the runway (a climb-out) 1.5 km out: clear.
    assert clear([state(6, x26 + 1500.0, 0.0, fe + 100, 0.0)])[0]
    # A departure just airborne off the reciprocal, climbing out towards us,
    # or one 800 m abeam the field: not clear until 1 km away.
    ok, why = clear([state(7, 300.0, 0.0, fe + 40, math.pi)])
    assert not ok and "aircraft 7" in why
    ok, why = clear([state(8, 700.0, -800.0, fe + 300, 0.0)])
    assert not ok and "800 m from the runway" in why
    assert clear([state(9, -1100.0, 0.0, fe + 200, math.pi)])[0]
