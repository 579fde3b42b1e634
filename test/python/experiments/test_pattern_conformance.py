"""How a landing was flown, on hand-made tracks with known answers: a
rectangular pattern at pattern altitude, the same with a low midfield
crossing, a straight-in, a cut onto a short final, the distance to a real
polyline, a folder of results, and the real TrajAir arrivals as a reference."""
import math
import os

import numpy as np
import pytest

from sorts.experiments import pattern_conformance as pc
from sorts.experiments import results
from sorts.paths import reference_dir
from test_results import CONFIG, rows

SPEED = 50.0   # [m/s], sampled at 1 Hz as the experiments write tracks
R26_X = 1470.0  # runway 26 threshold, map frame; runway 26 lands towards -x, its pattern is south (y < 0)


def fly(points, speed=SPEED):
    """(t, xyz) along a 3D polyline at constant ground speed, one sample a
    second; altitude interpolated along the horizontal path."""
    points = np.asarray(points, float)
    seg = np.linalg.norm(np.diff(points[:, :2], axis=0), axis=1)
    s = np.r_[0.0, np.cumsum(seg)]
    at = np.arange(0.0, s[-1] + 1e-9, speed)
    xyz = np.column_stack([np.interp(at, s, points[:, k]) for k in range(3)])
    return at / speed, xyz


def pattern_26(kbtp, downwind_z=None, before=()):
    """Runway 26's left pattern: a 45 deg entry (from the SW) to a downwind
    1.4 km south at pattern altitude (or `downwind_z` MSL), base 2.53 km past
    the threshold, descending, and a final of 2.53 km down to the threshold,
    then 300 m along the runway. `before`: points flown first."""
    pat = kbtp.pattern_altitude_msl()
    dz = pat if downwind_z is None else downwind_z
    field = kbtp.field_elevation
    return fly(list(before) + [(-1500.0, -2900.0, pat), (0.0, -1400.0, dz), (4000.0, -1400.0, dz),
                               (4000.0, 0.0, field + 150.0), (R26_X, 0.0, field), (R26_X - 300.0, 0.0, field)])


def straight_in_26(kbtp, out_m=4000.0, y=0.0):
    """A straight-in to 26 on the 3 deg glide path from `out_m` out, `y` off the centreline."""
    field = kbtp.field_elevation
    return fly([(R26_X + out_m, y, field + out_m * math.tan(math.radians(3.0))), (R26_X, y, field),
                (R26_X - 300.0, y, field)])


def test_a_pattern_at_pattern_altitude_flies_downwind_and_a_long_established_final(kbtp):
    r = kbtp.runway_index("26")
    a = pc.approach(kbtp, r, *pattern_26(kbtp), entry="SW")
    assert a.lands and not a.straight_in
    # The downwind abeam the runway give or take 1 km: x from 0 to 1470 + 1000 m.
    assert a.flew_downwind and 2470.0 / SPEED - 3 <= a.downwind_s <= 2470.0 / SPEED + 1
    assert a.downwind_altitude_dev_m == pytest.approx(0.0, abs=1.0)
    # Established from a sample or two after the base-to-final corner (1 Hz course differences).
    assert 2530.0 - 3 * SPEED <= a.established_final_m <= 2530.0
    assert not a.crossed_field_low
    assert a.real_distance_m is None  # no real arrival given
    # 100 m below pattern altitude on the downwind: the deviation says so.
    low = pc.approach(kbtp, r, *pattern_26(kbtp, downwind_z=kbtp.pattern_altitude_msl() - 100.0), entry="SW")
    assert low.downwind_altitude_dev_m == pytest.approx(100.0, abs=1.0)


