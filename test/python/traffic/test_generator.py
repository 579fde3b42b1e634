"""The traffic generator: determinism, file format, pattern rules, envelope,
separation, the CLI, and closeness to the real KBTP arrivals."""
import json
import math
import os

import numpy as np
import pytest

from sorts.traffic import adsb_noise, pattern_routes, pilot_model, trajair, compare
from sorts import cli
from sorts.paths import reference_dir
from sorts.traffic.separation import SeparationRule, closest_approach
from sorts.traffic.dataset import generate_dataset, load_manifest
from sorts.traffic.generator import GeneratorConfig, generate_scene, headwind_runway

SEED = 11
N_SCENES = 24


@pytest.fixture(scope="module")
def scenes(kbtp):
    config = GeneratorConfig(close_fraction=0.0, go_around_fraction=0.1)
    return [generate_scene(kbtp, config, SEED, i) for i in range(N_SCENES)]


def _arrivals(scenes):
    return [a for s in scenes for a in s.aircraft if a.plan.kind == "arrival"]


def _departures(scenes):
    return [a for s in scenes for a in s.aircraft if a.plan.kind == "departure"]


def test_a_scene_depends_only_on_seed_and_index(kbtp):
    config = GeneratorConfig()
    a, b = generate_scene(kbtp, config, 5, 3), generate_scene(kbtp, config, 5, 3)
    assert [x.labels() for x in a.aircraft] == [x.labels() for x in b.aircraft]
    for x, y in zip(a.aircraft, b.aircraft):
        np.testing.assert_array_equal(x.track.xyz, y.track.xyz)
        np.testing.assert_array_equal(x.track.t, y.track.t)
    other = generate_scene(kbtp, config, 6, 3)
    assert [x.track.xyz.shape for x in other.aircraft] != [x.track.xyz.shape for x in a.aircraft]


def test_data_set_files_are_trajair_and_independent_of_count_and_workers(tmp_path):
    small, large = tmp_path / "small", tmp_path / "large"
    m_small = generate_dataset(str(small), 3, 42, workers=1)
    m_large = generate_dataset(str(large), 5, 42, workers=2)
    assert m_small["counts"]["scenes"] == 3 and m_large["counts"]["scenes"] == 5
    for s_small, s_large in zip(m_small["scenes"], m_large["scenes"][:3]):
        assert s_small == s_large
        assert (small / s_small["file"]).read_text() == (large / s_large["file"]).read_text()
    manifest = load_manifest(str(large))
    assert manifest == json.loads(json.dumps(m_large))
    for label in manifest["scenes"]:
        assert label["split"] in ("train", "val", "test") and label["file"].startswith(label["split"] + "/")
        scene = trajair.read_scene(str(large / label["file"]))      # strict reader
        assert sorted(scene.tracks) == sorted(a["id"] for a in label["aircraft"])
        for a in label["aircraft"]:
            track = scene.tracks[a["id"]]
            assert (track.t[0], track.t[-1], len(track)) == (a["start_frame"], a["end_frame"], a["samples"])
            np.testing.assert_array_equal(track.wind, np.tile(label["wind"], (len(track), 1)))
    assert manifest["counts"]["tracks"] == sum(len(s["aircraft"]) for s in manifest["scenes"])


def test_runway_is_the_headwind_runway(kbtp, scenes):
    assert kbtp.runways[headwind_runway(kbtp, (-5.0, 1.0))].name == "08"   # air moving west: land heading east
    assert kbtp.runways[headwind_runway(kbtp, (5.0, -1.0))].name == "26"
    for s in scenes:
        rwy = kbtp.runways[kbtp.runway_index(s.runway)]
        assert np.dot(rwy.direction(), s.wind) <= 0.0
        assert all(a.plan.runway == s.runway for a in s.aircraft)
    assert {s.runway for s in scenes} == {"08", "26"}


def test_arrivals_end_aligned_in_the_goal_region(kbtp, scenes):
    arrivals = _arrivals(scenes)
    assert len(arrivals) > 10
    for a in arrivals:
        rwy = kbtp.runway_index(a.plan.runway)
        x, y, z = a.flight.xyz[-1]
        assert kbtp.in_goal(rwy, x, y, z, a.flight.heading[-1]), a.labels()
        assert a.flight.phase[-1] == "final"
        # Arrivals start on the spawn ring, above the pattern.
        start = a.flight.xyz[0]
        assert math.hypot(*(start[:2] - kbtp.reference_point)) == pytest.approx(kbtp.spawn_ring_radius, abs=1.0)
        assert start[2] > kbtp.pattern_altitude_msl() - 100.0


def test_arrivals_fly_a_stabilised_approach_as_real_pilots_do(kbtp, scenes):
    # Judged as the real TrajAir arrivals are (sorts.maps.landing, tracks
    # that end before the threshold continued to it): all 16 real ones land,
    # established from a median 1.6 km out. Generated pilots mostly do the
    # same; a few overshoot a tight base or end their track high.
    from sorts.maps import landing

    runs = []
    arrivals = _arrivals(scenes)
    for a in arrivals:
        index, progress, _ = landing.track_landing(kbtp, kbtp.runway_index(a.plan.runway), a.track.xyz,
                                                   recorded=True)
        if index is not None:
            runs.append(progress.established_since)
    assert len(runs) >= 0.75 * len(arrivals), "%d of %d land" % (len(runs), len(arrivals))
    assert 1000.0 < np.median(runs) < 2500.0


