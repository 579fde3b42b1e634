"""Self-play episodes without ROS: scenarios and the outcome judge."""
import math

import numpy as np
import pytest

from sorts.experiments import episode


def state(ident, x, y, z, heading, velocity=None, vertical_rate=0.0):
    s = {"id": ident, "position": (x, y, z), "heading": heading, "vertical_rate": vertical_rate}
    if velocity is not None:
        s["velocity"] = velocity
    return s


GLIDE = math.tan(math.radians(3.0))


def on_final_26(kbtp, ident, t, start=2000.0, speed=45.0, above=0.0):
    """Runway 26's final on the 3 deg glide path (+ above), `start` m out at t = 0, at `speed` m/s."""
    along = start - speed * t
    return state(ident, 1470.0 + along, 0.0, kbtp.field_elevation + GLIDE * max(along, 0.0) + above, math.pi,
                 velocity=(-speed, 0.0), vertical_rate=-speed * GLIDE if along > 0 else 0.0)


def test_random_scenarios_are_seeded_and_spread_on_the_ring(kbtp):
    a = episode.random_scenario(kbtp, 4, seed=7)
    b = episode.random_scenario(kbtp, 4, seed=7)
    assert [s.position for s in a.aircraft] == [s.position for s in b.aircraft]
    assert episode.random_scenario(kbtp, 4, seed=8).aircraft[0].position != a.aircraft[0].position
    bearings = []
    for s in a.aircraft:
        rel = np.array(s.position[:2]) - np.asarray(kbtp.reference_point)
        assert np.hypot(*rel) == pytest.approx(kbtp.spawn_ring_radius)
        bearing = math.atan2(rel[1], rel[0])
        bearings.append(bearing)
        # Heading inbound, entry direction = the compass sector of the spawn point.
        assert abs(math.remainder(s.heading - (bearing + math.pi), 2 * math.pi)) < 1e-9
        assert s.entry == episode.sector_name(kbtp, bearing)
        assert s.runway == "26" and s.position[2] > kbtp.pattern_altitude_msl()
    for i in range(4):
        for j in range(i + 1, 4):
            assert abs(math.remainder(bearings[i] - bearings[j], 2 * math.pi)) >= math.radians(30) - 1e-9
    compass = episode.random_scenario(kbtp, 3, seed=1, compass=True)
    assert len({s.entry for s in compass.aircraft}) == 3
    with pytest.raises(ValueError, match="unknown runway"):
        episode.random_scenario(kbtp, 2, seed=1, runway="17")


def test_episode_seeds_depend_only_on_seed_and_index():
    assert episode.episode_seed(1, 5) == episode.episode_seed(1, 5)
    assert len({episode.episode_seed(1, i) for i in range(100)}) == 100


def test_landing_loss_of_separation_offtrack_and_timeout(kbtp):
    fe = kbtp.field_elevation
    sc = episode.Scenario("t", [episode.AircraftSpec(i, runway="26") for i in range(4)])
    judge = episode.EpisodeJudge(kbtp, sc, separation=500.0, max_time=100.0)
    # 0 flies runway 26's final (heading west) on the glide path from 2 km out
    # and crosses the threshold between t = 44 and 45.
    # 1 and 2 converge head-on north of the field and meet at t = 5.
    # 3 is 11 km out, flying away: it leaves the 12 km boundary at t = 11.
    decided = {}
    for t in range(0, 101):
        states = [on_final_26(kbtp, 0, t),
                  state(1, -2000.0 + 100.0 * t, 4000.0, 900.0, 0.0),
                  state(2, 2000.0 - 100.0 * t, 4000.0, 900.0, math.pi),
                  state(3, 735.0 + 11000.0 + 100.0 * t, 0.0, 900.0, 0.0)]
        for ident, outcome, _ in judge.update(float(t), states, decision=(t % 10 == 0)):
            decided[ident] = (outcome, t)
    assert decided[0] == ("success", 45)   # the first picture past the threshold
    assert decided[1] == ("loss_of_separation", 18) and decided[2] == ("loss_of_separation", 18)
    assert decided[3] == ("off_track", 11)   # 11000 m + 100 m/s past 12 km
    assert judge.done()
    rows = {r["aircraft"]: r for r in judge.rows()}
    assert rows[0]["steps"] == 5 and rows[0]["time_s"] == 45.0
    assert "2.00 km established final" in rows[0]["detail"]


