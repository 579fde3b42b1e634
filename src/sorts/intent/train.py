"""Training the intent model: seeded, deterministic, resumable, early stopping.

``train(cfg, out_dir, ...)``:

* windows are cut once from the data set's train/ and val/ splits and cached
  in ``out_dir`` (``windows_<split>.npz``, keyed by the data settings);
* an "epoch" is ``steps_per_epoch`` batches drawn without replacement from a
  permutation seeded by (seed, epoch), and torch is re-seeded with (seed,
  epoch) at its start: an interrupted run resumed from ``last.pt`` (written
  after every epoch, atomically) continues exactly as an uninterrupted one;
* after each epoch the validation minADE_K (K = ``val_samples``, fixed noise)
  picks ``best.pt``; the learning rate decays when it stalls and training
  stops after ``patience`` epochs without improvement, at ``epochs``, or when
  ``max_minutes`` of training time are spent;
* the best model is exported, without optimiser state, to ``export``.
"""

import hashlib
import json
import os
import time

import numpy as np
import torch

from sorts.maps import airport as airport_model
from sorts.intent import evaluate as ev
from sorts.intent import features as F
from sorts.intent import windows as W
from sorts.intent.model import SocialIntentCVAE, count_parameters
from sorts.intent.predictors import LearnedPredictor, save_checkpoint


def _log(msg, quiet=False):
    if not quiet:
        print("[intent train] " + msg, flush=True)


def split_windows(cfg, split, out_dir, airport, quiet=False):
    """Windows of one split, from the cache when its settings match."""
    m, d = cfg.model, cfg.data
    stride = d.train_stride if split == "train" else d.eval_stride
    folder = os.path.join(d.folder, split)
    if not os.path.isdir(folder):
        raise FileNotFoundError("%s: no %s split (generate the data set with `make data`)" % (folder, split))
    manifest = os.path.join(d.folder, "manifest.json")
    stamp = os.path.getmtime(manifest) if os.path.isfile(manifest) else 0.0
    key = hashlib.sha1(json.dumps([os.path.abspath(folder), stamp, m.history, m.horizon, m.neighbours, stride])
                       .encode()).hexdigest()[:12]
    cache = os.path.join(out_dir, "windows_%s_%s.npz" % (split, key))
    if os.path.isfile(cache):
        with np.load(cache) as z:
            return W.Windows(**{k: z[k] for k in z.files})
    _log("cutting %s windows from %s (stride %d s) ..." % (split, folder, stride), quiet)
    from tqdm import tqdm
    files = len([f for f in os.listdir(folder) if f.endswith(".txt")])
    with tqdm(total=files, unit="scene", disable=quiet, mininterval=2) as bar:
        win = W.folder_windows(airport, folder, m.history, m.horizon, m.neighbours, stride, progress=bar)
    np.savez(cache, **{k: getattr(win, k) for k in ("ego", "others", "other_mask", "goal", "wind", "future")})
    return win


def _subset(win, n, seed):
    if len(win) <= n:
        return win
    idx = np.sort(np.random.default_rng([seed, 7]).choice(len(win), n, replace=False))
    return W.Windows(*(getattr(win, f)[idx] for f in ("ego", "others", "other_mask", "goal", "wind", "future")))


def batch_tensors(win, idx, rng, goal_dropout, neighbour_dropout):
    """A training batch: RawBatch (with goals / neighbours hidden at the
    configured rates, so the model also serves unknown goals and lone
    aircraft) and the future in the ego frame."""
    goal = win.goal[idx].copy()
    goal[rng.random(len(idx)) < goal_dropout] = -1
    mask = win.other_mask[idx].copy()
    mask[rng.random(len(idx)) < neighbour_dropout] = False
    raw = F.RawBatch(torch.from_numpy(win.ego[idx]), torch.from_numpy(win.others[idx]),
                     torch.from_numpy(mask), torch.from_numpy(goal), torch.from_numpy(win.wind[idx]))
    return raw, torch.from_numpy(win.future[idx])


def validate(model, geometry, val, samples, seed):
    model.eval()
    res = ev.min_errors(LearnedPredictor(model=model, geometry=geometry), val, ks=(samples,), seed=seed)
    model.train()
    return res


# Stopping rules may change between an interrupted run and its resumption
# (e.g. more epochs); everything else must be the same.
_STOPPING_KEYS = ("epochs", "patience", "max_minutes")


def _resumable(config_dict):
    d = json.loads(json.dumps(config_dict or {}))
    for k in _STOPPING_KEYS:
        d.get("train", {}).pop(k, None)
    return d


