"""How good a predictor is on windows, beside constant velocity.

Futures: ADE is the mean over the horizon's samples (1..20 s) of the 3D
distance [m] between a predicted and the true future; FDE the distance at
the last sample. minADE_K / minFDE_K: the best of K predicted futures (each
minimum taken separately, the usual convention), averaged over windows.
Constant velocity gives one future, so its K figures are all the same.
Best-of-K favours any sampler that spreads its futures, so it says little
about p_theta, which is what the planner uses:

p_theta: for each window, the flown primitive is the library's primitive
closest (the scorer's RMS distance, placed at "now" along the ground-track
heading, as the service places them) to what the aircraft flew over the
next 20 s; the score is its probability under the p_theta the intent
service would give (the same scorer, samples and temperature):

- nll: mean negative log-likelihood of the flown primitive [nats], computed
  in log space (log of the mean over futures of each future's softmin), so
  an unlikely primitive gives a large finite figure, never infinity;
- top1 / top5: the share of windows whose flown primitive is p_theta's most
  likely one / among its five most likely.

``uniform`` is p_theta = 1/A: nll = log A, top-k = k/A (the expectation
under random tie-breaking).
"""

import math

import torch

from sorts.intent import frames
from sorts.intent.action_probs import DEFAULT_TEMPERATURE_M, PrimitiveScorer
from sorts.intent.features import RawBatch
from sorts.intent.predictors import ConstantVelocityPredictor

P_THETA_SAMPLES = 20          # the intent service's default ~samples
TOP_K = (1, 5)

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


def _log_p_theta(scorer, futures, origin, heading):
    """log p_theta (B, A) of K futures per window, in log space:
    log (1/K sum_j softmin_j(a)) = logsumexp_j log_softmax_j(a) - log K."""
    d = scorer.distances(futures, origin, heading).double()                    # (B, A, K)
    log_soft = torch.log_softmax(-d / scorer.temperature, dim=1)
    return torch.logsumexp(log_soft, dim=2) - math.log(d.shape[2])


@torch.no_grad()
def p_theta_scores(predictor, windows, library, samples=P_THETA_SAMPLES, temperature=DEFAULT_TEMPERATURE_M,
                   seed=0, chunk=512, progress=None):
    """{"nll", "top1", "top5"} of the flown primitive under the predictor's p_theta."""
    _check(windows, predictor)
    scorer = PrimitiveScorer(library, predictor.horizon, predictor.dt, temperature)
    gen = torch.Generator().manual_seed(seed)
    n = len(windows)
    nll, hits = 0.0, {k: 0 for k in TOP_K}
    for lo in range(0, n, chunk):
        hi = min(n, lo + chunk)
        raw = raw_batch(windows, lo, hi, predictor.history_length, predictor.neighbours)
        origin, heading = raw.ego[:, -1, :], frames.heading_of(raw.ego)
        flown = torch.from_numpy(windows.future[lo:hi, :predictor.horizon]).double().unsqueeze(1)
        truth = scorer.distances(flown, origin, heading)[..., 0].argmin(dim=1)   # (B,)
        log_p = _log_p_theta(scorer, predictor.predict(raw, samples, gen).double(), origin, heading)
        nll -= float(log_p.gather(1, truth.view(-1, 1)).sum())
        order = log_p.argsort(dim=1, descending=True)
        for k in TOP_K:
            hits[k] += int((order[:, :k] == truth.view(-1, 1)).any(dim=1).sum())
        if progress:
            progress.update(hi - lo)
    out = {"nll": nll / max(n, 1)}
    out.update({"top%d" % k: hits[k] / max(n, 1) for k in TOP_K})
    return out


def uniform_scores(num_primitives):
    out = {"nll": math.log(num_primitives)}
    out.update({"top%d" % k: min(1.0, k / num_primitives) for k in TOP_K})
    return out


def evaluate(predictor, windows, seed=0, progress=None, library=None):
    """The eval JSON object: windows, model, constant_velocity (minADE /
    minFDE) and, with a primitive library, p_theta: {model,
    constant_velocity, uniform: {nll, top1, top5}}."""
    cv = ConstantVelocityPredictor({"history": predictor.history_length, "horizon": predictor.horizon})
    out = {"windows": len(windows),
           "model": min_errors(predictor, windows, seed=seed, progress=progress),
           "constant_velocity": min_errors(cv, windows, seed=seed)}
    if library is not None:
        out["p_theta"] = {"model": p_theta_scores(predictor, windows, library, seed=seed),
                          "constant_velocity": p_theta_scores(cv, windows, library, seed=seed),
                          "uniform": uniform_scores(library.size)}
    return out