def test_patterns_are_left_traffic(kbtp, scenes):
    assert kbtp.runways[kbtp.runway_index("08")].pattern_normal()[1] > 0      # 08's pattern north
    assert kbtp.runways[kbtp.runway_index("26")].pattern_normal()[1] < 0      # 26's south
    checked = 0
    for a in _arrivals(scenes):
        rwy = kbtp.runways[kbtp.runway_index(a.plan.runway)]
        phase = np.array(a.flight.phase)
        downwind = phase == "downwind"
        if not downwind.any():
            continue
        rel = a.flight.xyz[downwind, :2] - rwy.threshold
        side = rel @ rwy.pattern_normal()
        assert np.median(side) > 400.0, a.labels()
        # Flown opposite to the landing direction, and base and final are joined by left turns.
        way = rel[-1] - rel[0]
        assert way @ rwy.direction() < -0.5 * np.linalg.norm(way)
        base = phase == "base"
        assert np.mean(a.flight.bank[base]) > 0.0
        checked += 1
    assert checked > 5


def test_arrivals_are_at_pattern_altitude_on_downwind(kbtp, scenes):
    checked = 0
    for a in _arrivals(scenes):
        downwind = np.flatnonzero(np.array(a.flight.phase) == "downwind")
        if downwind.size:
            pattern = kbtp.pattern_altitude_msl() + a.pilot.pattern_altitude_offset
            assert abs(a.flight.xyz[downwind[0], 2] - pattern) < 30.0, a.labels()
            checked += 1
    assert checked > 5


def test_departures_leave_from_the_runway_to_the_ring(kbtp, scenes):
    departures = _departures(scenes)
    assert departures
    for a in departures:
        rwy = kbtp.runways[kbtp.runway_index(a.plan.runway)]
        start, end = a.flight.xyz[0], a.flight.xyz[-1]
        assert np.linalg.norm(start[:2] - rwy.departure_end()) < 200.0
        assert math.hypot(*(end[:2] - kbtp.reference_point)) >= kbtp.spawn_ring_radius
        assert end[2] > start[2] + 100.0
        assert a.plan.route_type in pattern_routes.DEPARTURE_ROUTES


def test_flight_stays_in_the_primitive_envelope(scenes):
    eps = 1e-6
    for s in scenes:
        for a in s.aircraft:
            f = a.flight
            assert f.airspeed.min() >= pilot_model.MIN_AIRSPEED - eps
            assert f.airspeed.max() <= pilot_model.MAX_AIRSPEED + eps
            assert np.abs(f.bank).max() <= pilot_model.MAX_BANK + eps
            assert np.abs(f.vertical_rate).max() <= pilot_model.MAX_VERTICAL_RATE + eps
            # Motion between samples: air-relative horizontal speed within the envelope
            # and heading changes no faster than a 30-degree coordinated turn.
            air = np.diff(f.xyz[:, :2], axis=0) - np.asarray(s.wind)
            assert np.hypot(air[:, 0], air[:, 1]).max() <= pilot_model.MAX_AIRSPEED + 0.5
            turn = np.abs(np.angle(np.exp(1j * np.diff(f.heading))))
            slowest = np.minimum(f.airspeed[:-1], f.airspeed[1:])
            assert (turn <= 1.01 * pilot_model.G * math.tan(pilot_model.MAX_BANK) / slowest).all()


def test_pilots_keep_their_distance_except_in_close_scenes(kbtp, scenes):
    rule = SeparationRule()
    for s in scenes:
        assert not s.close
        flights = {a.aircraft_id: (a.flight.t, a.flight.xyz) for a in s.aircraft}
        assert closest_approach(flights, rule) >= rule.horizontal_m, s.name
    # With the default fraction, only scenes flagged close may lose separation.
    default = [generate_scene(kbtp, GeneratorConfig(close_fraction=0.25), SEED, i) for i in range(16)]
    for s in default:
        flights = {a.aircraft_id: (a.flight.t, a.flight.xyz) for a in s.aircraft}
        assert s.close or closest_approach(flights, rule) >= rule.horizontal_m, s.name
    assert 0 < sum(s.close for s in default) < len(default)
    everyone_close = GeneratorConfig(close_fraction=1.0)
    assert all(generate_scene(kbtp, everyone_close, SEED, i).close for i in range(3))


def test_interaction_maneuvers_happen(kbtp):
    busy = GeneratorConfig(aircraft_per_scene=(6, 6), arrival_fraction=1.0, spawn_spacing_s=40.0,
                           close_fraction=0.0)
    maneuvers = set()
    for i in range(6):
        for a in generate_scene(kbtp, busy, SEED, i).aircraft:
            maneuvers.update(a.plan.maneuvers)
    assert {"delayed"} <= maneuvers and maneuvers & {"extend_downwind", "orbit_360"}


