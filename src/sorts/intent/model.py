"""SocialIntentCVAE: a socially-aware, goal-conditioned, multi-modal
trajectory predictor in the spirit of Social-PatteRNN (written from the
published description, not from its code).

* a GRU encodes the ego's last t_obs seconds (ego frame, ``features``);
* a shared MLP encodes each of the k nearest other aircraft and a masked
  max-pool makes the interaction feature (order-free, any number <= k);
* a goal embedding (runway to land on / exit direction; slot 0 = unknown)
  and airport/wind context condition everything;
* a conditional VAE: a prior p(z | context) and, in training, a posterior
  q(z | context, future); the decoder maps (context, z) to a whole 20 s
  future as a residual over constant velocity, in the ego frame. Different
  z give different futures (K samples = K futures).

Training loss (``loss``): ELBO (reconstruction from posterior samples + beta
KL) plus a best-of-K term on prior samples, which keeps the prior's samples
spread over the real modes (the minADE_K figure the evaluation reports).
"""

import dataclasses

import torch
from torch import nn

from sorts.intent import features as F
from sorts.intent import goals

LOGVAR_MIN, LOGVAR_MAX = -8.0, 4.0
OUT_SCALE = 200.0   # m: decoder outputs and losses are in units of 200 m


@dataclasses.dataclass
class ModelConfig:
    history: int = 10          # t_obs samples (including now)
    horizon: int = 20          # predicted samples, 1 Hz
    neighbours: int = 3        # k nearest other aircraft
    hidden: int = 96           # GRU width
    neighbour_hidden: int = 48
    goal_embedding: int = 8
    context: int = 128
    latent: int = 8
    decoder_hidden: int = 256

    @classmethod
    def from_dict(cls, d):
        unknown = set(d) - set(f.name for f in dataclasses.fields(cls))
        if unknown:
            raise ValueError("unknown model keys: %s" % ", ".join(sorted(unknown)))
        return cls(**d)


def normal_noise(shape, generator=None, dtype=torch.float32):
    """Standard normal draws of shape (B, ...). ``generator``: None, one
    torch.Generator for the whole batch, or a list of B generators, one per
    row, so that a row's draws do not depend on the rows beside it (the
    intent service seeds each tree node by its content)."""
    if isinstance(generator, (list, tuple)):
        if len(generator) != shape[0]:
            raise ValueError("%d generators for a batch of %d" % (len(generator), shape[0]))
        if not generator:
            return torch.zeros(shape, dtype=dtype)
        return torch.stack([torch.randn(shape[1:], generator=g, dtype=dtype) for g in generator])
    return torch.randn(shape, generator=generator, dtype=dtype)


def _mlp(sizes, last_activation=False):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(nn.Linear(sizes[i], sizes[i + 1]))
        if i < len(sizes) - 2 or last_activation:
            layers.append(nn.ReLU())
    return nn.Sequential(*layers)


class SocialIntentCVAE(nn.Module):
    def __init__(self, cfg):
        super().__init__()
        self.cfg = cfg
        self.ego_rnn = nn.GRU(6, cfg.hidden, batch_first=True)
        self.neighbour_mlp = _mlp([F.NEIGHBOUR_FEATURES, cfg.neighbour_hidden, cfg.neighbour_hidden], True)
        self.goal_embed = nn.Embedding(goals.NUM_CODES + 1, cfg.goal_embedding)
        self.context_mlp = _mlp([cfg.hidden + cfg.neighbour_hidden + cfg.goal_embedding + F.CONTEXT_FEATURES,
                                 cfg.context, cfg.context], True)
        self.prior = nn.Linear(cfg.context, 2 * cfg.latent)
        self.future_mlp = _mlp([cfg.horizon * 3, cfg.context, cfg.context], True)
        self.posterior = _mlp([2 * cfg.context, cfg.context, 2 * cfg.latent])
        self.decoder = _mlp([cfg.context + cfg.latent, cfg.decoder_hidden, cfg.decoder_hidden, cfg.horizon * 3])

    def condition(self, enc):
        """Encoded inputs -> context vector (B, context)."""
        _, h = self.ego_rnn(enc.ego_seq)
        h = h[-1]
        if enc.neighbours.shape[1]:
            nb = self.neighbour_mlp(enc.neighbours)
            nb = nb.masked_fill(~enc.neighbour_mask.unsqueeze(-1), 0.0).amax(dim=1)   # ReLU >= 0: 0 = none
        else:
            nb = h.new_zeros((h.shape[0], self.cfg.neighbour_hidden))
        return self.context_mlp(torch.cat((h, nb, self.goal_embed(enc.goal), enc.context), dim=-1))

    def decode(self, c, z, enc):
        """(B, S, latent) latents -> (B, S, horizon, 3) futures in the ego frame [m]."""
        b, s = z.shape[:2]
        out = self.decoder(torch.cat((c.unsqueeze(1).expand(b, s, c.shape[-1]), z), dim=-1))
        cv = F.constant_velocity_local(enc, self.cfg.horizon).unsqueeze(1)
        return cv + out.view(b, s, self.cfg.horizon, 3) * OUT_SCALE

    def _prior(self, c):
        mu, logvar = self.prior(c).chunk(2, dim=-1)
        return mu, logvar.clamp(LOGVAR_MIN, LOGVAR_MAX)   # keeps the KL finite early in training

    def sample(self, enc, num_samples, generator=None):
        """K futures per sample from the prior: (B, K, horizon, 3), ego frame [m]."""
        c = self.condition(enc)
        mu, logvar = self._prior(c)
        eps = normal_noise((c.shape[0], num_samples, self.cfg.latent), generator, c.dtype)
        z = mu.unsqueeze(1) + eps * torch.exp(0.5 * logvar).unsqueeze(1)
        return self.decode(c, z, enc)

    def loss(self, enc, future_local, best_of=6, beta=1.0, best_of_weight=1.0):
        """Training loss and its parts. future_local: (B, horizon, 3) ego frame [m]."""
        c = self.condition(enc)
        p_mu, p_logvar = self._prior(c)
        f = self.future_mlp((future_local / OUT_SCALE).flatten(1))
        q_mu, q_logvar = self.posterior(torch.cat((c, f), dim=-1)).chunk(2, dim=-1)
        q_logvar = q_logvar.clamp(LOGVAR_MIN, LOGVAR_MAX)
        zq = q_mu + torch.randn_like(q_mu) * torch.exp(0.5 * q_logvar)
        recon = self.decode(c, zq.unsqueeze(1), enc)[:, 0]
        target = future_local / OUT_SCALE
        recon_err = ((recon / OUT_SCALE - target).norm(dim=-1)).mean()
        kl = 0.5 * (p_logvar - q_logvar + (q_logvar.exp() + (q_mu - p_mu) ** 2) / p_logvar.exp() - 1.0)
        kl = kl.sum(-1).mean()
        eps = torch.randn((c.shape[0], best_of, self.cfg.latent), dtype=c.dtype)
        zp = p_mu.unsqueeze(1) + eps * torch.exp(0.5 * p_logvar).unsqueeze(1)
        samples = self.decode(c, zp, enc) / OUT_SCALE
        ade = (samples - target.unsqueeze(1)).norm(dim=-1).mean(-1)         # (B, K)
        best = ade.min(dim=1).values.mean()
        total = recon_err + beta * kl + best_of_weight * best
        return total, {"recon": recon_err.item() * OUT_SCALE, "kl": kl.item(), "best_of_ade_m": best.item() * OUT_SCALE}


def count_parameters(module):
    return sum(p.numel() for p in module.parameters())