def test_crossing_midfield_below_pattern_altitude_plus_500_ft_is_low(kbtp):
    r = kbtp.runway_index("26")
    pat = kbtp.pattern_altitude_msl()

    def crossing(x, z):
        # From the north, across the centreline at x, heading south, then round to the entry.
        return pc.approach(kbtp, r, *pattern_26(kbtp, before=[(x, 3000.0, z), (x, -2600.0, z)]), entry="N")

    assert crossing(735.0, pat).crossed_field_low  # midfield at pattern altitude
    assert crossing(735.0, pat + 100.0).crossed_field_low  # 100 m above it: still below + 152 m
    assert not crossing(735.0, pat + 200.0).crossed_field_low  # AC 90-66C's 500 ft above: not low
    assert not crossing(R26_X + 2000.0, pat).crossed_field_low  # 2 km past the runway's end: not the field
    _, xyz = pattern_26(kbtp, before=[(735.0, 3000.0, pat - 50.0), (735.0, -2600.0, pat - 50.0)])
    points = pc.low_crossings(kbtp, r, xyz)
    # One crossing, where and as low as it was flown (along past the 26 threshold).
    assert len(points) == 1
    assert points[0, 0] == pytest.approx(R26_X - 735.0, abs=1.0) and points[0, 2] == pytest.approx(pat - 50.0)


def test_a_straight_in_is_no_pattern_entry_and_its_final_is_no_crossing(kbtp):
    r26, r08 = kbtp.runway_index("26"), kbtp.runway_index("08")
    # The entry sector behind the final approach course only: E for 26, W for 08.
    assert [e.name for e in kbtp.entry_directions if pc.is_straight_in(kbtp, r26, e.name)] == ["E"]
    assert [e.name for e in kbtp.entry_directions if pc.is_straight_in(kbtp, r08, e.name)] == ["W"]
    assert pc.is_straight_in(kbtp, r26, "XX") is None
    a = pc.approach(kbtp, r26, *straight_in_26(kbtp), entry="E")
    assert a.straight_in and a.lands and not a.flew_downwind and a.downwind_s == 0.0
    assert a.downwind_altitude_dev_m is None
    assert a.established_final_m == pytest.approx(4000.0, abs=SPEED)
    # Weaving over the runway across its centreline at 27 deg is no crossing
    # of the field; at 72 deg every pass is.
    shallow = np.array([(-400.0 + 400.0 * k, 100.0 * (-1) ** k, 450.0) for k in range(7)])
    steep = np.array([(-400.0 + 200.0 * k, 300.0 * (-1) ** k, 450.0) for k in range(13)])
    assert len(pc.low_crossings(kbtp, r26, shallow)) == 0
    assert len(pc.low_crossings(kbtp, r26, steep)) == 12
    assert len(pc.low_crossings(kbtp, r26, steep, before=4)) == 3  # steps that end before sample 4


def test_a_cut_onto_a_short_final_does_not_land_by_the_definition(kbtp):
    r = kbtp.runway_index("26")
    field = kbtp.field_elevation
    glide = math.tan(math.radians(3.0))
    # From 4 km out on the pattern side, 35 degrees to the centreline, joining it 300 m out.
    start = (R26_X + 300.0 + 4000.0 * math.cos(math.radians(35)), -4000.0 * math.sin(math.radians(35)), field + 250)
    a = pc.approach(kbtp, r, *fly([start, (R26_X + 300.0, 0.0, field + 300.0 * glide), (R26_X, 0.0, field),
                                   (R26_X - 300.0, 0.0, field)]), entry="SE")
    assert not a.lands and a.established_final_m is None
    assert not a.flew_downwind
    t, xyz = straight_in_26(kbtp)
    assert pc.approach(kbtp, r, t[:1], xyz[:1]) is None  # one sample: no approach to judge


def test_distance_to_the_real_arrival_is_to_its_segments_within_4_km(kbtp):
    # The real track: two vertices 9 km apart along y = 0, so the nearest
    # vertex is kilometres away while the nearest point is 300 m.
    real = np.array([[-4000.0, 0.0], [5000.0, 0.0]])
    # 300 m to the left of it near the field, far off it outside 4 km.
    _, xyz = fly([(-6000.0, 2000.0, 700.0), (-3500.0, 300.0, 700.0), (5000.0, 300.0, 700.0)])
    assert pc.real_distance_m(kbtp, xyz, real) == pytest.approx(300.0, abs=1e-6)
    assert pc.real_distance_m(kbtp, xyz + [0.0, 700.0, 0.0], real) == pytest.approx(1000.0, abs=1e-6)
    assert pc.real_distance_m(kbtp, np.array([[20000.0, 0.0, 700.0]]), real) is None  # nothing within 4 km


