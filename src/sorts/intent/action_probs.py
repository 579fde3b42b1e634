"""From predicted futures to p_theta: a distribution over the motion primitives.

As the paper does it: every primitive, placed at the aircraft's position
"now" along its ground-track heading, is compared with every predicted
future, samples aligned in time (the primitive's S samples span 0 .. 20 s
evenly; the predicted future, with "now" as its sample at t = 0, is
interpolated linearly at those instants). The distance is the RMS over the
samples of the 3D distance [m]. Each predicted future j then votes with a
softmin over primitives,

    p(a) = 1/K  sum_j  exp(-d(a, j) / T) / sum_a' exp(-d(a', j) / T),

so a primitive matching a likely future (one many samples agree on) gets
most of the mass. T is the temperature in metres (default
``DEFAULT_TEMPERATURE_M``): primitives whose futures differ by much more than T
from every predicted future get almost nothing; ~25 m is about the RMS gap
between neighbouring airspeeds or 2-degree banks over 20 s.

The RMS (not mean) distance lets the whole batch be done with one matrix
product: |P - Q|^2 = |P|^2 + |Q|^2 - 2 P.Q. It is computed in the aircraft's
body frame (origin "now", x along its ground-track heading): there the
library is one fixed (A, S x 3) matrix, so only the K futures of each node are
rotated, not the 252 primitives; rotations keep distances, so the result is
the map-frame comparison's.
"""

import torch

DEFAULT_TEMPERATURE_M = 25.0


class PrimitiveScorer:
    """p_theta over a primitive library for batches of predicted futures."""

    def __init__(self, library, horizon, dt=1.0, temperature=DEFAULT_TEMPERATURE_M):
        if temperature <= 0:
            raise ValueError("temperature must be positive, got %r" % temperature)
        self.temperature = float(temperature)
        body = torch.as_tensor(library.body_trajectories(), dtype=torch.float32)     # (A, 3, S)
        self.body = body.permute(0, 2, 1).contiguous()                                # (A, S, 3)
        self.num_primitives, self.samples = self.body.shape[:2]
        times = torch.as_tensor(library.sample_times(), dtype=torch.float32)
        # Interpolation matrix (S, horizon + 1): future at the primitive's sample times.
        pos = (times / dt).clamp(0, horizon)
        lo = pos.floor().long().clamp(max=horizon - 1)
        frac = pos - lo
        m = torch.zeros((self.samples, horizon + 1))
        m[torch.arange(self.samples), lo] = 1 - frac
        m[torch.arange(self.samples), lo + 1] += frac
        self.interp = m
        self.horizon = horizon
        # The library flattened component-major, (A, 3 x S): x of every sample,
        # then y, then z, the layout the interpolation product below gives.
        flat = self.body.permute(0, 2, 1).reshape(self.num_primitives, -1)
        self.body_flat_t = flat.t().contiguous()                                      # (3 x S, A)
        self.body_sq = flat.pow(2).sum(dim=1)                                         # (A,)
        # Futures are read from t = dt on (t = 0 is "now", the origin): (horizon, S).
        self.interp_t = m[:, 1:].t().contiguous()

    def place(self, origin, heading):
        """All primitives from poses: (B, A, S, 3) map frame (what place_all gives)."""
        c, s = torch.cos(heading).view(-1, 1, 1), torch.sin(heading).view(-1, 1, 1)
        bx, by, bz = self.body[..., 0], self.body[..., 1], self.body[..., 2]
        return torch.stack((c * bx - s * by, s * bx + c * by, bz.expand_as(c * bx)), dim=-1) + origin.view(-1, 1, 1, 3)

    def distances(self, futures, origin, heading):
        """RMS distance (B, A, K) [m] of every primitive to every predicted future.
        futures: (B, K, horizon, 3) map frame at dt .. horizon dt."""
        return self._distances_by_future(futures, origin, heading).transpose(1, 2)

    def _distances_by_future(self, futures, origin, heading):
        """distances() laid out (B, K, A), contiguous: the softmax over
        primitives then runs along memory (over the middle axis of a
        transposed view it took four times as long)."""
        futures = futures.to(torch.float32)
        origin = origin.to(torch.float32)
        heading = heading.to(torch.float32)
        b, k = futures.shape[:2]
        rel = futures - origin.view(b, 1, 1, 3)
        # Into the body frame: rotate by -heading about z.
        c, s = torch.cos(heading).view(b, 1, 1), torch.sin(heading).view(b, 1, 1)
        body = torch.stack((c * rel[..., 0] + s * rel[..., 1], -s * rel[..., 0] + c * rel[..., 1], rel[..., 2]),
                           dim=2)                                                     # (B, K, 3, horizon)
        # At the primitive's sample times, one product for all: (B K 3, horizon) x (horizon, S).
        q = (body.reshape(b * k * 3, -1) @ self.interp_t).reshape(b * k, -1)          # (B K, 3 x S)
        d2 = (self.body_sq.view(1, -1) + q.pow(2).sum(dim=1, keepdim=True)
              - 2.0 * (q @ self.body_flat_t)) / self.samples                          # (B K, A)
        return d2.clamp_(min=0.0).sqrt_().view(b, k, self.num_primitives)

    def probabilities(self, futures, origin, heading):
        """p_theta (B, A): every row non-negative, summing to 1."""
        d = self._distances_by_future(futures, origin, heading)
        p = torch.softmax(d.mul_(-1.0 / self.temperature), dim=2).mean(dim=1)
        return p / p.sum(dim=1, keepdim=True)