def train(cfg, out_dir, export=None, restart=False, quiet=False, config_dict=None):
    """Train; returns a summary dict. See the module docstring."""
    from tqdm import tqdm

    from sorts.intent import frames

    t_cfg, d_cfg = cfg.train, cfg.data
    torch.set_num_threads(max(1, t_cfg.threads))
    torch.use_deterministic_algorithms(True)
    os.makedirs(out_dir, exist_ok=True)
    airport = airport_model.load()
    geometry = F.AirportGeometry.from_airport(airport)
    train_w = _subset(split_windows(cfg, "train", out_dir, airport, quiet), d_cfg.max_train_windows, t_cfg.seed)
    val_w = _subset(split_windows(cfg, "val", out_dir, airport, quiet), d_cfg.max_val_windows, t_cfg.seed)
    if len(train_w) < t_cfg.batch_size or len(val_w) == 0:
        raise ValueError("too little data: %d training and %d validation windows (batch size %d)"
                         % (len(train_w), len(val_w), t_cfg.batch_size))
    _log("%d training windows, %d validation windows" % (len(train_w), len(val_w)), quiet)

    torch.manual_seed(t_cfg.seed)
    model = SocialIntentCVAE(cfg.model)
    opt = torch.optim.Adam(model.parameters(), lr=t_cfg.learning_rate, weight_decay=t_cfg.weight_decay)
    config_dict = config_dict or cfg.as_dict()
    state = {"epoch": 0, "best": float("inf"), "best_epoch": -1, "stale": 0, "lr": t_cfg.learning_rate,
             "elapsed_s": 0.0, "history": []}
    last, best_path = os.path.join(out_dir, "last.pt"), os.path.join(out_dir, "best.pt")
    if os.path.isfile(last) and not restart:
        ck = torch.load(last, map_location="cpu", weights_only=False)
        if _resumable(ck.get("config")) != _resumable(config_dict):
            raise ValueError("%s was trained with another configuration; pass --restart to start over" % last)
        model.load_state_dict(ck["state_dict"])
        opt.load_state_dict(ck["optimizer"])
        state = ck["state"]
        _log("resumed from %s after epoch %d (best val minADE_%d %.1f m)"
             % (last, state["epoch"], t_cfg.val_samples, state["best"]), quiet)
    _log("model: SocialIntentCVAE, %d parameters" % count_parameters(model), quiet)

    model.train()
    reason = "epochs"
    while state["epoch"] < t_cfg.epochs:
        if state["stale"] >= t_cfg.patience:
            reason = "early stopping"
            break
        if state["elapsed_s"] > 60.0 * t_cfg.max_minutes:
            reason = "time budget"
            break
        epoch = state["epoch"]
        for g in opt.param_groups:
            g["lr"] = state["lr"]
        rng = np.random.default_rng([t_cfg.seed, epoch])
        torch.manual_seed(t_cfg.seed * 100003 + epoch)
        perm = rng.permutation(len(train_w))
        steps = min(t_cfg.steps_per_epoch, len(perm) // t_cfg.batch_size)
        start = time.monotonic()
        sums = np.zeros(4)
        with tqdm(total=steps, desc="epoch %d" % (epoch + 1), unit="step", disable=quiet, mininterval=2) as bar:
            for s in range(steps):
                idx = np.sort(perm[s * t_cfg.batch_size:(s + 1) * t_cfg.batch_size])
                raw, future = batch_tensors(train_w, idx, rng, d_cfg.goal_dropout, d_cfg.neighbour_dropout)
                enc = F.encode(raw, geometry)
                future_local = frames.to_local(future, enc.origin, enc.heading)
                loss, parts = model.loss(enc, future_local, t_cfg.best_of, t_cfg.beta, t_cfg.best_of_weight)
                opt.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(model.parameters(), 5.0)
                opt.step()
                sums += (loss.item(), parts["recon"], parts["kl"], parts["best_of_ade_m"])
                if s % 20 == 0:
                    bar.set_postfix(loss="%.3f" % (sums[0] / (s + 1)), bestK="%.0fm" % (sums[3] / (s + 1)))
                bar.update(1)
        val = validate(model, geometry, val_w, t_cfg.val_samples, t_cfg.seed)
        key = "minADE_%d" % t_cfg.val_samples
        state["elapsed_s"] += time.monotonic() - start
        record = {"epoch": epoch + 1, "loss": sums[0] / steps, "recon_m": sums[1] / steps, "kl": sums[2] / steps,
                  "train_best_of_ade_m": sums[3] / steps, "lr": state["lr"], "val": val,
                  "elapsed_s": round(state["elapsed_s"], 1)}
        state["history"].append(record)
        improved = val[key] < state["best"]
        if improved:
            state.update(best=val[key], best_epoch=epoch + 1, stale=0)
            save_checkpoint(best_path, model, config_dict, geometry, {"state": state})
        else:
            state["stale"] += 1
            state["lr"] *= t_cfg.lr_decay
        state["epoch"] = epoch + 1
        save_checkpoint(last, model, config_dict, geometry, {"state": state, "optimizer": opt.state_dict()})
        _log("epoch %d: loss %.4f, val %s %.1f m, minFDE %.1f m%s (%.0f s so far)"
             % (epoch + 1, record["loss"], key, val[key], val["minFDE_%d" % t_cfg.val_samples],
                " (best)" if improved else "", state["elapsed_s"]), quiet)
    summary = {"epochs": state["epoch"], "stopped_by": reason, "best_epoch": state["best_epoch"],
               "best_val_minADE": state["best"], "train_seconds": round(state["elapsed_s"], 1),
               "parameters": count_parameters(model), "train_windows": len(train_w), "val_windows": len(val_w)}
    if export and os.path.isfile(best_path):
        ck = torch.load(best_path, map_location="cpu", weights_only=False)
        model.load_state_dict(ck["state_dict"])
        save_checkpoint(export, model, config_dict, geometry,
                        {"training": {k: v for k, v in summary.items()}, "history": state["history"]})
        _log("exported the best model (epoch %d) to %s" % (state["best_epoch"], export), quiet)
    with open(os.path.join(out_dir, "summary.json"), "w") as f:
        json.dump({"summary": summary, "history": state["history"]}, f, indent=1)
    return summary
