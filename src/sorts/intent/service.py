"""The /intent/query service's logic, kept free of rospy so it is testable
without a ROS master (scripts/intent_service is the thin node around it).

One request carries many tree nodes (sorts/IntentNode): per node every
aircraft's recent track and which aircraft is to move. ``IntentService``
checks every node, turns them into one RawBatch (the mover as ego, its
``k`` nearest other aircraft at "now" as neighbours, every history fitted to
the predictor's t_obs: latest samples kept, short ones padded by repeating
the oldest), runs the predictor once on the whole batch and scores the
primitives (``action_probs``). Each node's random draws come from a generator
seeded by the node's own content (``node_seed``), so a node gets the same
draws whatever its batch neighbours, the planner's cache or the order of
requests (and the same p_theta to float rounding: matrix products block by
batch size). A malformed node refuses the whole request
(ok = False and a message naming the node and the problem); nothing is
evaluated then.
"""

import hashlib
import math

import numpy as np
import torch

from sorts.intent import frames, goals
from sorts.intent.action_probs import DEFAULT_TEMPERATURE_M, PrimitiveScorer
from sorts.intent.features import RawBatch

MAX_AGENTS = 64
MAX_STEPS = 3600


class RequestError(ValueError):
    """A malformed request; the message says which node and why."""


def _node_arrays(i, node):
    """Checked numpy arrays of one IntentNode: (positions (A, T, 3), goals (A,), wind (2,))."""
    a, t = int(node.num_agents), int(node.num_steps)
    if not 1 <= a <= MAX_AGENTS:
        raise RequestError("node %d: num_agents = %d, must be 1..%d" % (i, a, MAX_AGENTS))
    if not 2 <= t <= MAX_STEPS:
        raise RequestError("node %d: num_steps = %d, must be 2..%d" % (i, t, MAX_STEPS))
    if not 0 <= int(node.ego_index) < a:
        raise RequestError("node %d: ego_index %d is not an aircraft of the node (num_agents %d)"
                           % (i, node.ego_index, a))
    if not (math.isfinite(node.dt) and abs(node.dt - 1.0) < 1e-3):
        raise RequestError("node %d: dt = %r s; the model reads 1 Hz histories (dt = 1)" % (i, node.dt))
    pos = np.asarray(node.positions, dtype=np.float64)
    if pos.size != a * t * 3:
        raise RequestError("node %d: %d positions, expected num_agents x num_steps x 3 = %d"
                           % (i, pos.size, a * t * 3))
    if not np.isfinite(pos).all():
        raise RequestError("node %d: positions hold NaN or infinite values" % i)
    g = np.frombuffer(node.goals, dtype=np.int8) if isinstance(node.goals, bytes) else np.asarray(node.goals)
    if g.size != a:
        raise RequestError("node %d: %d goal codes, expected one per aircraft (%d)" % (i, g.size, a))
    if ((g < goals.UNKNOWN) | (g >= goals.NUM_CODES)).any():
        raise RequestError("node %d: goal codes must be -1..%d, got %s" % (i, goals.NUM_CODES - 1, g.tolist()))
    wind = np.asarray(node.wind, dtype=np.float64)
    if wind.size != 2 or not np.isfinite(wind).all():
        raise RequestError("node %d: wind must be 2 finite numbers, got %s" % (i, wind.tolist()))
    return pos.reshape(a, t, 3), g.astype(np.int64), wind


def node_seed(seed, node):
    """A 63-bit seed from the service's seed and everything a node says (its
    tracks as the float32 the message carries, the mover, goals, wind)."""
    a, t = int(node.num_agents), int(node.num_steps)
    goal_codes = np.frombuffer(node.goals, dtype=np.int8) if isinstance(node.goals, bytes) else node.goals
    return _row_seeds(seed, np.asarray(node.positions, dtype=np.float64).reshape(1, a, t, 3),
                      np.asarray(goal_codes, dtype=np.int64).reshape(1, a),
                      np.asarray(node.wind, dtype=np.float64).reshape(1, 2), [int(node.ego_index)])[0]


