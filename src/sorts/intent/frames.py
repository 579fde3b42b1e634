"""The ego-centred, heading-aligned frame the model predicts in.

Predicting in a frame whose origin is the aircraft's position "now" and whose
+x is its ground-track heading makes the model invariant to where the traffic
is and which way it flies, which is what lets a model trained on generated
traffic carry over to the real tracks. The airport itself enters only as
features (where the runway thresholds lie in that frame, height above the
field), so the pattern geometry is still learnable.

Everything here is torch, batched over the leading dimensions.
"""

import math

import torch

HEADING_BASE_STEPS = 3     # heading from the displacement over the last 3 s: ADS-B noise (3-25 m)
                           # makes a 1 s displacement (~40 m) too noisy a direction
VELOCITY_STEPS = 2         # velocity = mean over the last 2 s (the constant-velocity estimate too)
MIN_DISPLACEMENT_M = 1.0   # below this the heading is undefined; 0 is used


def heading_of(history):
    """Ground-track heading [rad] at the last sample of (..., T, 3) histories."""
    steps = min(HEADING_BASE_STEPS, history.shape[-2] - 1)
    d = history[..., -1, :2] - history[..., -1 - steps, :2]
    heading = torch.atan2(d[..., 1], d[..., 0])
    return torch.where(d.norm(dim=-1) > MIN_DISPLACEMENT_M, heading, torch.zeros_like(heading))


def velocity_of(history, dt=1.0):
    """Velocity (..., 3) [m/s] at the last sample: mean over the last VELOCITY_STEPS."""
    steps = min(VELOCITY_STEPS, history.shape[-2] - 1)
    return (history[..., -1, :] - history[..., -1 - steps, :]) / (steps * dt)


def rotation(heading):
    """cos, sin of the heading, shaped to broadcast over (..., 3) points."""
    return torch.cos(heading), torch.sin(heading)


def to_local(points, origin, heading):
    """Map-frame points (B, ..., 3) into the frame at origin (B, 3) with +x
    along heading (B,): x forward, y left, z up relative to the origin."""
    shape = (points.shape[0],) + (1,) * (points.dim() - 2)
    c, s = (v.reshape(shape) for v in rotation(heading))
    d = points - origin.reshape((points.shape[0],) + (1,) * (points.dim() - 2) + (3,))
    x = c * d[..., 0] + s * d[..., 1]
    y = -s * d[..., 0] + c * d[..., 1]
    return torch.stack((x, y, d[..., 2]), dim=-1)


def vector_to_local(vectors, heading):
    """Rotate map-frame vectors (B, ..., n>=2) by -heading (horizontal part only)."""
    shape = (vectors.shape[0],) + (1,) * (vectors.dim() - 2)
    c, s = (v.reshape(shape) for v in rotation(heading))
    x = c * vectors[..., 0] + s * vectors[..., 1]
    y = -s * vectors[..., 0] + c * vectors[..., 1]
    return torch.cat((torch.stack((x, y), dim=-1), vectors[..., 2:]), dim=-1)


def to_map(points, origin, heading):
    """Inverse of to_local: local points (B, ..., 3) back to map."""
    shape = (points.shape[0],) + (1,) * (points.dim() - 2)
    c, s = (v.reshape(shape) for v in rotation(heading))
    x = c * points[..., 0] - s * points[..., 1]
    y = s * points[..., 0] + c * points[..., 1]
    o = origin.reshape((points.shape[0],) + (1,) * (points.dim() - 2) + (3,))
    return torch.stack((x, y, points[..., 2]), dim=-1) + o


def fit_history(history, length):
    """(..., T, 3) -> (..., length, 3): keep the latest ``length`` samples, or pad
    at the old end by repeating the oldest one (an aircraft that has just
    appeared). Padding makes the oldest part look stationary, which the model
    sees in training too (windows at the start of tracks are padded alike)."""
    t = history.shape[-2]
    if t >= length:
        return history[..., t - length:, :]
    pad = history[..., :1, :].expand(*history.shape[:-2], length - t, 3)
    return torch.cat((pad, history), dim=-2)


def wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi
