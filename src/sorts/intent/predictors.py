"""Predictors: anything that turns traffic histories into K futures per aircraft.

The interface the service, the evaluation and p_theta use is small:

    class MyPredictor(Predictor):
        def __init__(self, options):      # dict of rosparams / CLI options
            self.history_length = 10      # samples it reads (1 Hz, incl. now)
            self.horizon = 20             # samples it predicts (1 Hz)
            self.neighbours = 3           # other aircraft it reads (0: none)
        def predict(self, raw, num_samples, generator=None):
            ...                           # RawBatch -> (B, K, horizon, 3) map frame [m]

``generator`` is None, a torch.Generator, or a list of one generator per
batch row: the service passes one per tree node, seeded by the node's content,
so that a node's futures do not depend on what else is in its batch (draw with
``model.normal_noise(shape, generator)``, which takes all three).

``make_predictor("module.path:ClassName", options)`` loads a user's class;
``learned`` (the trained SocialIntentCVAE) and ``constant_velocity`` are the
built-in names.
"""

import importlib
import os

import torch

from sorts.intent import features as F
from sorts.intent import frames
from sorts.intent.model import ModelConfig, SocialIntentCVAE
from sorts.paths import config_path

CHECKPOINT_FORMAT = "sorts-intent-v1"


class CheckpointError(RuntimeError):
    """A missing, unreadable or inconsistent intent-model checkpoint."""


class Predictor:
    history_length = 10
    horizon = 20
    neighbours = 0
    dt = 1.0

    def predict(self, raw, num_samples, generator=None):
        raise NotImplementedError


class ConstantVelocityPredictor(Predictor):
    """Straight on at the velocity of the last 2 s (``frames.velocity_of``),
    climb or descent included; the same future K times."""

    def __init__(self, options=None):
        options = options or {}
        self.history_length = int(options.get("history", 10))
        self.horizon = int(options.get("horizon", 20))
        self.neighbours = 0

    def predict(self, raw, num_samples, generator=None):
        v = frames.velocity_of(raw.ego, self.dt)                                  # (B, 3)
        t = torch.arange(1, self.horizon + 1, dtype=raw.ego.dtype) * self.dt
        fut = raw.ego[:, -1, :].unsqueeze(1) + v.unsqueeze(1) * t.view(1, -1, 1)
        return fut.unsqueeze(1).expand(-1, num_samples, -1, -1)


def save_checkpoint(path, model, config_dict, airport_geometry, extra=None):
    payload = {"format": CHECKPOINT_FORMAT, "config": config_dict,
               "airport": {"thresholds": [list(t) for t in airport_geometry.thresholds],
                           "field_elevation": airport_geometry.field_elevation},
               "state_dict": model.state_dict()}
    payload.update(extra or {})
    tmp = path + ".tmp"
    torch.save(payload, tmp)
    os.replace(tmp, path)          # never a half-written checkpoint after an interruption


def load_checkpoint(path):
    """(model in eval mode, airport geometry, payload); CheckpointError with a
    clear message for a missing or corrupt file."""
    if not os.path.isfile(path):
        raise CheckpointError("intent-model checkpoint %s does not exist (train one with `sorts intent train`)" % path)
    try:
        payload = torch.load(path, map_location="cpu", weights_only=False)
    except Exception as e:  # torch raises many kinds for a damaged file
        raise CheckpointError("intent-model checkpoint %s is unreadable (%s: %s)" % (path, type(e).__name__, e)) from None
    if not isinstance(payload, dict) or payload.get("format") != CHECKPOINT_FORMAT:
        raise CheckpointError("%s is not a %s intent-model checkpoint" % (path, CHECKPOINT_FORMAT))
    try:
        cfg = ModelConfig.from_dict(payload["config"]["model"])
        model = SocialIntentCVAE(cfg)
        model.load_state_dict(payload["state_dict"])
        geo = F.AirportGeometry(tuple(tuple(float(v) for v in t) for t in payload["airport"]["thresholds"]),
                                float(payload["airport"]["field_elevation"]))
    except (KeyError, TypeError, ValueError, RuntimeError) as e:
        raise CheckpointError("intent-model checkpoint %s does not match the model (%s)" % (path, e)) from None
    model.eval()
    return model, geo, payload


def default_checkpoint():
    return config_path("intent_model.pt")


class LearnedPredictor(Predictor):
    """The trained SocialIntentCVAE; options: ``checkpoint`` (default
    config/intent_model.pt)."""

    def __init__(self, options=None, model=None, geometry=None):
        options = options or {}
        if model is None:
            model, geometry, _ = load_checkpoint(options.get("checkpoint") or default_checkpoint())
        self.model, self.geometry = model, geometry
        self.history_length = model.cfg.history
        self.horizon = model.cfg.horizon
        self.neighbours = model.cfg.neighbours

    @torch.no_grad()
    def predict(self, raw, num_samples, generator=None):
        enc = F.encode(raw.to(torch.float32), self.geometry, self.dt)
        local = self.model.sample(enc, num_samples, generator)                  # (B, K, H, 3)
        b, k = local.shape[:2]
        return frames.to_map(local.reshape(b, k * self.horizon, 3), enc.origin, enc.heading).view(b, k, self.horizon, 3)


BUILT_IN = {"learned": LearnedPredictor, "constant_velocity": ConstantVelocityPredictor}


def make_predictor(name, options=None):
    """A predictor by built-in name or ``package.module:ClassName``."""
    if name in BUILT_IN:
        return BUILT_IN[name](options)
    if ":" not in name:
        raise ValueError("unknown predictor %r: use %s or 'package.module:ClassName'"
                         % (name, " or ".join(sorted(BUILT_IN))))
    module_name, class_name = name.split(":", 1)
    try:
        cls = getattr(importlib.import_module(module_name), class_name)
    except (ImportError, AttributeError) as e:
        raise ValueError("cannot load predictor class %s: %s" % (name, e)) from None
    return cls(options)