def test_a_cut_in_does_not_land_and_separation_is_judged_before_landing(kbtp):
    sc = episode.Scenario("t", [episode.AircraftSpec(0, runway="26"), episode.AircraftSpec(1, runway="26"),
                                episode.AircraftSpec(9, role=episode.SCRIPTED)])
    judge = episode.EpisodeJudge(kbtp, sc, separation=500.0, max_time=200.0)
    decided = {}
    for t in range(0, 60):
        # 0 passes 150 m above the field down the centreline: inside the old goal box, never landed.
        # 1 crosses the threshold at t = 45, the very picture in which it comes within 500 m of the
        # traffic (9) waiting over the runway: that is a loss of separation, not a landing.
        states = [on_final_26(kbtp, 0, t, start=3000.0, above=150.0 - GLIDE * 3000.0),
                  on_final_26(kbtp, 1, t), state(9, 955.0, 0.0, kbtp.field_elevation, math.pi)]
        for ident, outcome, _ in judge.update(float(t), states):
            decided.setdefault(ident, (outcome, t))
    assert 0 not in decided
    assert decided[1] == ("loss_of_separation", 45)


def _rolling(kbtp, ident, t, landed_t, speed=40.0):
    """Aircraft `ident` landed on 26 at landed_t and rolls west along the runway."""
    from sorts.sim.rollout import Rollout

    r = Rollout.on_runway(kbtp, kbtp.runway_index("26"), (1470.0, 0.0, kbtp.field_elevation), (-speed, 0.0), landed_t)
    position, velocity, _ = r.state_at(t)
    s = state(ident, *position, math.pi, velocity=tuple(velocity[:2]))
    s["on_runway"] = True
    return s


def test_landing_on_an_occupied_runway_is_a_runway_conflict(kbtp):
    sc = episode.Scenario("t", [episode.AircraftSpec(0, runway="26"), episode.AircraftSpec(1, runway="26")])
    judge = episode.EpisodeJudge(kbtp, sc, separation=500.0, max_time=300.0)
    # 0 lands at t = 45 and rolls out; 1 flies the same final 1.2 km behind
    # (27 s at 45 m/s, less than the occupancy time) and lands on it.
    occupancy = kbtp.runway_use.occupancy
    assert 27.0 < occupancy
    decided = {}
    for t in range(0, 80):
        states = [on_final_26(kbtp, 1, t, start=3200.0)]
        if t <= 45:
            states.append(on_final_26(kbtp, 0, t))
        elif t - 45 < occupancy:
            states.append(_rolling(kbtp, 0, float(t), 45.0))
        for ident, outcome, detail in judge.update(float(t), states):
            decided[ident] = (outcome, t, detail)
    assert decided[0][:2] == ("success", 45)
    assert decided[1][:2] == ("runway_conflict", 72)
    assert "while aircraft 0 was on it (it landed 27 s before)" in decided[1][2]
    rows = {r["aircraft"]: r for r in judge.rows()}
    assert rows[1]["outcome"] == "runway_conflict"
    # The roll-out counts for separation: 1 came within 1.2 km of 0 rolling ahead of it.
    assert rows[1]["closest_approach_m"] < 1300.0


def test_landing_after_the_runway_is_vacated_succeeds_and_a_landed_aircraft_stays_traffic(kbtp):
    sc = episode.Scenario("t", [episode.AircraftSpec(0, runway="26"), episode.AircraftSpec(1, runway="26"),
                                episode.AircraftSpec(2, runway="26")])
    judge = episode.EpisodeJudge(kbtp, sc, separation=500.0, max_time=300.0)
    occupancy = kbtp.runway_use.occupancy
    decided = {}
    for t in range(0, 120):
        # 1 is 3 km behind 0 (67 s): the runway is free again when it lands.
        # 2 crosses over the runway at 100 m 10 s after 0 landed: a loss of
        # separation with the aircraft on the runway, which is still traffic.
        states = [on_final_26(kbtp, 1, t, start=5000.0), state(2, 1300.0, -3000.0 + 55.0 * t, 480.0, math.pi / 2)]
        if t <= 45:
            states.append(on_final_26(kbtp, 0, t))
        elif t - 45 < occupancy:
            states.append(_rolling(kbtp, 0, float(t), 45.0))
        for ident, outcome, _ in judge.update(float(t), states):
            decided.setdefault(ident, (outcome, t))
    assert decided[0] == ("success", 45)
    assert decided[2][0] == "loss_of_separation" and decided[2][1] > 45
    assert decided[1] == ("success", 112)


