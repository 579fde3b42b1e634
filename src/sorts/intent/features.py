"""Raw traffic histories -> the model's inputs, in the ego frame.

One function, ``encode``, serves training, evaluation and the ROS service, so
the model always sees the same features. Its input is a ``RawBatch``: for
each sample, the ego's history and those of up to ``k`` other aircraft (map
frame, 1 Hz, oldest first), their goal codes and the wind.

Features (all in the ego-centred heading-aligned frame, ``frames``):

* ``ego_seq`` (B, T-1, 6): per-step displacement [m/s / VEL_SCALE] and
  position relative to now [/ POS_SCALE] of the ego's history;
* ``neighbours`` (B, k, 8): per other aircraft, position now [/ NB_POS_SCALE],
  velocity [/ VEL_SCALE], height difference, distance, and its mask column;
* ``context`` (B, 9): ego velocity, height above the field, the two runway
  thresholds in the ego frame, wind in the ego frame;
* ``goal`` (B,): goal code + 1 (0 = unknown) for an embedding.
"""

import dataclasses

import torch

from sorts.intent import frames

VEL_SCALE = 40.0          # m/s: typical pattern ground speed
POS_SCALE = 300.0         # m: history extent
NB_POS_SCALE = 2000.0     # m: neighbours that matter are within a few km
ALT_SCALE = 300.0         # m: about pattern altitude above the field
RWY_SCALE = 3000.0        # m
WIND_SCALE = 10.0         # m/s
NEIGHBOUR_FEATURES = 8
CONTEXT_FEATURES = 10


@dataclasses.dataclass
class AirportGeometry:
    """What the features need of the airport: two threshold points and the field
    elevation (from config/airport.yaml, stored in the checkpoint)."""
    thresholds: tuple = ((0.0, 0.0), (1470.0, 0.0))
    field_elevation: float = 380.0

    @classmethod
    def from_airport(cls, airport):
        th = tuple((float(r.threshold[0]), float(r.threshold[1])) for r in airport.runways[:2])
        return cls(th, float(airport.field_elevation))


@dataclasses.dataclass
class RawBatch:
    ego: torch.Tensor            # (B, T, 3) map frame [m]
    others: torch.Tensor         # (B, k, T, 3) map frame [m] (anything where mask is False)
    other_mask: torch.Tensor     # (B, k) bool
    goal: torch.Tensor           # (B,) int64 goal code (-1 unknown)
    wind: torch.Tensor           # (B, 2) [m/s]

    def to(self, dtype):
        return RawBatch(self.ego.to(dtype), self.others.to(dtype), self.other_mask.bool(), self.goal.long(),
                        self.wind.to(dtype))


@dataclasses.dataclass
class Encoded:
    ego_seq: torch.Tensor
    neighbours: torch.Tensor
    neighbour_mask: torch.Tensor
    context: torch.Tensor
    goal: torch.Tensor
    origin: torch.Tensor         # (B, 3) ego position now (map)
    heading: torch.Tensor        # (B,) ego ground-track heading
    velocity_local: torch.Tensor # (B, 3) ego velocity in the ego frame [m/s]


def encode(raw, airport, dt=1.0):
    """RawBatch -> Encoded (see module docstring)."""
    ego = raw.ego
    origin = ego[:, -1, :]
    heading = frames.heading_of(ego)
    local = frames.to_local(ego, origin, heading)                 # (B, T, 3)
    steps = (local[:, 1:] - local[:, :-1]) / (dt * VEL_SCALE)
    ego_seq = torch.cat((steps, local[:, 1:] / POS_SCALE), dim=-1)
    v_local = frames.vector_to_local(frames.velocity_of(ego, dt), heading)

    b, k = raw.other_mask.shape
    if k:
        now = frames.to_local(raw.others[:, :, -1, :], origin, heading)       # (B, k, 3)
        vel = frames.vector_to_local(frames.velocity_of(raw.others, dt), heading)
        dist = now[..., :2].norm(dim=-1, keepdim=True)
        mask = raw.other_mask.unsqueeze(-1).to(ego.dtype)
        nb = torch.cat((now[..., :2] / NB_POS_SCALE, vel / VEL_SCALE, now[..., 2:] / ALT_SCALE,
                        dist / NB_POS_SCALE, mask), dim=-1) * mask
    else:
        nb = ego.new_zeros((b, 0, NEIGHBOUR_FEATURES))
    th = torch.tensor(airport.thresholds, dtype=ego.dtype)                    # (2, 2)
    th3 = torch.cat((th, th.new_full((2, 1), airport.field_elevation)), dim=-1)
    th_local = frames.to_local(th3.unsqueeze(0).expand(b, 2, 3), origin, heading)[..., :2] / RWY_SCALE
    wind_local = frames.vector_to_local(raw.wind, heading) / WIND_SCALE
    agl = (origin[:, 2:] - airport.field_elevation) / ALT_SCALE
    context = torch.cat((v_local / VEL_SCALE, agl, th_local.reshape(b, 4), wind_local), dim=-1)
    goal = (raw.goal.clamp(min=-1) + 1).long()
    return Encoded(ego_seq, nb, raw.other_mask, context, goal, origin, heading, v_local)


def constant_velocity_local(encoded, horizon, dt=1.0):
    """The constant-velocity future (B, horizon, 3) in the ego frame, at dt .. horizon dt."""
    t = torch.arange(1, horizon + 1, dtype=encoded.velocity_local.dtype) * dt
    return encoded.velocity_local.unsqueeze(1) * t.view(1, -1, 1)