def write_folder(folder, kbtp):
    """An experiment folder in the real format: episode 0 with a pattern
    entry from the SW, a straight-in from the E, and an aircraft that lost
    separation (not counted); metrics.json written."""
    store = results.ResultStore(str(folder), CONFIG)
    episode = rows(0, ["success", "success", "loss_of_separation"])
    for row, entry in zip(episode, ("SW", "E", "N")):
        row["entry"] = entry
    store.add_episode(episode)
    tracks = {0: pattern_26(kbtp), 1: straight_in_26(kbtp), 2: straight_in_26(kbtp, y=900.0)}
    results.write_tracks_csv(store.episode_path(0, "_tracks.csv"), 0,
                             {i: [(ti, *p) for ti, p in zip(*tr)] for i, tr in tracks.items()},
                             {0: "autonomous", 1: "autonomous", 2: "autonomous"})
    store.metrics()
    return store


def write_real(folder, offset_m=300.0):
    """A real-arrivals folder: from the E to 26, the centreline `offset_m` to the north, in km."""
    os.makedirs(str(folder), exist_ok=True)
    x = np.arange(R26_X + 9000.0, R26_X - 300.0, -SPEED)
    with open(os.path.join(str(folder), "arrival_from_E_to_26.csv"), "w") as f:
        f.write("x_km,y_km,z_km\n")
        for xi in x:
            f.write("%.5f,%.5f,%.5f\n" % (xi / 1e3, offset_m / 1e3, 0.7))
    return str(folder)


def test_the_runway_transform_turns_one_runways_picture_into_the_others(kbtp):
    r08, r26 = kbtp.runway_index("08"), kbtp.runway_index("26")
    move, entry = pc.runway_transform(kbtp, r26, r08)
    # 26's threshold lands on 08's; 2 km out on 26's final and 1.4 km to its
    # pattern side (south) is 2 km out on 08's and 1.4 km to its (north).
    points = np.array([[R26_X, 0.0, 400.0], [R26_X + 2000.0, -1400.0, 700.0]])
    np.testing.assert_allclose(move(points), [[0.0, 0.0, 400.0], [-2000.0, 1400.0, 700.0]], atol=1e-9)
    back, back_entry = pc.runway_transform(kbtp, r08, r26)
    np.testing.assert_allclose(back(move(points)), points, atol=1e-9)
    assert [entry(n) for n in ("N", "NE", "E", "SW")] == ["S", "SW", "W", "NE"]
    assert back_entry(entry("NW")) == "NW" and entry("QQ") is None


def test_the_real_pilots_spread_is_to_the_other_runways_arrival_of_the_same_picture(tmp_path, kbtp):
    # write_real's E-to-26 arrival and a W-to-08 one: the same straight-in
    # picture on the two runways.
    folder = write_real(tmp_path / "real", offset_m=300.0)
    x = np.arange(-9000.0, 300.0, SPEED)
    with open(os.path.join(folder, "arrival_from_W_to_08.csv"), "w") as f:
        f.write("x_km,y_km,z_km\n")
        for xi in x:
            f.write("%.5f,%.5f,%.5f\n" % (xi / 1e3, -0.2, 0.7))
    real = pc.load_real_arrivals(kbtp, folder)
    ref = pc.reference_row(kbtp, real, per_track=True)
    rows = {t["track"]: t for t in ref["tracks"]}
    assert rows["arrival_from_E_to_26"]["counterpart"] == "arrival_from_W_to_08"
    # E to 26 flies 300 m north of 26's centreline, away from its pattern
    # side (south); turned onto 08 that is 300 m south, away from 08's
    # (north), where W to 08 flies 200 m south: 100 m apart, both ways.
    assert rows["arrival_from_E_to_26"]["real_distance_m"] == pytest.approx(100.0, abs=1.0)
    assert rows["arrival_from_W_to_08"]["real_distance_m"] == pytest.approx(100.0, abs=1.0)
    assert ref["real_distance_km"]["n"] == 2
    # A runway without the other runway's arrival of the same picture has no spread.
    os.remove(os.path.join(folder, "arrival_from_W_to_08.csv"))
    alone = pc.reference_row(kbtp, pc.load_real_arrivals(kbtp, folder), per_track=True)
    assert alone["tracks"][0]["counterpart"] is None and alone["real_distance_km"]["n"] == 0