def test_separation_is_judged_between_pictures(kbtp):
    # Passing 490 m apart between two pictures 2 s apart, 500.1 m at both pictures.
    sc = episode.Scenario("t", [episode.AircraftSpec(0), episode.AircraftSpec(1)])
    judge = episode.EpisodeJudge(kbtp, sc, separation=500.0, max_time=100.0)
    assert judge.update(0.0, [state(0, -50.0, 5490.0, 900.0, 0.0), state(1, 50.0, 5000.0, 900.0, math.pi)]) == []
    out = judge.update(2.0, [state(0, 50.0, 5490.0, 900.0, 0.0), state(1, -50.0, 5000.0, 900.0, math.pi)])
    assert out == [(0, "loss_of_separation", "490 m from aircraft 1"), (1, "loss_of_separation", "490 m from aircraft 0")]
    rows = {r["aircraft"]: r for r in judge.rows()}
    assert rows[0]["closest_approach_m"] == pytest.approx(490.0)


def test_in_the_user_study_a_loss_of_separation_does_not_end_the_flights(kbtp):
    # 0 lands from a 2 km final; 1 flies across the final's extension, within 500 m of 0 for a while.
    sc = episode.Scenario("t", [episode.AircraftSpec(0, role=episode.HUMAN, runway="26"), episode.AircraftSpec(1)])
    judge = episode.EpisodeJudge(kbtp, sc, separation=500.0, max_time=120.0, separation_ends_flight=False)
    decided = {}
    for t in range(0, 121):
        states = [on_final_26(kbtp, 0, t), state(1, 1470.0 + 2000.0 - 45.0 * t, -3000.0 + 100.0 * t, 900.0,
                                                      math.pi / 2)]
        for ident, outcome, _ in judge.update(float(t), states):
            decided.setdefault(ident, (outcome, t))
    assert decided[0] == ("success", 45)              # it landed all the same
    assert decided[1] == ("timeout", 120)
    assert len(judge.separation_losses) == 1         # one loss, recorded once while it lasted
    t0, a, b, d = judge.separation_losses[0]
    assert (a, b) == (0, 1) and d < 500.0
    fig = judge.separation_figures()
    assert fig[0]["time_below_d_s"] == pytest.approx(fig[1]["time_below_d_s"])
    # From 500 m closing at 100 m/s across to 500 m opening: about 10 s within separation.
    assert 8.0 <= fig[0]["time_below_d_s"] <= 12.0 and fig[0]["closest_approach_m"] < 100.0


def test_a_failed_planner_fails_only_its_aircraft(kbtp):
    from sorts.experiments import metrics

    sc = episode.Scenario("t", [episode.AircraftSpec(0, runway="26"), episode.AircraftSpec(1),
                                episode.AircraftSpec(9, role=episode.SCRIPTED)])
    judge = episode.EpisodeJudge(kbtp, sc, separation=500.0, max_time=100.0)
    far = state(1, -6000.0, 5000.0, 900.0, 0.0)
    assert judge.update(0.0, [on_final_26(kbtp, 0, 0), far]) == []
    assert judge.fail(10.0, 1, "planner_failed", "planner node /planner_1/sorts_planner died") == [
        (1, "planner_failed", "planner node /planner_1/sorts_planner died")]
    assert judge.fail(11.0, 1, "planner_failed", "again") == []            # decided once
    assert judge.fail(11.0, 9, "planner_failed", "scripted") == []         # not judged
    decided = {}
    for t in range(1, 60):
        for ident, outcome, _ in judge.update(float(t), [on_final_26(kbtp, 0, t)]):
            decided[ident] = outcome
    assert decided == {0: "success"} and judge.done()
    rows = {r["aircraft"]: r for r in judge.rows()}
    assert rows[1]["outcome"] == "planner_failed" and rows[1]["time_s"] == 10.0
    m = metrics.aggregate(list(rows.values()))
    assert m["planner_failed_rate"]["count"] == 1 and m["success_rate"]["value"] == 0.5


def test_scripted_traffic_causes_loss_of_separation_but_is_not_judged(kbtp):
    sc = episode.Scenario("t", [episode.AircraftSpec(0), episode.AircraftSpec(9, role=episode.SCRIPTED)])
    judge = episode.EpisodeJudge(kbtp, sc, max_time=50.0)
    out = judge.update(0.0, [state(0, 0.0, 5000.0, 900.0, 0.0), state(9, 300.0, 5000.0, 900.0, math.pi)])
    assert out == [(0, "loss_of_separation", "300 m from aircraft 9")]
    assert [r["aircraft"] for r in judge.rows()] == [0]


