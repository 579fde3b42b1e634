"""Wind as pilots state it, the runway in use, and random winds."""
import math

import pytest

from sorts.maps import wind


def test_compass_winds_in_the_map_frame():
    # From the west: the air moves east (+x). From the north: south (-y).
    x, y = wind.from_compass(10.0, 270.0)
    assert x == pytest.approx(10 * wind.KT) and y == pytest.approx(0.0, abs=1e-9)
    x, y = wind.from_compass(10.0, 0.0)
    assert x == pytest.approx(0.0, abs=1e-9) and y == pytest.approx(-10 * wind.KT)
    for speed, from_deg in ((12.0, 260.0), (7.0, 80.0), (3.0, 359.0)):
        back = wind.to_compass(wind.from_compass(speed, from_deg))
        assert back == pytest.approx((speed, from_deg))
    assert wind.describe((0.0, 0.0)) == "calm"
    assert wind.describe(wind.from_compass(12.0, 260.0), 5 * wind.KT) == "260/12 gusts 5"
    for bad in ((-1.0, 0.0), (float("nan"), 0.0), (5.0, float("inf")), (wind.MAX_WIND_KT + 1, 0.0)):
        with pytest.raises(ValueError, match="wind must be"):
            wind.from_compass(*bad)


def test_the_runway_in_use_follows_the_wind_and_not_in_calm_air(kbtp):
    r08, r26 = kbtp.runway_index("08"), kbtp.runway_index("26")
    for calm in (r08, r26):
        assert kbtp.runway_in_use(0.0, 0.0, calm) == calm
        assert kbtp.runway_in_use(*wind.from_compass(4.0, 80.0), calm) == calm   # below 5 kt: calm
        assert kbtp.runway_in_use(*wind.from_compass(10.0, 260.0), calm) == r26
        assert kbtp.runway_in_use(*wind.from_compass(10.0, 80.0), calm) == r08
    assert kbtp.runways[r26].headwind(*wind.from_compass(10.0, 260.0)) == pytest.approx(
        10 * wind.KT * math.cos(math.radians(10.0)))
    with pytest.raises(ValueError, match="not finite"):
        kbtp.runway_in_use(float("nan"), 0.0, r26)
    with pytest.raises(IndexError):
        kbtp.runway_in_use(0.0, 0.0, 5)


def test_random_winds_are_seeded_and_follow_the_distribution(tmp_path):
    rw = wind.load_random_wind()
    draws = [rw.draw(seed) for seed in range(400)]
    assert draws == [rw.draw(seed) for seed in range(400)]
    calm = [d for d in draws if d[0] == (0.0, 0.0, 0.0)]
    assert 0.15 < len(calm) / len(draws) < 0.35                    # calm_share 0.25
    speeds = [wind.to_compass(d[0])[0] for d in draws if d not in calm]
    assert min(speeds) >= 5.0 - 1e-9 and max(speeds) <= 15.0 + 1e-9
    assert 0.2 < sum(1 for d in draws if d[1] > 0) / (len(draws) - len(calm)) < 0.4   # gust_share 0.3
    bad = tmp_path / "w.yaml"
    bad.write_text("random_wind: {calm_share: 1.5}\n")
    with pytest.raises(ValueError, match=r"w.yaml: random_wind.calm_share"):
        wind.load_random_wind(str(bad))
    bad.write_text("random_wind: {speed: 3}\n")
    with pytest.raises(ValueError, match="unknown random_wind keys"):
        wind.load_random_wind(str(bad))
    bad.write_text("random_wind: {speed_kt: [15, 5]}\n")
    with pytest.raises(ValueError, match="low <= high"):
        wind.load_random_wind(str(bad))


def test_calm_air_is_plain_zeros_whatever_its_direction():
    # -0.0 would change the bytes of an intent query, and with them its samples.
    for from_deg in (0.0, 90.0, 180.0, 270.0, 123.0):
        x, y = wind.from_compass(0.0, from_deg)
        assert (math.copysign(1.0, x), math.copysign(1.0, y)) == (1.0, 1.0)
