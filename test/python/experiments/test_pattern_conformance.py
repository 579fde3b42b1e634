"""How a landing was flown, on hand-made tracks: a rectangular pattern, a
cut onto a short final, a long straight-in, and a folder of results."""
import numpy as np
import pytest

from sorts.experiments import pattern_conformance as pc
from sorts.experiments import results
from test_results import CONFIG, rows

SPEED = 50.0  # [m/s], sampled at 1 Hz as the experiments write tracks


def fly(points, speed=SPEED):
    """(t, xy) along a polyline at constant speed, one sample a second."""
    points = np.asarray(points, float)
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.r_[0.0, np.cumsum(seg)]
    at = np.arange(0.0, s[-1], speed)
    xy = np.c_[np.interp(at, s, points[:, 0]), np.interp(at, s, points[:, 1])]
    return at / speed, xy


def test_a_rectangular_pattern_flies_downwind_and_a_long_final(kbtp):
    r = kbtp.runway_index("26")
    legs = kbtp.pattern_legs(r)
    t, xy = fly([legs.entry_start, legs.downwind_entry, legs.base_start, legs.final_start, legs.threshold])
    a = pc.approach(kbtp, r, t, xy)
    downwind_m = np.linalg.norm(np.asarray(legs.base_start) - np.asarray(legs.downwind_entry))
    assert a.flew_downwind
    # The part of the downwind abeam the runway (give or take 1 km) counts.
    assert 0.5 * downwind_m / SPEED <= a.downwind_s <= downwind_m / SPEED + 1
    final_m = np.linalg.norm(np.asarray(legs.final_start) - np.asarray(legs.threshold))
    # The first 1 Hz step after the base-to-final corner cuts across it.
    assert final_m - 2 * SPEED - 1 <= a.final_m <= final_m


def test_a_cut_onto_a_short_final_is_told_apart(kbtp):
    r = kbtp.runway_index("26")
    rwy = kbtp.runways[r]
    d, n = np.asarray(rwy.direction()), np.asarray(rwy.pattern_normal())
    thr = np.asarray(rwy.threshold)
    # From 4 km out on the pattern side, 35 degrees to the centreline, joining it 300 m out.
    join = thr - 300.0 * d
    start = join - 4000.0 * (np.cos(np.radians(35)) * d - np.sin(np.radians(35)) * n)
    a = pc.approach(kbtp, r, *fly([start, join, thr]))
    assert not a.flew_downwind and a.downwind_s == 0.0
    assert a.final_m < 400.0
    # A straight-in from 6 km out is no downwind, but a long final.
    b = pc.approach(kbtp, r, *fly([thr - 6000.0 * d, thr]))
    assert not b.flew_downwind and b.final_m == pytest.approx(6000.0, abs=SPEED + 1)


def test_a_track_that_ends_as_it_enters_the_goal_keeps_its_final(kbtp):
    # Aligned from 3 km out; the last 1 Hz step, into the goal region, still
    # shows the end of a correction 35 degrees off the runway heading.
    r = kbtp.runway_index("26")
    rwy = kbtp.runways[r]
    d, n = np.asarray(rwy.direction()), np.asarray(rwy.pattern_normal())
    thr = np.asarray(rwy.threshold)
    t, xy = fly([thr - 3000.0 * d, thr - 1300.0 * d])
    last = xy[-1] + SPEED * (np.cos(np.radians(35)) * d + np.sin(np.radians(35)) * n)
    t, xy = np.r_[t, t[-1] + 1.0], np.vstack([xy, last])
    a = pc.approach(kbtp, r, t, xy)
    assert a.final_m == pytest.approx(3000.0, abs=SPEED + 1)
    assert pc.approach(kbtp, r, t[:1], xy[:1]) is None  # one sample: no approach to judge


def test_summarise_reads_an_experiment_folder(tmp_path, kbtp):
    r = kbtp.runway_index("26")
    legs = kbtp.pattern_legs(r)
    thr = np.asarray(kbtp.runways[r].threshold)
    d = np.asarray(kbtp.runways[r].direction())
    store = results.ResultStore(str(tmp_path), CONFIG)
    store.add_episode(rows(0, ["success", "success", "loss_of_separation"]))
    tracks = {0: fly([legs.entry_start, legs.downwind_entry, legs.base_start, legs.final_start, legs.threshold]),
              1: fly([thr - 6000.0 * d, thr]),
              2: fly([thr - 9000.0 * d, thr - 8000.0 * d])}
    results.write_tracks_csv(store.episode_path(0, "_tracks.csv"), 0,
                             {i: [(ti, x, y, 600.0) for ti, (x, y) in zip(*tr)] for i, tr in tracks.items()},
                             {0: "autonomous", 1: "autonomous", 2: "autonomous"})
    s = pc.summarise(kbtp, str(tmp_path))
    assert s["landed"] == 2  # the aircraft that lost separation does not count
    assert s["flew_downwind"]["value"] == pytest.approx(0.5)
    assert s["final_km_median"] == pytest.approx(0.5 * (6.0 + np.linalg.norm(
        np.asarray(legs.final_start) - thr) / 1e3), abs=0.1)
    assert pc.summarise(kbtp, str(tmp_path / "empty")) is None
