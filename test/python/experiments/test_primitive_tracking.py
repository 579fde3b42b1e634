"""Primitive tracking from an episode's LCM log (sorts.experiments.
primitive_tracking): the simulator flies commanded primitives, the log holds
the pictures and commands as self-play writes them, and the figures say how
far the aircraft was from where each primitive said it would be."""
import math
import os

import lcm
import numpy as np
import pytest

import sorts_lcm
from sorts.experiments import primitive_tracking
from sorts.sim import simulator
from sorts.sim.flight_dynamics import KT
from sorts.viz import event_log


def fly_and_log(library, kbtp, path, sequence, offset=(0.0, 0.0)):
    """Fly aircraft 3 through `sequence` (a primitive every 10 s) on the point
    mass and write 1 Hz pictures and the commands to an LCM log; `offset` is
    added to every logged position after the first picture (a track that is
    not where the aircraft flew)."""
    sim = simulator.Simulator(library, kbtp)
    sim.spawn(3, simulator.AUTONOMOUS, [-6000.0, 2000.0, 1000.0], 0.3, 80 * KT)
    log = event_log.EventLogWriter(path)
    for k, primitive in enumerate(sequence + [sequence[-1]]):
        for second in range(10):
            pic = sorts_lcm.traffic_t()
            pic.utime = int(round(sim.time * 1e6))
            pic.decision = second == 0
            for s in sim.states():
                a = sorts_lcm.aircraft_state_t()
                a.utime, a.id, a.role = pic.utime, s["id"], 0
                shift = offset if (k or second) else (0.0, 0.0)
                a.position = [s["position"][0] + shift[0], s["position"][1] + shift[1], s["position"][2]]
                a.velocity = list(s["velocity"])
                a.heading, a.airspeed, a.bank, a.vertical_rate = s["heading"], s["airspeed"], s["bank"], \
                    s["vertical_rate"]
                pic.aircraft.append(a)
            pic.num_aircraft = len(pic.aircraft)
            log.write("TRAFFIC", pic)
            if second == 0 and k < len(sequence) + 1:
                c = sorts_lcm.command_t()
                c.utime = c.decision_utime = pic.utime
                c.aircraft_id, c.mode, c.primitive_id = 3, primitive_tracking.PRIMITIVE_MODE, primitive
                log.write("COMMAND", c)
                sim.command_primitive(3, primitive)
            sim.advance(1.0)
    log.close()


def test_a_flown_sequence_is_where_its_primitives_said(library, kbtp, tmp_path):
    # Constant speed (80 kt), turns and descents: the point mass is where
    # each primitive put it, to a few metres (its bank and vertical-rate lags).
    sequence = [library.id(1, b, r) for b, r in ((4, 3), (6, 2), (4, 2), (2, 3), (7, 3), (4, 4))]
    fly_and_log(library, kbtp, str(tmp_path / "episodes" / "ep_0000.lcm"), sequence)
    errors = primitive_tracking.command_errors(library, event_log.read(str(tmp_path / "episodes" / "ep_0000.lcm")))
    assert len(errors) == len(sequence)            # each command has a next decision picture
    assert all(e[0] == 3 for e in errors)
    assert [e[1] for e in errors] == pytest.approx([10.0 * k for k in range(len(sequence))])
    assert max(e[2] for e in errors) < 10.0 and max(e[3] for e in errors) < 10.0
    summary = primitive_tracking.summarise(library, str(tmp_path))
    assert summary["episodes"] == 1 and summary["commands"] == len(sequence) and summary["unreadable"] == []
    assert summary["error_m"]["max"] < 10.0


def test_a_track_off_the_path_shows_as_cross_track_and_behind_as_along_track(library, kbtp, tmp_path):
    # Straight and level along the heading 0.3 rad: 50 m to its left is
    # cross-track, 40 m back along it is behind schedule.
    sequence = [library.id(1, 4, 3)] * 4
    left = (-50.0 * math.sin(0.3), 50.0 * math.cos(0.3))
    fly_and_log(library, kbtp, str(tmp_path / "a" / "episodes" / "ep_0000.lcm"), sequence, offset=left)
    s = primitive_tracking.summarise(library, str(tmp_path / "a"))
    # The first command is placed on the true pose, the others on shifted
    # ones (as the planner saw them): only the first is 50 m off.
    assert s["cross_track_m"]["max"] == pytest.approx(50.0, abs=0.5)
    assert s["error_m"]["median"] < 1.0
    back = (-40.0 * math.cos(0.3), -40.0 * math.sin(0.3))
    fly_and_log(library, kbtp, str(tmp_path / "b" / "episodes" / "ep_0000.lcm"), sequence, offset=back)
    (first, *rest) = primitive_tracking.command_errors(
        library, event_log.read(str(tmp_path / "b" / "episodes" / "ep_0000.lcm")))
    assert first[4] == pytest.approx(-40.0, abs=0.5) and first[3] < 0.5 and first[2] == pytest.approx(40.0, abs=0.5)


def test_folders_without_logs_and_unreadable_logs(library, tmp_path):
    assert primitive_tracking.summarise(library, str(tmp_path)) is None
    os.makedirs(str(tmp_path / "episodes"))
    (tmp_path / "episodes" / "ep_0000.lcm").write_bytes(b"not an LCM log")
    s = primitive_tracking.summarise(library, str(tmp_path))
    assert s["unreadable"] == ["ep_0000.lcm"] and s["commands"] == 0 and s["error_m"]["median"] is None
    assert np.isfinite(s["episodes"])


def test_a_log_with_an_older_decision_type_keeps_its_other_channels(library, kbtp, tmp_path):
    # A PLANNER_DECISION event as a log from before a field was added holds
    # it (another fingerprint): it is skipped with a warning, and the
    # pictures and commands of the same log still give the tracking figures.
    path = str(tmp_path / "episodes" / "ep_0000.lcm")
    sequence = [library.id(1, 4, 3), library.id(1, 6, 3)]
    fly_and_log(library, kbtp, str(tmp_path / "flown.lcm"), sequence)
    flown = lcm.EventLog(str(tmp_path / "flown.lcm"), "r")
    os.makedirs(str(tmp_path / "episodes"))
    log = lcm.EventLog(path, "w")
    for event in flown:
        log.write_event(event.timestamp, event.channel, event.data)
    flown.close()
    decision = sorts_lcm.planner_decision_t()
    decision.aircraft_id, decision.planner = 3, "sorts"
    data = bytearray(decision.encode())
    data[0] ^= 0xFF  # another version of the type: its fingerprint differs
    log.write_event(0, "PLANNER_DECISION", bytes(data))
    log.write_event(1, "PLANNER_DECISION", decision.encode())
    log.close()
    with pytest.warns(UserWarning, match="skipped 1 PLANNER_DECISION events, written with another version"):
        log = event_log.read(path)
    assert len(log["PLANNER_DECISION"]) == 1 and log["PLANNER_DECISION"][0].aircraft_id == 3
    assert len(primitive_tracking.command_errors(library, log)) == len(sequence)
    with pytest.warns(UserWarning):
        assert primitive_tracking.summarise(library, str(tmp_path))["unreadable"] == []