def test_go_arounds_fly_the_pattern_again_and_land(kbtp):
    config = GeneratorConfig(arrival_fraction=1.0, go_around_fraction=1.0, aircraft_per_scene=(1, 1))
    for i in range(4):
        (a,) = generate_scene(kbtp, config, SEED, i).aircraft
        assert "go_around" in a.plan.maneuvers and "go_around" in a.flight.phase
        x, y, z = a.flight.xyz[-1]
        assert kbtp.in_goal(kbtp.runway_index(a.plan.runway), x, y, z, a.flight.heading[-1])


def test_adsb_noise_looks_like_a_receiver(scenes):
    a = max((a for s in scenes for a in s.aircraft), key=lambda a: len(a.flight.t))
    assert len(a.track) < len(a.flight.t)                              # some samples missing
    assert (a.track.t[0], a.track.t[-1]) == (a.flight.t[0], a.flight.t[-1])
    truth = a.flight.xyz[(a.track.t - a.flight.t[0]).astype(int)]
    error = np.hypot(*(a.track.xyz[:, :2] - truth[:, :2]).T)
    assert 0.5 < error.mean() < 60.0
    steps = a.track.xyz[:, 2] / adsb_noise.ALTITUDE_STEP
    np.testing.assert_allclose(steps, np.round(steps), atol=1e-3)       # 25 ft steps


def test_route_choice_follows_the_arrival_sector():
    from_final = pattern_routes.arrival_route_weights(179.0)
    assert max(from_final, key=from_final.get) == "straight_in"
    non_pattern = pattern_routes.arrival_route_weights(-90.0)
    assert "entry_45" not in non_pattern and max(non_pattern, key=non_pattern.get) == "midfield_crossing"
    for sector in range(-180, 181, 15):
        assert sum(pattern_routes.arrival_route_weights(sector).values()) == pytest.approx(1.0)


def test_cli_generate_plot_and_bad_input(tmp_path, capsys):
    out = tmp_path / "data"
    assert cli.main(["data", "generate", "--out", str(out), "--scenes", "2", "--seed", "3",
                     "--aircraft-per-scene", "1-2", "--quiet", "--workers", "1"]) == 0
    assert "wrote 2 scenes" in capsys.readouterr().out
    scene = next(iter(sorted(out.glob("*/scene_*.txt"))))
    png = tmp_path / "scene.png"
    assert cli.main(["data", "plot", "--scene", str(scene), "--out", str(png)]) == 0
    assert png.stat().st_size > 1000
    assert cli.main(["data", "plot", "--scene", str(tmp_path / "nope.txt"), "--out", str(png)]) == 1
    assert "nope.txt" in capsys.readouterr().err
    assert cli.main(["data", "generate", "--out", str(out), "--scenes", "1", "--quiet"]) == 1
    assert "--overwrite" in capsys.readouterr().err
    assert cli.main(["data", "generate", "--out", str(out), "--scenes", "1", "--quiet", "--overwrite"]) == 0
    assert len(list(out.glob("*/scene_*.txt"))) == 1                    # no stale scenes left
    capsys.readouterr()
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    assert cli.main(["data", "generate", "--out", str(blocker / "sub"), "--scenes", "1", "--quiet"]) == 1
    assert "cannot write to output folder" in capsys.readouterr().err
    for bad in (["--scenes", "1", "--aircraft-per-scene", "5-2"], ["--scenes", "1", "--close-fraction", "2"],
                ["--scenes", "0"], ["--scenes", "1", "--seed", "-3"]):
        with pytest.raises(SystemExit) as e:
            cli.main(["data", "generate", "--out", str(out)] + bad)
        assert e.value.code == 2
        assert "expected" in capsys.readouterr().err
    assert cli.main(["data", "compare-real", "--generated", str(tmp_path / "missing"), "--real", str(tmp_path)]) == 1
    assert "error" in capsys.readouterr().err


def test_compare_real_gives_sane_figures(tmp_path):
    ref = reference_dir()
    real = ref and os.path.join(ref, "trajair_paths")
    if not real or not os.path.isdir(real):
        pytest.skip("shared reference tracks not found (../shared/reference/trajair_paths or $SORTS_REFERENCE_DIR)")
    generate_dataset(str(tmp_path), 40, SEED, workers=1)
    result = compare.compare(str(tmp_path), real)
    assert len(result["arrivals"]) == 16
    found = [r["mean_distance_km"] for r in result["arrivals"] if r["mean_distance_km"] is not None]
    assert len(found) >= 10
    assert all(0.0 <= d < 3.0 for d in found)
    assert 0.0 < result["mean_km"] < 1.5 and result["max_km"] == max(found)
    assert len(result["departures"]["tracks"]) == 16 and 0.0 < result["departures"]["mean_km"] < 1.5
    # A track compared with itself is at distance zero.
    track = trajair.read_csv_track(os.path.join(real, "arrival_from_N_to_08.csv")).xyz[:, :2]
    assert compare.mean_nearest_distance(track, track) == 0.0