def test_a_go_around_is_a_missed_approach_and_the_landing_is_not(kbtp):
    r = kbtp.runway_index("26")
    pat, field = kbtp.pattern_altitude_msl(), kbtp.field_elevation
    # A first approach 200 m beside the centreline (never established), a
    # low pass over the threshold, a climb out on the runway heading and a
    # circuit to a second approach that lands.
    first = [(R26_X + 2500.0, -200.0, field + 130.0), (R26_X, -200.0, field + 40.0),
             (R26_X - 1500.0, -200.0, pat - 100.0), (R26_X - 2500.0, -1400.0, pat)]
    t, xyz = pattern_26(kbtp, before=first)
    a = pc.approach(kbtp, r, t, xyz, entry="SW")
    assert a.lands and a.missed_approaches == 1
    assert pc.approach(kbtp, r, *pattern_26(kbtp), entry="SW").missed_approaches == 0
    # Passes that do not count: 400 m beside the threshold, at pattern
    # altitude, and the other way (flying the upwind of 08's direction).
    def passes(y, z, backwards=False):
        ends = [(R26_X + 1000.0, y, z), (R26_X - 1000.0, y, z)]
        return pc.missed_approaches(kbtp, r, fly(ends[::-1] if backwards else ends)[1])
    assert passes(-200.0, field + 50.0) == 1
    assert passes(-400.0, field + 50.0) == 0
    assert passes(0.0, pat + 10.0) == 0
    assert passes(0.0, field + 50.0, backwards=True) == 0


def test_summarise_reads_an_experiment_folder(tmp_path, kbtp):
    write_folder(tmp_path / "run", kbtp)
    real = pc.load_real_arrivals(kbtp, write_real(tmp_path / "real"))
    s = pc.summarise(kbtp, str(tmp_path / "run"), real, per_aircraft=True)
    assert s["landed"] == 2 and s["lands_by_definition"] == 2  # the aircraft that lost separation does not count
    assert s["straight_in"] == 1
    # The downwind share is over the pattern entry only: the straight-in neither helps nor hurts.
    assert s["flew_downwind"] == pytest.approx({"value": 1.0, "ci95": s["flew_downwind"]["ci95"], "count": 1, "n": 1})
    assert s["established_final_km"]["median"] == pytest.approx(0.5 * (2.53 + 4.0), abs=0.1)
    assert s["established_final_short"]["count"] == 0
    assert s["crossed_field_low"]["value"] == 0.0
    assert s["went_around"]["value"] == 0.0 and s["missed_approaches"]["n"] == 2
    # Only the straight-in has a real arrival (E to 26), 300 m beside its track.
    assert s["real_distance_km"]["n"] == 1 and s["real_distance_km"]["median"] == pytest.approx(0.30, abs=1e-3)
    assert [a["real_distance_m"] is None for a in s["aircraft"]] == [True, False]
    without = pc.summarise(kbtp, str(tmp_path / "run"))
    assert without["real_distance_km"]["n"] == 0 and without["flew_downwind"] == s["flew_downwind"]
    assert pc.summarise(kbtp, str(tmp_path / "empty")) is None


def test_bad_real_folders_are_refused_with_the_file_named(tmp_path, kbtp):
    with pytest.raises(FileNotFoundError, match="not a folder"):
        pc.load_real_arrivals(kbtp, str(tmp_path / "missing"))
    (tmp_path / "empty").mkdir()
    with pytest.raises(FileNotFoundError, match="no arrival_from"):
        pc.load_real_arrivals(kbtp, str(tmp_path / "empty"))
    for name, text, message in (("arrival_from_E_to_26.csv", "x_km,y_km,z_km\n1,2,abc\n", "arrival_from_E_to_26"),
                                ("arrival_from_E_to_26.csv", "x_km,y_km,z_km\n", "arrival_from_E_to_26"),
                                ("arrival_from_E_to_26.csv", "x_m,y_m,z_m\n1,2,3\n4,5,6\n", "header"),
                                ("arrival_from_QQ_to_26.csv", "x_km,y_km,z_km\n1,2,3\n4,5,6\n", "DIR one of")):
        bad = tmp_path / ("bad_" + str(abs(hash((name, text)))))
        bad.mkdir()
        (bad / name).write_text(text)
        with pytest.raises(ValueError, match=message):
            pc.load_real_arrivals(kbtp, str(bad))


