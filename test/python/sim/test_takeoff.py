"""A departure's take-off in the simulator core: it rolls from the threshold
on the runway (on_runway, deaf to commands), lifts off and is flown by the
dynamics from 50 ft up, climbing out on runway heading."""
import math

import numpy as np
import pytest

from sorts.sim import simulator, takeoff


@pytest.fixture
def sim(library, kbtp):
    return simulator.Simulator(library, kbtp, dt=0.05)


@pytest.mark.parametrize("runway", ["08", "26"])
def test_a_departure_rolls_along_its_runway_then_climbs_out(sim, kbtp, library, runway):
    r = kbtp.runway_index(runway)
    rwy = kbtp.runways[r]
    d = np.asarray(rwy.direction())
    sim.spawn_takeoff(5, simulator.AUTONOMOUS, r)
    roll = takeoff.Takeoff.from_threshold(kbtp, r, 0.0)
    assert 25.0 < roll.duration < 40.0          # ~30 s from brake release to 50 ft
    along = []
    while sim.time < roll.duration - 0.5:
        (s,) = sim.states()
        assert s["on_runway"] and kbtp.on_runway(r, *s["position"][:2])
        assert abs(math.remainder(s["heading"] - rwy.landing_heading, 2 * math.pi)) < 1e-9
        along.append(float((np.asarray(s["position"][:2]) - np.asarray(rwy.threshold)) @ d))
        ok, why = sim.command_primitive(5, 0)
        assert not ok and "take-off roll" in why
        sim.advance(1.0)
    assert along[0] == pytest.approx(0.0) and np.all(np.diff(along) > 0.0)   # accelerating down the runway
    assert along[-1] < rwy.length
    sim.advance(2.0)
    (s,) = sim.states()
    assert not s["on_runway"] and s["vertical_rate"] > 1.0
    assert s["position"][2] > kbtp.field_elevation + 15.0
    assert sim.command_primitive(5, library.id(1, 3, 5))[0]    # it takes commands now
    events = [e for e in sim.events if e[2] == "airborne"]
    assert len(events) == 1 and events[0][1] == 5


def test_a_climb_out_holds_runway_heading_until_its_first_command(sim, kbtp):
    r = kbtp.runway_index("26")
    sim.spawn_takeoff(1, simulator.AUTONOMOUS, r)
    sim.advance(90.0)
    (s,) = sim.states()
    assert abs(math.remainder(s["heading"] - kbtp.runways[r].landing_heading, 2 * math.pi)) < math.radians(2)
    assert s["position"][2] - kbtp.field_elevation > 150.0        # ~730 ft/min for a minute
    assert s["position"][0] < kbtp.runways[r].threshold[0] - 2500.0   # westbound: 0.5 km of take-off, a minute at ~70 kt


def test_bad_take_offs_are_refused(sim, kbtp):
    with pytest.raises(ValueError, match="unknown runway"):
        sim.spawn_takeoff(1, simulator.AUTONOMOUS, 7)
    with pytest.raises(ValueError, match="only autonomous and human"):
        sim.spawn_takeoff(1, simulator.SCRIPTED, 0)
    sim.spawn_takeoff(1, simulator.AUTONOMOUS, 0)
    with pytest.raises(ValueError, match="exists already"):
        sim.spawn_takeoff(1, simulator.AUTONOMOUS, 0)
    with pytest.raises(ValueError, match="on the runway already"):
        sim.land(1, 0)
