"""What an ADS-B receiver makes of a true flight.

Positions carry a few metres to tens of metres of horizontal error (the
navigation accuracy category varies by transponder, so the error level is
drawn per aircraft, and it is correlated over a few seconds, as GNSS errors
are). Altitude is barometric, reported in 25 ft steps, with a little
jitter before the rounding. Samples are occasionally missing, singly or in
short gaps; the first and last samples are always kept, so a track's extent
is the flight's.
"""

import dataclasses

import numpy as np

FT = 0.3048
ALTITUDE_STEP = 25.0 * FT


@dataclasses.dataclass
class NoiseConfig:
    horizontal_sigma_m: tuple = (1.0, 8.0)   # per-aircraft range of the horizontal error's std
    correlation_s: float = 5.0               # time constant of the horizontal error
    altitude_jitter_m: float = 3.0           # before quantisation to 25 ft
    drop_probability: float = 0.01           # a single sample missing
    gap_rate_per_s: float = 1.0 / 600.0      # start of a multi-second gap
    gap_length_s: tuple = (2, 10)

    def validate(self):
        lo, hi = self.horizontal_sigma_m
        if not 0.0 <= lo <= hi:
            raise ValueError("horizontal noise range must satisfy 0 <= min <= max, got %s" % (self.horizontal_sigma_m,))
        if not 0.0 <= self.drop_probability < 1.0:
            raise ValueError("drop probability must be in [0, 1), got %g" % self.drop_probability)


def horizontal_error(rng, n, sigma, correlation_s):
    """(n, 2) first-order Gauss-Markov error with stationary std ``sigma``."""
    a = np.exp(-1.0 / max(correlation_s, 1e-6))
    drive = rng.normal(0.0, sigma * np.sqrt(1.0 - a * a), size=(n, 2))
    err = np.empty((n, 2))
    err[0] = rng.normal(0.0, sigma, size=2)
    for i in range(1, n):
        err[i] = a * err[i - 1] + drive[i]
    return err


def quantise_altitude(z, rng, jitter):
    """Barometric altitude as reported: jittered, then rounded to 25 ft."""
    noisy = z + rng.normal(0.0, jitter, size=len(z))
    return np.round(noisy / ALTITUDE_STEP) * ALTITUDE_STEP


def kept_samples(rng, n, config):
    """Boolean mask of the samples that were received."""
    keep = rng.random(n) >= config.drop_probability
    starts = np.flatnonzero(rng.random(n) < config.gap_rate_per_s)
    for s in starts:
        keep[s:s + rng.integers(config.gap_length_s[0], config.gap_length_s[1] + 1)] = False
    keep[0] = keep[-1] = True
    return keep


def observe(t, xyz, rng, config):
    """(t, xyz) as received: noisy, quantised, with samples missing."""
    n = len(t)
    sigma = rng.uniform(*config.horizontal_sigma_m)
    out = np.array(xyz, dtype=float)
    out[:, :2] += horizontal_error(rng, n, sigma, config.correlation_s)
    out[:, 2] = quantise_altitude(out[:, 2], rng, config.altitude_jitter_m)
    keep = kept_samples(rng, n, config)
    # Centimetres are far below the receiver's resolution; rounding keeps the files short.
    return np.asarray(t)[keep], np.round(out[keep], 2)


# ---- the live layer: what planners see in self-play (sorts.traffic.adsb_layer) ----------------

@dataclasses.dataclass(frozen=True)
class LiveConfig:
    """ADS-B as the planners receive it (config/adsb.yaml). The horizontal
    error is one level for every aircraft (a NACp-style accuracy: `sigma`
    per axis), correlated over `correlation_s` as GNSS errors are."""
    horizontal_sigma_m: float = 30.0    # std of each horizontal error component
    correlation_s: float = 5.0          # its time constant
    altitude_jitter_m: float = 3.0      # before quantisation to 25 ft
    velocity_sigma_mps: float = 0.5     # ground-velocity error per axis (NACv 2: < 3 m/s, 95 %)
    latency_s: float = 0.5              # a report describes the aircraft this long before it arrives
    report_period_s: float = 1.0        # one position report per second
    drop_probability: float = 0.05      # a single report lost
    gap_rate_per_s: float = 1.0 / 300.0  # start of an outage: the aircraft missing ...
    gap_length_s: tuple = (5.0, 15.0)   # ... for this long (uniform)

    def as_dict(self):
        return {f.name: (list(v) if isinstance(v, tuple) else v)
                for f, v in ((f, getattr(self, f.name)) for f in dataclasses.fields(self))}


