"""The live ADS-B receiver the planners see traffic through (adsb_layer)."""
import math

import numpy as np
import pytest

from sorts.traffic import adsb_noise


def fly(receiver, ident, seconds, start=(0.0, 0.0, 700.0), velocity=(40.0, 10.0, -2.0)):
    """Reports of a straight flight at 1 Hz: (t, report or None, true position)."""
    out = []
    for t in range(seconds):
        p = np.asarray(start) + t * np.asarray(velocity)
        out.append((t, receiver.observe(ident, float(t), p, velocity), p))
    return out


def test_the_same_seed_gives_the_same_reports_and_losses():
    c = adsb_noise.LiveConfig()
    a = fly(adsb_noise.LiveReceiver(c, seed=5), 3, 300)
    b = fly(adsb_noise.LiveReceiver(c, seed=5), 3, 300)
    assert [r is None for _, r, _ in a] == [r is None for _, r, _ in b]
    assert all(np.array_equal(ra.position, rb.position) for (_, ra, _), (_, rb, _) in zip(a, b) if ra is not None)
    other = fly(adsb_noise.LiveReceiver(c, seed=6), 3, 300)
    assert [r is None for _, r, _ in a] != [r is None for _, r, _ in other]
    # An aircraft's reports do not depend on which other aircraft fly (streams per id).
    rx = adsb_noise.LiveReceiver(c, seed=5)
    mixed = []
    for t in range(300):
        rx.observe(9, float(t), (0.0, 0.0, 500.0), (30.0, 0.0, 0.0))
        p = np.array([0.0, 0.0, 700.0]) + t * np.array([40.0, 10.0, -2.0])
        mixed.append(rx.observe(3, float(t), p, (40.0, 10.0, -2.0)))
    assert [r is None for r in mixed] == [r is None for _, r, _ in a]
    # A reset with the episode's seed starts its streams anew.
    rx.reset(5)
    again = fly(rx, 3, 300)
    assert [r is None for _, r, _ in again] == [r is None for _, r, _ in a]


def test_noise_latency_and_losses_follow_the_configuration():
    c = adsb_noise.LiveConfig(horizontal_sigma_m=30.0, correlation_s=0.01, latency_s=0.5, drop_probability=0.05,
                              gap_rate_per_s=0.0)
    reports = fly(adsb_noise.LiveReceiver(c, seed=1), 1, 4000)
    kept = [(t, r, p) for t, r, p in reports if r is not None]
    assert 0.04 < 1 - len(kept) / len(reports) < 0.06
    # Each report describes the aircraft 0.5 s before the picture: where it was then, plus the error.
    err = np.array([r.position[:2] - (p[:2] - 0.5 * np.array([40.0, 10.0])) for t, r, p in kept])
    assert all(r.time == pytest.approx(t - 0.5) for t, r, _ in kept)
    assert np.std(err[:, 0]) == pytest.approx(30.0, rel=0.08) and np.std(err[:, 1]) == pytest.approx(30.0, rel=0.08)
    assert abs(np.mean(err)) < 3.0
    # Altitude in 25 ft steps, within a step of the truth (3 m jitter).
    z = np.array([r.position[2] for _, r, _ in kept])
    assert np.allclose(z / adsb_noise.ALTITUDE_STEP, np.round(z / adsb_noise.ALTITUDE_STEP))
    assert np.max(np.abs(z - np.array([p[2] - 0.5 * -2.0 for _, _, p in kept]))) < adsb_noise.ALTITUDE_STEP + 12.0


def test_outages_last_as_configured():
    c = adsb_noise.LiveConfig(drop_probability=0.0, gap_rate_per_s=0.01, gap_length_s=(10.0, 10.0))
    missing = [r is None for _, r, _ in fly(adsb_noise.LiveReceiver(c, seed=2), 1, 5000)]
    runs, n = [], 0
    for m in missing + [False]:
        if m:
            n += 1
        elif n:
            runs.append(n)
            n = 0
    assert runs and min(runs) == 10                     # 10 s each ...
    assert sum(r == 10 for r in runs) >= 0.8 * len(runs)  # ... unless one starts inside another
    assert 20 < len(runs) < 70                          # ~ 5000 s x 0.01 / s, less the overlaps


def test_a_bad_configuration_names_its_key():
    assert adsb_noise.live_config({"horizontal_sigma_m": 10}).horizontal_sigma_m == 10.0
    with pytest.raises(ValueError, match="unknown adsb keys"):
        adsb_noise.live_config({"sigma": 1}, "a.yaml")
    with pytest.raises(ValueError, match=r"a.yaml: adsb.drop_probability is out of range"):
        adsb_noise.live_config({"drop_probability": 1.5}, "a.yaml")
    with pytest.raises(ValueError, match="not finite"):
        adsb_noise.live_config({"latency_s": math.nan}, "a.yaml")
    with pytest.raises(ValueError, match="gap_length_s"):
        adsb_noise.live_config({"gap_length_s": [9, 3]}, "a.yaml")


def test_the_package_configuration_is_the_issue_condition():
    from sorts.traffic import adsb_layer

    c = adsb_layer.load_config()
    assert c.horizontal_sigma_m == 30.0 and c.drop_probability == 0.05
