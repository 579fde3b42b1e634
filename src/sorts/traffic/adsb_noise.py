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