def live_config(values, source="<dict>"):
    """A LiveConfig from a mapping (config/adsb.yaml's `adsb`), with a clear
    error naming the source and key."""
    if not isinstance(values, dict):
        raise ValueError("%s: adsb must be a mapping" % source)
    known = {f.name for f in dataclasses.fields(LiveConfig)}
    unknown = set(values) - known
    if unknown:
        raise ValueError("%s: unknown adsb keys %s (known: %s)" % (source, sorted(unknown), sorted(known)))
    out = {}
    for k, v in values.items():
        try:
            out[k] = tuple(float(x) for x in v) if k == "gap_length_s" else float(v)
        except (TypeError, ValueError):
            raise ValueError("%s: adsb.%s must be a number%s" % (source, k, " pair" if k == "gap_length_s" else ""))
        if not all(np.isfinite(x) for x in (out[k] if isinstance(out[k], tuple) else (out[k],))):
            raise ValueError("%s: adsb.%s is not finite" % (source, k))
    c = LiveConfig(**out)
    checks = [("horizontal_sigma_m", c.horizontal_sigma_m >= 0), ("correlation_s", c.correlation_s > 0),
              ("altitude_jitter_m", c.altitude_jitter_m >= 0), ("velocity_sigma_mps", c.velocity_sigma_mps >= 0),
              ("latency_s", 0 <= c.latency_s <= 5), ("report_period_s", c.report_period_s > 0),
              ("drop_probability", 0 <= c.drop_probability < 1), ("gap_rate_per_s", c.gap_rate_per_s >= 0),
              ("gap_length_s", len(c.gap_length_s) == 2 and 0 <= c.gap_length_s[0] <= c.gap_length_s[1])]
    for key, ok in checks:
        if not ok:
            raise ValueError("%s: adsb.%s is out of range (%r)" % (source, key, getattr(c, key)))
    return c


@dataclasses.dataclass
class Report:
    """One received position report: the aircraft as it was at `time`."""
    time: float
    position: np.ndarray   # (3,) [m] map, z MSL (25 ft steps)
    velocity: np.ndarray   # (3,) [m/s] ground velocity


class _Transmitter:
    """One aircraft's reports as the receiver gets them: its own random
    stream, so what it shows depends only on (seed, id) and its flight."""

    def __init__(self, seed, ident, config):
        self.rng = np.random.default_rng([int(seed) & 0x7FFFFFFF, int(ident) & 0x7FFFFFFF, 0x41445342])  # "ADSB"
        self.config = config
        self.error = self.rng.normal(0.0, config.horizontal_sigma_m, size=2)
        self.last_report = None    # time of the last report due
        self.gap_until = -np.inf

    def report(self, t, position, velocity):
        """The report due at picture time t (None when none is due or it is
        lost). Every draw is made whether or not the report is lost, so one
        aircraft's losses do not shift another's noise."""
        c = self.config
        if self.last_report is not None and t - self.last_report < c.report_period_s - 1e-6:
            return None
        dt = c.report_period_s if self.last_report is None else t - self.last_report
        self.last_report = t
        a = np.exp(-dt / c.correlation_s)
        self.error = a * self.error + self.rng.normal(0.0, c.horizontal_sigma_m * np.sqrt(1.0 - a * a), size=2)
        v = np.asarray(velocity, dtype=float)
        seen = np.asarray(position, dtype=float) - c.latency_s * v   # where it was when it sent the report
        seen[:2] += self.error
        seen[2:] = quantise_altitude(seen[2:], self.rng, c.altitude_jitter_m)
        vel = v.copy()
        vel[:2] += self.rng.normal(0.0, c.velocity_sigma_mps, size=2)
        dropped = self.rng.random() < c.drop_probability
        if self.rng.random() < 1.0 - np.exp(-c.gap_rate_per_s * dt):
            self.gap_until = max(self.gap_until, t + self.rng.uniform(*c.gap_length_s))
        if dropped or t < self.gap_until:
            return None
        return Report(t - c.latency_s, seen, vel)


class LiveReceiver:
    """What ADS-B shows of every aircraft, report by report, deterministic
    for a seed: the same seed and the same flights give the same reports,
    errors and losses. One receiver serves every planner: they receive the
    same broadcasts (the error is the transmitter's navigation error)."""

    def __init__(self, config, seed=0):
        self.config = config
        self.seed = int(seed)
        self.transmitters = {}

    def reset(self, seed):
        """A new episode: its own seed, every aircraft's stream anew."""
        self.seed = int(seed)
        self.transmitters.clear()

    def observe(self, ident, t, position, velocity):
        tx = self.transmitters.get(ident)
        if tx is None:
            tx = self.transmitters[ident] = _Transmitter(self.seed, ident, self.config)
        return tx.report(float(t), position, velocity)