def test_timeout(kbtp):
    judge = episode.EpisodeJudge(kbtp, episode.Scenario("t", [episode.AircraftSpec(0)]), max_time=30.0)
    for t in range(0, 31):
        out = judge.update(float(t), [state(0, -6000.0, 5000.0, 900.0, 0.0)])
    assert out == [(0, "timeout", "30 s without landing")]


def test_scenario_files(tmp_path):
    good = tmp_path / "s.yaml"
    good.write_text("name: pair\nwind: [3, 0, 0]\naircraft:\n"
                    "  - {id: 0, position: [9000, 0, 835], heading_deg: 180, runway: '26', entry: E}\n"
                    "  - {id: 4, role: scripted, script_file: x.txt}\n")
    sc = episode.load_scenario(str(good))
    assert sc.name == "pair" and sc.wind == (3.0, 0.0, 0.0)
    assert sc.aircraft[0].heading == pytest.approx(math.pi) and sc.aircraft[1].role == episode.SCRIPTED
    bad = tmp_path / "b.yaml"
    bad.write_text("aircraft:\n  - {role: autonomous}\n")
    with pytest.raises(ValueError, match=r"aircraft\[0\]: missing or unknown 'id'"):
        episode.load_scenario(str(bad))
    bad.write_text("aircraft: [")
    with pytest.raises(ValueError, match="not valid YAML"):
        episode.load_scenario(str(bad))


def test_random_scenarios_land_into_the_wind_with_the_same_aircraft(kbtp):
    from sorts.maps import wind

    calm = episode.random_scenario(kbtp, 3, seed=11, runway="26")
    assert {a.runway for a in calm.aircraft} == {"26"} and calm.wind == (0.0, 0.0, 0.0)
    east = wind.from_compass(10.0, 80.0) + (0.0,)
    windy = episode.random_scenario(kbtp, 3, seed=11, runway="26", wind=east, gust_std=2.0)
    assert {a.runway for a in windy.aircraft} == {"08"}          # the headwind runway
    assert windy.wind == pytest.approx(east) and windy.gust_std == 2.0
    # The wind changes nothing else: the same aircraft, paired with the calm run.
    assert [(a.position, a.heading, a.entry) for a in windy.aircraft] == \
        [(a.position, a.heading, a.entry) for a in calm.aircraft]
    # A light wind (< 5 kt) keeps the calm-wind runway.
    light = episode.random_scenario(kbtp, 3, seed=11, runway="26", wind=wind.from_compass(4.0, 80.0))
    assert {a.runway for a in light.aircraft} == {"26"}
    with pytest.raises(ValueError, match="wind must be finite"):
        episode.random_scenario(kbtp, 2, seed=1, wind=(float("nan"), 0.0))


def test_scenario_files_bring_their_gusts(tmp_path):
    f = tmp_path / "g.yaml"
    f.write_text("wind: [-5, 0]\ngust_kt: 4\naircraft:\n  - {id: 0, position: [9000, 0, 835], runway: '08'}\n")
    sc = episode.load_scenario(str(f))
    assert sc.wind == (-5.0, 0.0, 0.0) and sc.gust_std == pytest.approx(4 * 1852.0 / 3600.0)
    f.write_text("wind: [1, 2, 3, 4]\naircraft:\n  - {id: 0, position: [9000, 0, 835]}\n")
    with pytest.raises(ValueError, match="wind must be"):
        episode.load_scenario(str(f))
    f.write_text("wind: [0, 0]\ngust_kt: -1\naircraft:\n  - {id: 0, position: [9000, 0, 835]}\n")
    with pytest.raises(ValueError, match="gust_kt >= 0"):
        episode.load_scenario(str(f))


