"""The reactive pilot model: it lands alone from every direction, keeps its
spacing behind traffic and lands in sequence, goes around for an occupied
runway, gives way by the right-of-way rules, and its profiles file is checked."""
import math

import numpy as np
import pytest

from sorts.experiments import disturbance, episode, metrics
from sorts.pilot import profiles
from sorts.pilot.reactive import ReactivePilot
from sorts.traffic import pilot_model
from sorts.traffic.pattern_routes import RunwayFrame

KT = episode.KT


@pytest.fixture(scope="module")
def average():
    return profiles.get("average")


def _spec(ident, xy, z, heading, runway="26"):
    return episode.AircraftSpec(ident, episode.HUMAN, (float(xy[0]), float(xy[1]), float(z)), heading, 80 * KT,
                                runway, "X")


@pytest.mark.parametrize("bearing_deg", [90, 45, 0, -45, -90, -135, 180, 135])
def test_a_pilot_alone_lands_from_every_direction(kbtp, average, bearing_deg):
    b = math.radians(bearing_deg)
    p = kbtp.spawn_point(b)
    inbound = math.atan2(kbtp.reference_point[1] - p[1], kbtp.reference_point[0] - p[0])
    for seed in (1, 2, 3):
        flight = disturbance.fly_alone(kbtp, _spec(0, p, kbtp.pattern_altitude_msl() + 150, inbound), average, seed)
        # Landed by the stabilised-approach definition the judge uses, at the first try.
        assert flight.outcome == "success", (bearing_deg, seed, flight)
        assert flight.go_arounds == 0, flight.events
        assert flight.time_s < 900.0


def test_the_same_seed_flies_the_same_flight_and_another_seed_another_pilot(kbtp, average):
    spec = _spec(0, kbtp.spawn_point(math.radians(-100)), kbtp.pattern_altitude_msl() + 150, math.radians(80))
    a = disturbance.fly_alone(kbtp, spec, average, 7)
    assert a == disturbance.fly_alone(kbtp, spec, average, 7)
    others = [disturbance.fly_alone(kbtp, spec, average, s) for s in (8, 9, 10)]
    assert len({round(f.distance_m) for f in others + [a]}) > 1


def _trail_on_the_45(kbtp, gap_m):
    """Two aircraft in trail on the 45-degree entry to the downwind of 26, gap_m apart."""
    f = RunwayFrame(kbtp, kbtp.runway_index("26"))
    d = kbtp.pattern.downwind_offset
    lead = np.array([0.5 * f.length + 3000.0, d + 3000.0])        # (u, v): 45 deg out from midfield downwind
    back = lead + gap_m * np.array([1.0, 1.0]) / math.sqrt(2.0)
    heading = math.atan2(*(np.subtract(f.to_map(*lead), f.to_map(*back))[::-1]))
    z = kbtp.pattern_altitude_msl()
    return [_spec(0, f.to_map(*lead), z, heading), _spec(1, f.to_map(*back), z, heading)]


@pytest.mark.parametrize("seed", [1, 2, 3, 4, 5, 6])
def test_two_pilots_in_trail_keep_spacing_and_land_in_sequence(kbtp, average, seed):
    specs = _trail_on_the_45(kbtp, 1800.0)
    sc = episode.Scenario("trail", specs)
    # One pattern for both (the same downwind, speeds alike), as two pilots of one club fly it.
    same = pilot_model.sample_pilot(np.random.default_rng(seed), kbtp)

    def pilot(spec):
        return ReactivePilot(kbtp, spec.id, "26", average, 100 * seed + spec.id, {"position": spec.position},
                             route_type="entry_45", pilot=same)

    pilots = {s.id: pilot(s) for s in specs}
    flights, judge = disturbance.fly_pilots(kbtp, sc, pilots)
    assert flights[0].outcome == "success" and flights[1].outcome == "success", flights
    # In sequence: one after the other, the second once the runway is free again (no runway conflict).
    assert abs(flights[1].time_s - flights[0].time_s) >= kbtp.runway_use.occupancy
    assert min(r["closest_approach_m"] for r in judge.human_rows()) >= 500.0
    # 1.8 km apart is closer than the 2.2 km an average pilot wants: one of them made room.
    made_room = {kind for f in flights.values() for _, kind, _ in f.events} & {"extend_downwind", "orbit", "go_around"}
    assert made_room, [f.events for f in flights.values()]


def _state(ident, xy, z, course, speed=38.0, on_runway=False):
    return {"id": ident, "position": (float(xy[0]), float(xy[1]), float(z)),
            "velocity": (speed * math.cos(course), speed * math.sin(course)), "heading": course, "airspeed": speed,
            "vertical_rate": 0.0, "on_runway": on_runway}