def _row_seeds(seed, pos, g, wind, ego_index):
    """node_seed of every node of a uniform request, from its arrays
    (positions (B, A, T, 3), goals (B, A), wind (B, 2), movers (B,)): a
    blake2b of the seed, the float32 tracks, the int64 mover and shape, the
    int8 goals and the float32 wind. + 0 makes -0.0 the 0.0 it equals: the
    same query must give the same draws whichever zero a publisher wrote
    (calm air came as (0.0, -0.0) from a compass conversion once, and planned
    differently)."""
    n, a, t = pos.shape[:3]
    pos32 = pos.reshape(n, -1).astype(np.float32) + np.float32(0.0)
    g8 = g.astype(np.int8)
    w32 = wind.astype(np.float32) + np.float32(0.0)
    base = hashlib.blake2b(digest_size=8)
    base.update(int(seed).to_bytes(8, "little", signed=True))
    seeds = []
    for i in range(n):
        h = base.copy()
        h.update(pos32[i].tobytes())
        h.update(np.array([ego_index[i], a, t], dtype=np.int64).tobytes())
        h.update(g8[i].tobytes())
        h.update(w32[i].tobytes())
        seeds.append(int.from_bytes(h.digest(), "little") & 0x7FFF_FFFF_FFFF_FFFF)
    return seeds


def _fit(history, length):
    """Numpy version of frames.fit_history for one (A, T, 3) array."""
    t = history.shape[1]
    if t >= length:
        return history[:, t - length:]
    return np.concatenate((np.repeat(history[:, :1], length - t, axis=1), history), axis=1)


def _uniform_arrays(nodes):
    """The request's arrays at once, (positions (B, A, T, 3), goals (B, A),
    wind (B, 2), ego (B,)), when every node has the same shape and passes
    every check; None otherwise (``nodes_to_batch`` then checks node by node,
    which names the bad node)."""
    first = nodes[0]
    a, t = int(first.num_agents), int(first.num_steps)
    if not (1 <= a <= MAX_AGENTS and 2 <= t <= MAX_STEPS):
        return None
    try:
        shapes = np.array([(n.num_agents, n.num_steps, n.ego_index) for n in nodes], dtype=np.int64)
        dt = np.array([n.dt for n in nodes], dtype=np.float64)
        pos = np.array([n.positions for n in nodes], dtype=np.float64)
        g = np.array([np.frombuffer(n.goals, dtype=np.int8) if isinstance(n.goals, bytes) else n.goals
                      for n in nodes], dtype=np.int64)
        wind = np.array([n.wind for n in nodes], dtype=np.float64)
    except (ValueError, TypeError):  # ragged: the nodes differ in size
        return None
    ok = (pos.shape == (len(nodes), a * t * 3) and g.shape == (len(nodes), a) and wind.shape == (len(nodes), 2)
          and (shapes[:, 0] == a).all() and (shapes[:, 1] == t).all()
          and ((shapes[:, 2] >= 0) & (shapes[:, 2] < a)).all()
          and (np.abs(dt - 1.0) < 1e-3).all() and np.isfinite(pos).all() and np.isfinite(wind).all()
          and ((g >= goals.UNKNOWN) & (g < goals.NUM_CODES)).all())
    return (pos.reshape(len(nodes), a, t, 3), g, wind, shapes[:, 2]) if ok else None


def nodes_to_batch(nodes, history, neighbours):
    """RawBatch of a list of IntentNode-like objects (raises RequestError)."""
    uniform = _uniform_arrays(nodes) if nodes else None
    if uniform is not None:
        return _uniform_batch(*uniform, history, neighbours)
    return node_by_node_batch(nodes, history, neighbours)


def node_by_node_batch(nodes, history, neighbours):
    """nodes_to_batch one node at a time: any mix of shapes, and the check
    that fails names its node."""
    n = len(nodes)
    ego = np.zeros((n, history, 3))
    others = np.zeros((n, neighbours, history, 3))
    mask = np.zeros((n, neighbours), bool)
    goal = np.zeros(n, np.int64)
    wind = np.zeros((n, 2))
    for i, node in enumerate(nodes):
        pos, g, w = _node_arrays(i, node)
        pos = _fit(pos, history)
        e = int(node.ego_index)
        ego[i], goal[i], wind[i] = pos[e], g[e], w
        if neighbours and pos.shape[0] > 1:
            rest = np.delete(np.arange(pos.shape[0]), e)
            d = np.linalg.norm(pos[rest, -1, :2] - pos[e, -1, :2], axis=1)
            pick = rest[np.argsort(d, kind="stable")[:neighbours]]
            others[i, :len(pick)] = pos[pick]
            mask[i, :len(pick)] = True
    return RawBatch(torch.from_numpy(ego), torch.from_numpy(others), torch.from_numpy(mask),
                    torch.from_numpy(goal), torch.from_numpy(wind))


