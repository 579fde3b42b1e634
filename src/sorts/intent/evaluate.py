"""minADE_K / minFDE_K of a predictor on windows, beside constant velocity.

ADE: mean over the horizon's samples (1..20 s) of the 3D distance [m]
between a predicted and the true future; FDE: the distance at the last
sample. minADE_K / minFDE_K: the best of K predicted futures (each minimum
taken separately, the usual convention), averaged over windows. Constant
velocity gives one future, so its K figures are all the same.
"""

import torch

from sorts.intent.features import RawBatch
from sorts.intent.predictors import ConstantVelocityPredictor

KS = (5, 20)


def raw_batch(windows, lo, hi, history, neighbours):
    """Windows[lo:hi] as a RawBatch holding the latest ``history`` samples and
    the first ``neighbours`` others (the predictor's own sizes)."""
    t = history
    return RawBatch(torch.from_numpy(windows.ego[lo:hi, -t:]).double(),
                    torch.from_numpy(windows.others[lo:hi, :neighbours, -t:]).double(),
                    torch.from_numpy(windows.other_mask[lo:hi, :neighbours]),
                    torch.from_numpy(windows.goal[lo:hi]),
                    torch.from_numpy(windows.wind[lo:hi]).double())


def _check(windows, predictor):
    if windows.ego.shape[1] < predictor.history_length:
        raise ValueError("windows hold %d history samples, the predictor needs %d"
                         % (windows.ego.shape[1], predictor.history_length))
    if windows.future.shape[1] < predictor.horizon:
        raise ValueError("windows hold %d future samples, the predictor predicts %d"
                         % (windows.future.shape[1], predictor.horizon))


@torch.no_grad()
def min_errors(predictor, windows, ks=KS, seed=0, chunk=1024, progress=None):
    """{"minADE_K": m, "minFDE_K": m for K in ks} of one predictor."""
    _check(windows, predictor)
    gen = torch.Generator().manual_seed(seed)
    sums = {k: [0.0, 0.0] for k in ks}
    n = len(windows)
    for lo in range(0, n, chunk):
        hi = min(n, lo + chunk)
        raw = raw_batch(windows, lo, hi, predictor.history_length, predictor.neighbours)
        truth = torch.from_numpy(windows.future[lo:hi, :predictor.horizon]).double().unsqueeze(1)
        for k in ks:
            pred = predictor.predict(raw, k, gen).double()
            d = (pred - truth).norm(dim=-1)                      # (B, K, H)
            sums[k][0] += float(d.mean(-1).min(1).values.sum())
            sums[k][1] += float(d[..., -1].min(1).values.sum())
        if progress:
            progress.update(hi - lo)
    out = {}
    for k in ks:
        out["minADE_%d" % k] = sums[k][0] / max(n, 1)
        out["minFDE_%d" % k] = sums[k][1] / max(n, 1)
    return out


def evaluate(predictor, windows, seed=0, progress=None):
    """The eval JSON object: windows, model, constant_velocity."""
    cv = ConstantVelocityPredictor({"history": predictor.history_length, "horizon": predictor.horizon})
    return {"windows": len(windows),
            "model": min_errors(predictor, windows, seed=seed, progress=progress),
            "constant_velocity": min_errors(cv, windows, seed=seed)}
