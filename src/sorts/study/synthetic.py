"""A synthetic study folder with known effects, to test the analysis on and
to show what a study's output looks like before pilots fly it.

Each participant flies one session of three trials (one per second pilot,
in a random order, in one of the six scenarios) and rates each second pilot.
Ratings come from a latent quality per second pilot (`quality`, default:
human and SoRTS alike, the baseline 1.2 points lower), a participant's own
leniency and trial noise, on the 5-point scale; *collision risk* and
*abrupt* are worded negatively and fall with quality. *trustworthy* is
planted to follow *predictable* and *comfort*, *a human* to follow
*smoothness*. Reference error and LS duration follow the second pilot too
(the baseline strays and loses separation). The analysis must recover all
of that.
"""

import numpy as np

from sorts.study import protocol, records

DEFAULT_QUALITY = {"human": 0.0, "sorts": 0.0, "baseline": -1.2}


def _rate(value):
    return int(np.clip(np.rint(value), 1, 5))


def rows(participants=26, seed=1, quality=None):
    quality = dict(DEFAULT_QUALITY, **(quality or {}))
    rng = np.random.default_rng(seed)
    out = []
    for k in range(participants):
        who = "P%02d" % (k + 1)
        leniency = rng.normal(0.0, 0.5)
        scenario = protocol.SCENARIOS[k % len(protocol.SCENARIOS)]
        order_seed = int(rng.integers(0, 2 ** 31 - 1))
        order = protocol.trial_order(order_seed)
        for trial, pilot in enumerate(order, start=1):
            q = quality[pilot]
            base = 3.6 + q + leniency
            r = {name: _rate(base + rng.normal(0.0, 0.6)) for name in records.RATINGS}
            r["collision_risk"] = _rate(2.4 - q - 0.5 * leniency + rng.normal(0.0, 0.6))
            r["abrupt"] = _rate(2.3 - q + rng.normal(0.0, 0.6))
            r["trustworthy"] = _rate(0.6 * r["predictable"] + 0.4 * r["comfort"] + rng.normal(0.0, 0.4))
            r["human_like"] = _rate(0.8 * r["smoothness"] + 0.5 + rng.normal(0.0, 0.5))
            ls = float(rng.exponential(25.0)) if pilot == "baseline" and rng.random() < 0.6 else 0.0
            r.update(participant=who, session=1, scenario=scenario, trial=trial, second_pilot=pilot,
                     order_seed=order_seed, outcome="success" if ls == 0.0 else "loss_of_separation",
                     ls_duration_s=round(ls, 1),
                     reference_error_km=round(float(rng.normal(1.0 if pilot == "baseline" else 0.55, 0.12)), 3),
                     closest_approach_m=round(float(rng.uniform(300.0, 600.0) if ls else rng.uniform(700.0, 3000.0))),
                     participant_outcome="success", participant_delay_s=None, rated_by="synthetic",
                     started="synthetic")
            out.append(r)
    return out


def write(folder, participants=26, seed=1, quality=None):
    """Append a synthetic study to `folder`'s trials.csv; returns its rows."""
    data = rows(participants, seed, quality)
    records.append(folder, data)
    return data
