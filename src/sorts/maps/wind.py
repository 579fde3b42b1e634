"""Wind as pilots state it (knots, the direction it blows from) in the map
frame, and the random winds of self-play scenarios.

The map frame's x axis points east and y north (config/airport.yaml, as its
compass entry directions), so "from 260 deg" is an air mass moving towards
080 deg: wind_x > 0, a headwind on runway 26. Which runway is in use for a
wind is the airport's rule (``Airport.runway_in_use``, the C++ core: the
runway most nearly into the wind, the calm-wind runway below
``runway_use.calm_wind``).
"""

import dataclasses
import math

import numpy as np
import yaml

from sorts.paths import config_path

KT = 1852.0 / 3600.0   # [m/s] per knot
MAX_WIND_KT = 60.0     # stronger than any light single flies a pattern in


def from_compass(speed_kt, from_deg):
    """Air-mass velocity (x, y) [m/s] in map of a wind of `speed_kt` knots
    blowing from compass direction `from_deg` (clockwise from north)."""
    if not (math.isfinite(speed_kt) and math.isfinite(from_deg)) or not 0.0 <= speed_kt <= MAX_WIND_KT:
        raise ValueError("wind must be 0-%g kt from a finite direction, not %r kt from %r deg"
                         % (MAX_WIND_KT, speed_kt, from_deg))
    towards = math.radians(90.0 - (from_deg + 180.0))  # map angle, CCW from +x (east)
    v = speed_kt * KT
    # + 0.0 turns -0.0 into 0.0: calm air is plain zeros whatever its direction.
    return (v * math.cos(towards) + 0.0, v * math.sin(towards) + 0.0)


def to_compass(wind_xy):
    """(speed_kt, from_deg in [0, 360)) of an air-mass velocity in map."""
    x, y = float(wind_xy[0]), float(wind_xy[1])
    speed = math.hypot(x, y) / KT
    if speed == 0.0:
        return 0.0, 0.0
    towards = math.degrees(math.atan2(y, x))
    return speed, (90.0 - towards + 180.0) % 360.0


def describe(wind_xy, gust_std=0.0):
    """A METAR-like wind: "calm", "260/12" or "260/12 gusts 5" [kt]."""
    speed, from_deg = to_compass(wind_xy)
    if speed < 0.5 and gust_std <= 0.0:
        return "calm"
    text = "%03.0f/%.0f" % (from_deg, speed)
    return text + (" gusts %.0f" % (gust_std / KT) if gust_std > 0.0 else "")


@dataclasses.dataclass(frozen=True)
class RandomWind:
    """How random scenarios draw their wind (config/random_wind.yaml)."""
    calm_share: float = 0.25           # episodes in calm air
    speed_kt: tuple = (5.0, 15.0)      # otherwise uniform in this range ...
    from_deg: tuple = (0.0, 360.0)     # ... from a direction uniform in this range
    gust_share: float = 0.3            # windy episodes that also gust ...
    gust_kt: float = 5.0               # ... with this gust strength (std per axis)

    def as_dict(self):
        return {"calm_share": self.calm_share, "speed_kt": list(self.speed_kt), "from_deg": list(self.from_deg),
                "gust_share": self.gust_share, "gust_kt": self.gust_kt}

    def draw(self, seed):
        """(wind (x, y, 0) [m/s], gust_std [m/s]) for an episode seed, from its
        own random stream (the scenario's aircraft do not change with it)."""
        rng = np.random.default_rng([int(seed), 0x57494E44])  # "WIND"
        if rng.uniform() < self.calm_share:
            return (0.0, 0.0, 0.0), 0.0
        speed = float(rng.uniform(*self.speed_kt))
        x, y = from_compass(speed, float(rng.uniform(*self.from_deg)))
        gust = self.gust_kt * KT if rng.uniform() < self.gust_share else 0.0
        return (x, y, 0.0), gust


def load_random_wind(path=None):
    """The random-wind distribution of a YAML file ({random_wind: {...}}, the
    package's config/random_wind.yaml by default); a clear error naming the
    file and key on a bad one."""
    path = path or config_path("random_wind.yaml")
    with open(path) as f:
        try:
            doc = yaml.safe_load(f) or {}
        except yaml.YAMLError as e:
            raise ValueError("%s: not YAML (%s)" % (path, e))
    section = doc.get("random_wind") if isinstance(doc, dict) else None
    if not isinstance(section, dict):
        raise ValueError("%s: needs a 'random_wind' mapping" % path)
    unknown = set(section) - {f.name for f in dataclasses.fields(RandomWind)}
    if unknown:
        raise ValueError("%s: unknown random_wind keys %s" % (path, sorted(unknown)))
    try:
        values = {k: (tuple(float(x) for x in v) if isinstance(v, list) else float(v)) for k, v in section.items()}
    except (TypeError, ValueError):
        raise ValueError("%s: random_wind values must be numbers or [low, high] pairs" % path)
    rw = RandomWind(**values)
    for share in ("calm_share", "gust_share"):
        if not 0.0 <= getattr(rw, share) <= 1.0:
            raise ValueError("%s: random_wind.%s must be in [0, 1]" % (path, share))
    for pair in ("speed_kt", "from_deg"):
        v = getattr(rw, pair)
        if len(v) != 2 or not v[0] <= v[1] or not all(math.isfinite(x) for x in v):
            raise ValueError("%s: random_wind.%s must be [low, high] with low <= high" % (path, pair))
    if not (0.0 <= rw.speed_kt[0] and rw.speed_kt[1] <= MAX_WIND_KT):
        raise ValueError("%s: random_wind.speed_kt must lie in [0, %g]" % (path, MAX_WIND_KT))
    if not 0.0 <= rw.gust_kt <= MAX_WIND_KT:
        raise ValueError("%s: random_wind.gust_kt must be in [0, %g]" % (path, MAX_WIND_KT))
    return rw