@pytest.fixture(scope="module")
def real_arrivals(kbtp):
    ref = reference_dir()
    folder = ref and os.path.join(ref, "trajair_paths")
    if not folder or not os.path.isdir(folder):
        pytest.skip("shared reference tracks not found (../shared/reference/trajair_paths or $SORTS_REFERENCE_DIR)")
    return pc.load_real_arrivals(kbtp, folder)


def test_the_real_arrivals_reference_row(kbtp, real_arrivals):
    ref = pc.reference_row(kbtp, real_arrivals, per_track=True)
    assert ref["landed"] == 16 and ref["lands_by_definition"] == 16  # recorded=True continues the short ones
    straight = sorted(t["track"] for t in ref["tracks"] if t["straight_in"])
    assert straight == ["arrival_from_E_to_26", "arrival_from_W_to_08"]
    assert ref["flew_downwind"]["n"] == 14
    # Real pilots mostly fly a downwind from a pattern entry, and long finals.
    assert ref["flew_downwind"]["value"] >= 0.7
    assert 1.0 <= ref["established_final_km"]["median"] <= 2.5
    assert ref["established_final_km"]["p10"] >= kbtp.landing.min_established / 1e3 - 1e-9
    # Its distance column is the pilots' spread: each arrival against the
    # other runway's arrival of the same picture (N to 26 meets S to 08).
    pairs = {t["track"]: t["counterpart"] for t in ref["tracks"]}
    assert pairs["arrival_from_N_to_26"] == "arrival_from_S_to_08"
    assert pairs["arrival_from_E_to_26"] == "arrival_from_W_to_08" and pairs["arrival_from_W_to_08"] == "arrival_from_E_to_26"
    assert ref["real_distance_km"]["n"] == 16
    spread = {t["track"]: t["real_distance_m"] for t in ref["tracks"]}
    # The two straight-ins fly the same line; pattern entries differ by
    # hundreds of metres between two pilots.
    assert spread["arrival_from_E_to_26"] < 50.0 and spread["arrival_from_W_to_08"] < 50.0
    assert 0.4 <= ref["real_distance_km"]["median"] <= 0.9
    # Measured against itself the distance would be 0: the polyline distance has no bias.
    a = real_arrivals[("NE", kbtp.runway_index("26"))]
    assert pc.real_distance_m(kbtp, a.xyz, a.judged) == pytest.approx(0.0, abs=1e-6)


def test_the_planners_field_crossing_rule_is_the_reports_crossed_field_low(kbtp):
    # sorts/field_crossing.h prunes what this module counts: the same steps,
    # with its constants (500 ft above pattern altitude, 500 m beyond the ends, 45 deg).
    from sorts import _core
    rng = np.random.default_rng(7)
    pat = kbtp.pattern_altitude_msl()
    for r in (kbtp.runway_index("26"), kbtp.runway_index("08")):
        agree = crossings = 0
        for _ in range(3000):
            # 1 s steps near the centreline, over the field and beyond its ends, around pattern altitude.
            a = np.array([rng.uniform(-1500.0, 3000.0), rng.uniform(-60.0, 60.0), pat + rng.uniform(-100.0, 250.0)])
            b = a + np.array([rng.uniform(-60.0, 60.0), rng.uniform(-120.0, 120.0), rng.uniform(-10.0, 10.0)])
            python = len(pc.low_crossings(kbtp, r, np.array([a, b]))) == 1
            cpp = _core.crosses_field_low(kbtp, r, pc.CROSSING_ABOVE_PATTERN_M, pc.CROSSING_MARGIN_M, *a, *b)
            agree += python == cpp
            crossings += cpp
        assert agree == 3000
        assert 100 < crossings < 2900  # both answers occur
    with pytest.raises(IndexError):
        _core.crosses_field_low(kbtp, 5, 152.4, 500.0, 0, 0, 0, 1, 1, 1)