def _uniform_batch(pos, g, wind, ego_index, history, neighbours):
    """nodes_to_batch for nodes of one shape, vectorised: the same arrays as
    the node-by-node path (the same fit, the same stable nearest-first order)."""
    n, a = pos.shape[:2]
    pos = _fit(pos.reshape(n * a, *pos.shape[2:]), history).reshape(n, a, history, 3)
    rows = np.arange(n)
    ego = pos[rows, ego_index]
    goal = g[rows, ego_index]
    others = np.zeros((n, neighbours, history, 3))
    mask = np.zeros((n, neighbours), bool)
    if neighbours and a > 1:
        # The other aircraft of each node in index order, then nearest first (stable, as np.delete + argsort).
        rest = np.array([np.delete(np.arange(a), e) for e in range(a)])[ego_index]        # (n, a - 1)
        d = np.linalg.norm(pos[rows[:, None], rest, -1, :2] - ego[:, None, -1, :2], axis=2)
        pick = np.take_along_axis(rest, np.argsort(d, axis=1, kind="stable"), axis=1)[:, :neighbours]
        k = pick.shape[1]
        others[:, :k] = pos[rows[:, None], pick]
        mask[:, :k] = True
    return RawBatch(torch.from_numpy(np.ascontiguousarray(ego)), torch.from_numpy(others), torch.from_numpy(mask),
                    torch.from_numpy(goal), torch.from_numpy(np.ascontiguousarray(wind)))


class IntentService:
    """p_theta for batches of tree nodes with one predictor."""

    def __init__(self, predictor, library, samples=20, temperature=DEFAULT_TEMPERATURE_M, seed=0, max_nodes=4096):
        if samples < 1:
            raise ValueError("samples must be at least 1, got %d" % samples)
        self.predictor = predictor
        self.samples = int(samples)
        self.seed = int(seed)
        self.max_nodes = int(max_nodes)
        self.scorer = PrimitiveScorer(library, predictor.horizon, predictor.dt, temperature)
        self.num_primitives = self.scorer.num_primitives

    @torch.no_grad()
    def probabilities(self, nodes):
        """(len(nodes), num_primitives) float32 numpy array; raises RequestError."""
        if not nodes:
            return np.zeros((0, self.num_primitives), np.float32)
        if len(nodes) > self.max_nodes:
            raise RequestError("%d nodes in one request, at most %d" % (len(nodes), self.max_nodes))
        history, neighbours = self.predictor.history_length, self.predictor.neighbours
        uniform = _uniform_arrays(nodes)
        if uniform is not None:
            raw = _uniform_batch(*uniform, history, neighbours)
            seeds = _row_seeds(self.seed, *uniform)
        else:
            raw = node_by_node_batch(nodes, history, neighbours)
            seeds = [node_seed(self.seed, node) for node in nodes]
        # One generator per node, seeded by its content: the same node gets the
        # same draws alone or in any batch (its p_theta to float rounding).
        gens = [torch.Generator().manual_seed(s) for s in seeds]
        futures = self.predictor.predict(raw, self.samples, gens)
        heading = frames.heading_of(raw.ego)
        p = self.scorer.probabilities(futures, raw.ego[:, -1, :], heading)
        p = p.numpy().astype(np.float32)
        if not np.isfinite(p).all():
            raise RequestError("the predictor returned non-finite futures")
        return p / p.sum(axis=1, keepdims=True)

    def handle(self, nodes):
        """(ok, message, flat probabilities list) for a request's nodes."""
        try:
            p = self.probabilities(nodes)
        except RequestError as e:
            return False, str(e), []
        return True, "", p.ravel()
