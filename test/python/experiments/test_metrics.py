"""Self-play metrics on hand-made tracks with known answers."""
import math

import numpy as np
import pytest

from sorts.experiments import metrics


def straight(t, x0, y0, vx, vy, z=700.0):
    t = np.asarray(t, dtype=float)
    return t, np.column_stack([x0 + vx * t, y0 + vy * t, np.full_like(t, z)])


def test_closest_approach_and_time_below_d():
    t = np.arange(0.0, 101.0)
    # Head-on along y = 0 and y = 300: closest approach 300 m at t = 50.
    tracks = {1: straight(t, -5000, 0, 100, 0), 2: straight(t, 5000, 300, -100, 0)}
    fig = metrics.separation_figures(tracks, separation=500.0)
    assert fig[1]["closest_approach_m"] == pytest.approx(300.0)
    assert fig[2]["closest_approach_m"] == pytest.approx(300.0)
    # Horizontal distance below 500 m while |dx| < 400 m: dx = 200 |t - 50| < 400 -> t in (48, 52).
    assert fig[1]["time_below_d_s"] == pytest.approx(3.0)


def test_the_closest_approach_between_samples_counts():
    # Passing 490 m apart, sampled every 2 s at +-100 m of the closest point:
    # 500.1 m at the samples, 490 m between them.
    t = np.array([0.0, 2.0])
    tracks = {1: straight(t, -50, 490, 50, 0), 2: straight(t, 50, 0, -50, 0)}
    dist = metrics.pairwise_horizontal(tracks)[2]
    assert np.nanmin(dist) == pytest.approx(math.hypot(100.0, 490.0))
    fig = metrics.separation_figures(tracks, separation=500.0)
    assert fig[1]["closest_approach_m"] == pytest.approx(490.0)
    assert fig[1]["time_below_d_s"] == 0.0   # no sample below d
    assert metrics.segment_closest([3.0, 4.0], [3.0, 4.0]) == pytest.approx(5.0)   # no relative motion
    assert metrics.segment_closest([-1.0, 1.0], [-2.0, 1.0]) == pytest.approx(math.sqrt(2.0))   # moving apart
    np.testing.assert_allclose(metrics.segment_closest([[-10.0, 3.0], [0.0, 7.0]], [[10.0, 3.0], [5.0, 7.0]]),
                               [3.0, 7.0])


def test_an_aircraft_that_left_is_not_compared():
    t1, t2 = np.arange(0.0, 10.0), np.arange(20.0, 30.0)
    fig = metrics.separation_figures({1: straight(t1, 0, 0, 0, 0), 2: straight(t2, 10, 0, 0, 0)}, 500.0)
    assert fig[1]["closest_approach_m"] is None and fig[1]["time_below_d_s"] == 0.0


def test_reference_error_variants():
    ref = np.array([[0.0, 0.0, 700.0], [10000.0, 0.0, 700.0]])
    # Flown 200 m to the side of the reference, over its whole length.
    t, ex = straight(np.arange(0.0, 101.0), 0, 200, 100, 0)
    closest, aligned = metrics.reference_error_km(ex, ref)
    assert closest == pytest.approx(0.2)
    assert aligned == pytest.approx(0.2)
    # Flown exactly on it but only the first half: closest 0, aligned penalises the shortfall.
    t, half = straight(np.arange(0.0, 51.0), 0, 0, 100, 0)
    closest, aligned = metrics.reference_error_km(half, ref)
    assert closest == pytest.approx(0.0, abs=1e-12)
    assert aligned == pytest.approx(2.5, rel=1e-3)  # mean of |s/2 - s| over s in [0, 10 km]
    with pytest.raises(ValueError):
        metrics.reference_error_km(ex, ref[:1])


def test_wilson_interval_and_mean_interval():
    lo, hi = metrics.wilson_interval(96, 100)
    assert lo == pytest.approx(0.9016, abs=1e-3) and hi == pytest.approx(0.9843, abs=1e-3)
    assert metrics.wilson_interval(0, 10)[0] == 0.0
    m, lo, hi = metrics.mean_interval([1.0, 2.0, 3.0, 4.0])
    assert m == 2.5 and hi - m == pytest.approx(3.182 * np.std([1, 2, 3, 4], ddof=1) / 2.0)
    assert metrics.mean_interval([]) == (None, None, None)


def test_aggregate_rates():
    rows = [{"outcome": "success", "reference_error_km": 0.3, "reference_error_aligned_km": 0.5,
             "closest_approach_m": 900.0, "time_below_d_s": 0.0, "steps": 40}] * 3 + \
           [{"outcome": "loss_of_separation", "closest_approach_m": 300.0, "time_below_d_s": 4.0, "steps": 20}]
    agg = metrics.aggregate(rows)
    assert agg["success_rate"]["value"] == 0.75 and agg["los_rate"]["count"] == 1
    assert agg["reference_error_km"]["value"] == pytest.approx(0.3)
    assert agg["closest_approach_m"]["value"] == pytest.approx(750.0)