def test_goes_around_when_the_runway_is_occupied_on_short_final(kbtp, average):
    f = RunwayFrame(kbtp, kbtp.runway_index("26"))
    field = kbtp.field_elevation
    start = f.to_map(-6000.0, 0.0)
    pilot = ReactivePilot(kbtp, 5, "26", average, 1, {"position": (*start, field + 170.0)}, route_type="straight_in")
    on_runway = _state(9, f.to_map(200.0, 0.0), field, f.heading, 15.0, on_runway=True)
    climbs = []
    for k, u in enumerate(np.arange(-1000.0, -500.0, 36.0)):   # flying final at ~70 kt, 3 deg
        me = _state(5, f.to_map(u, 0.0), field + 15.0 + (300.0 - u) * math.tan(math.radians(3.0)), f.heading, 36.0)
        cmd = pilot.command(float(k), [me, on_runway])
        climbs.append(cmd[2])
    kinds = [kind for _, kind, _ in pilot.drain_events()]
    assert kinds == ["go_around"]
    assert pilot.go_arounds == 1 and climbs[-1] > 0.0          # climbing away
    # A clear runway: no go-around.
    clear = ReactivePilot(kbtp, 5, "26", average, 1, {"position": (*start, field + 170.0)}, route_type="straight_in")
    for k, u in enumerate(np.arange(-1000.0, -500.0, 36.0)):
        me = _state(5, f.to_map(u, 0.0), field + 15.0 + (300.0 - u) * math.tan(math.radians(3.0)), f.heading, 36.0)
        clear.command(float(k), [me])
    assert clear.go_arounds == 0


def _encounter(kbtp, profile, other_side):
    """Own aircraft flying east 8 km south of the field; traffic converging
    from the right (south, flying north) or the left (north, flying south)."""
    me_xy = np.array([0.0, -8000.0])
    sign = -1.0 if other_side == "right" else 1.0
    pilot = ReactivePilot(kbtp, 0, "26", profile, 3, {"position": (*me_xy, 700.0)}, route_type="straight_in")
    pilot.guidance.update(*me_xy, 38.0)
    course = 0.0
    turned = []
    for k in range(12):
        me = _state(0, me_xy + [38.0 * k, 0.0], 700.0, course)
        other = _state(1, me_xy + [1500.0, sign * (1500.0 - 38.0 * k)], 700.0, -sign * math.pi / 2)
        pilot.command(float(k), [me, other])
        turned.append(pilot.give_way)
    return pilot, turned


def test_gives_way_to_traffic_from_the_right_and_holds_course_for_traffic_from_the_left(kbtp):
    careful = profiles.get("careful")   # compliance 1: acts on every encounter
    pilot, turned = _encounter(kbtp, careful, "right")
    assert turned[0] is None                                     # not seen yet: the reaction time
    assert turned[-1] is not None and turned[-1][0] == 1
    events = pilot.drain_events()
    assert [kind for _, kind, _ in events] == ["give_way"]
    assert events[0][0] >= careful.reaction_time_s
    pilot, turned = _encounter(kbtp, careful, "left")
    assert all(g is None for g in turned)                        # it has the right of way


def test_disturbance_rows_compare_with_the_flight_alone():
    alone = disturbance.PilotFlight("success", 300.0, 15000.0, 0, [], "entry_45")
    row = {"aircraft": 2, "outcome": "success", "time_s": 345.0, "distance_m": 17000.0}
    out = disturbance.disturbance(row, alone, go_arounds=1)
    assert out["delay_s"] == 45.0 and out["extra_distance_m"] == 2000.0 and out["go_arounds_caused"] == 1
    lost = disturbance.disturbance(dict(row, outcome="loss_of_separation"), alone, go_arounds=0)
    assert lost["delay_s"] is None and lost["extra_distance_m"] is None
    m = metrics.aggregate_humans([out, lost])
    assert m["aircraft"] == 2 and m["success_rate"]["count"] == 1 and m["delay_s"]["median"] == 45.0
    assert m["go_arounds_caused"] == {"total": 1, "per_aircraft": 0.5, "aircraft_with_any": 1}


def test_profiles_file_is_checked(tmp_path):
    good = profiles.load()
    assert {"careful", "average", "hurried"} <= set(good)
    assert good["careful"].reaction_time_s < good["hurried"].reaction_time_s
    assert good["careful"].preferred_spacing_m > good["hurried"].preferred_spacing_m
    with pytest.raises(ValueError, match="unknown pilot profile 'reckless'"):
        profiles.get("reckless")
    base = dict(vars(good["average"]))
    base.pop("name")
    for change, message in ((dict(compliance=1.5), "compliance = 1.5 is outside"),
                            (dict(reaction_time_s="slow"), "reaction_time_s must be a number"),
                            (dict(orbit_spacing_m=9000.0), "must not exceed preferred_spacing_m")):
        with pytest.raises(ValueError, match=message):
            profiles.parse({"profiles": {"p": dict(base, **change)}}, "f.yaml")
    with pytest.raises(ValueError, match="missing lookahead_s"):
        profiles.parse({"profiles": {"p": {k: v for k, v in base.items() if k != "lookahead_s"}}}, "f.yaml")
    with pytest.raises(ValueError, match="unknown colour"):
        profiles.parse({"profiles": {"p": dict(base, colour=1)}}, "f.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("profiles: [1, 2")
    with pytest.raises(ValueError, match="not valid YAML"):
        profiles.load(str(bad))
    with pytest.raises(ValueError, match="cannot read"):
        profiles.load(str(tmp_path / "none.yaml"))


def test_a_bad_runway_or_route_is_refused(kbtp, average):
    with pytest.raises(ValueError, match="unknown runway '99'"):
        ReactivePilot(kbtp, 0, "99", average, 1, {"position": (0.0, -8000.0, 700.0)})
    with pytest.raises(ValueError, match="unknown route 'loop'"):
        ReactivePilot(kbtp, 0, "26", average, 1, {"position": (0.0, -8000.0, 700.0)}, route_type="loop")


def test_a_non_finite_start_is_refused(kbtp, average):
    with pytest.raises(ValueError, match="not finite"):
        ReactivePilot(kbtp, 3, "26", average, 1, {"position": (float("nan"), -8000.0, 700.0)})