def test_a_departure_succeeds_through_its_exit_sector_and_fails_elsewhere(kbtp):
    """Departures are judged at the 10 km ring: through the exit's sector high
    enough is a success, elsewhere or too low is wrong_exit; before that the
    landing test never applies to them."""
    ref, fe, r = np.asarray(kbtp.reference_point), kbtp.field_elevation, kbtp.departure.exit_radius
    spec = lambda i, exit_: episode.AircraftSpec(i, runway="26", task="departure", exit=exit_)
    sc = episode.Scenario("t", [spec(0, "W"), spec(1, "W"), spec(2, "N")])
    judge = episode.EpisodeJudge(kbtp, sc, max_time=1000.0)
    decided = {}
    for t in range(0, 200):
        out = 9000.0 + 10.0 * t          # radial distance, crossing the ring at t = 100
        states = [state(0, ref[0] - out, ref[1], fe + 600.0, math.pi),                  # west, high: success
                  state(1, ref[0] - out * math.cos(0.8), ref[1] + out * math.sin(0.8), fe + 600.0, math.pi),
                  state(2, ref[0] + 0.0, ref[1] + out, fe + 200.0, math.pi / 2)]        # north, too low
        for ident, outcome, detail in judge.update(float(t), states):
            decided[ident] = (outcome, t, detail)
    assert decided[0][:2] == ("success", 100) and "towards W" in decided[0][2]
    assert decided[1][:2] == ("wrong_exit", 100) and "outside exit W" in decided[1][2]
    assert decided[2][:2] == ("wrong_exit", 100) and "below" in decided[2][2]
    rows = {r_["aircraft"]: r_ for r_ in judge.rows()}
    assert rows[0]["task"] == "departure" and rows[0]["exit"] == "W"


def test_an_arrival_landing_on_a_departures_take_off_roll_is_a_runway_conflict(kbtp):
    # 1 rolls east on 08 from its threshold, at the far end of the strip from
    # 0's touchdown on 26 (more than 500 m apart): only the runway rule bites.
    sc = episode.Scenario("t", [episode.AircraftSpec(0, runway="26"),
                                episode.AircraftSpec(1, runway="08", task="departure", exit="E")])
    judge = episode.EpisodeJudge(kbtp, sc, max_time=100.0)
    decided = {}
    for t in range(0, 60):
        rolling = dict(state(1, 2.0 * t, 0.0, kbtp.field_elevation, 0.0), on_runway=True)
        for ident, outcome, detail in judge.update(float(t), [on_final_26(kbtp, 0, t), rolling]):
            decided[ident] = (outcome, detail)
    assert decided[0][0] == "runway_conflict" and "aircraft 1 was on it" in decided[0][1]


def test_random_departures_keep_the_arrivals_of_a_seed(kbtp):
    plain = episode.random_scenario(kbtp, 3, seed=11)
    mixed = episode.random_scenario(kbtp, 3, seed=11, departures=0.34)
    assert [a.position for a in mixed.aircraft[:2]] == [a.position for a in plain.aircraft[:2]]
    (d,) = mixed.departures()
    assert d.id == 2 and d.task == "departure" and d.runway == "26" and d.exit in [e.name for e in kbtp.entry_directions]
    assert episode.DEPARTURE_READY_S[0] <= d.ready_s <= episode.DEPARTURE_READY_S[1]
    assert not plain.departures()
    # The wind's runway in use is the departures' too; the exits vary over seeds.
    easterly = episode.random_scenario(kbtp, 3, seed=11, departures=0.34, wind=(-5.0, 0.0, 0.0))
    assert easterly.departures()[0].runway == "08"
    exits = {episode.random_scenario(kbtp, 2, seed=s, departures=0.5).departures()[0].exit for s in range(40)}
    assert len(exits) >= 6
    assert len(episode.random_scenario(kbtp, 4, seed=3, departures=1.0).departures()) == 4
    with pytest.raises(ValueError, match="share"):
        episode.random_scenario(kbtp, 3, seed=1, departures=1.5)


def test_scenario_files_say_which_aircraft_depart(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("aircraft:\n  - {id: 0, position: [0, 0, 0], runway: '26', task: departure, exit: SW, "
                    "ready_s: 30}\n  - {id: 1, position: [9000, 0, 800], runway: '26', entry: E}\n")
    sc = episode.load_scenario(str(path))
    assert [a.task for a in sc.aircraft] == ["departure", "arrival"]
    assert sc.aircraft[0].exit == "SW" and sc.aircraft[0].ready_s == 30.0
    for bad, message in (("task: takeoff", "task must be one of"), ("task: departure", "needs an exit"),
                         ("task: departure, exit: Q", "needs an exit"), ("exit: N", "for departures"),
                         ("task: departure, exit: N, role: human", "only autonomous")):
        path.write_text("aircraft:\n  - {id: 0, position: [0, 0, 0], %s}\n" % bad)
        with pytest.raises(ValueError, match=message):
            episode.load_scenario(str(path))
