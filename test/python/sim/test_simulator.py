"""The simulator core without ROS: roles, commands, refusals, replay."""
import math

import numpy as np
import pytest

from sorts.sim import simulator
from sorts.traffic import trajair
from sorts.sim.flight_dynamics import KT


@pytest.fixture
def sim(library, kbtp):
    return simulator.Simulator(library, kbtp, dt=0.05)


def test_autonomous_aircraft_flies_its_primitive(sim, library):
    sim.spawn(1, simulator.AUTONOMOUS, [-5000.0, 0.0, 685.0], 0.0, 80 * KT)
    left = library.id(1, 7, 3)  # 80 kt, 15 deg left, level
    assert sim.command_primitive(1, left) == (True, "")
    sim.advance(20.0)
    (state,) = sim.states()
    expected = library.place(left, -5000.0, 0.0, 685.0, 0.0)[:, -1]
    assert np.linalg.norm(state["position"] - expected) < 50.0
    assert state["primitive_id"] == left and state["heading"] > 0.5


def test_bad_commands_are_refused_or_clamped(sim):
    sim.spawn(1, simulator.AUTONOMOUS, [0.0, 0.0, 700.0], 0.0, 80 * KT)
    assert sim.command_primitive(9, 0) == (False, "unknown aircraft 9")
    assert not sim.command_primitive(1, 252)[0]
    assert not sim.command_primitive(1, -1)[0]
    ok, reason = sim.command_setpoints(1, float("nan"), 0.0, 0.0)
    assert not ok and "NaN" in reason
    ok, reason = sim.command_setpoints(1, 500.0, math.radians(80), 0.0)
    assert ok and "airspeed" in reason and "bank" in reason
    sim.advance(5.0)
    assert all(math.isfinite(v) for v in sim.states()[0]["position"])


def test_spawn_refusals(sim):
    sim.spawn(1, simulator.AUTONOMOUS, [0.0, 0.0, 700.0], 0.0, 40.0)
    with pytest.raises(ValueError, match="exists already"):
        sim.spawn(1, simulator.AUTONOMOUS, [0.0, 0.0, 700.0], 0.0, 40.0)
    with pytest.raises(ValueError, match="NaN"):
        sim.spawn(2, simulator.AUTONOMOUS, [0.0, float("inf"), 700.0], 0.0, 40.0)
    with pytest.raises(ValueError, match="from the airport"):
        sim.spawn(3, simulator.AUTONOMOUS, [90_000.0, 0.0, 700.0], 0.0, 40.0)
    with pytest.raises(ValueError, match="needs a track"):
        sim.spawn(4, simulator.SCRIPTED, [0.0, 0.0, 700.0], 0.0, 40.0)
    with pytest.raises(ValueError, match="unknown aircraft"):
        sim.remove(42)


def test_scripted_replay_then_leaves(sim):
    t = np.arange(0.0, 31.0)
    track = trajair.Track(5, t, np.column_stack([100.0 * 0 + 40.0 * t, 0 * t, 700.0 + 0 * t]), np.zeros((31, 2)))
    sim.spawn(5, simulator.SCRIPTED, None, 0.0, 0.0, script=track)
    sim.spawn(6, simulator.AUTONOMOUS, [0.0, 3000.0, 700.0], 0.0, 40.0)
    sim.advance(10.0)
    by_id = {s["id"]: s for s in sim.states()}
    assert by_id[5]["position"][0] == pytest.approx(400.0, abs=1e-6)
    assert by_id[5]["airspeed"] == pytest.approx(40.0)
    sim.remove(6)  # indices of the rest stay consistent
    sim.advance(21.0)
    assert sim.states() == []
    assert any(kind == "track_end" and "ended" in text for _, _, kind, text in sim.events)


def test_a_landed_aircraft_rolls_out_on_the_runway_then_turns_off(sim, kbtp):
    r26 = kbtp.runway_index("26")
    use = kbtp.runway_use
    # Flying west over runway 26's threshold, and one more aircraft flying on.
    sim.spawn(1, simulator.AUTONOMOUS, [1480.0, 5.0, kbtp.field_elevation + 5.0], math.pi, 80 * KT)
    sim.spawn(2, simulator.AUTONOMOUS, [0.0, 4000.0, 700.0], 0.0, 80 * KT)
    sim.land(1, r26)
    with pytest.raises(ValueError, match="on the runway already"):
        sim.land(1, r26)
    with pytest.raises(ValueError, match="unknown runway"):
        sim.land(2, 7)
    assert sim.command_primitive(1, 0) == (False, "aircraft 1 has landed and takes no commands")
    assert not sim.command_setpoints(1, 40.0, 0.0, 0.0)[0]
    xs = []
    for _ in range(int(use.occupancy) - 1):
        sim.advance(1.0)
        by_id = {s["id"]: s for s in sim.states()}
        rolling = by_id[1]
        assert rolling["on_runway"] and not by_id[2]["on_runway"]
        assert rolling["position"][2] == kbtp.field_elevation and abs(rolling["position"][1]) < 1e-9
        assert kbtp.on_runway(r26, *rolling["position"][:2])
        xs.append(rolling["position"][0])
    speeds = -np.diff(xs)
    assert np.all(speeds > 0) and np.all(np.diff(speeds) < 0)  # westwards, slowing down
    assert speeds[-1] > use.exit_speed - 1e-6
    sim.advance(2.0)
    assert [s["id"] for s in sim.states()] == [2]  # it turned off; the other flies on
    assert any(kind == "vacated" and ident == 1 for _, ident, kind, _ in sim.events)
