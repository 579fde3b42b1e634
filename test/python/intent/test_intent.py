"""The social module: frames, predictors, p_theta over primitives, the
service's request handling, training and evaluation."""
import json
import math
import os
import types

import numpy as np
import pytest
import torch

from sorts import cli
from sorts.intent import action_probs, config as intent_config, evaluate, frames, goals, predictors, service
from sorts.intent import train as intent_train
from sorts.intent import windows as W
from sorts.maps import primitives
from sorts.paths import config_path

torch.set_num_threads(1)
KT = 1852.0 / 3600.0


def straight(end, heading, speed, steps=10, climb=0.0):
    """(steps, 3) positions flown straight at `speed`, ending at `end`, oldest first."""
    back = np.arange(steps - 1, -1, -1)[:, None]
    d = np.array([math.cos(heading) * speed, math.sin(heading) * speed, climb])
    return np.asarray(end, float) - back * d


def make_node(tracks, ego=0, node_goals=None, wind=(0.0, 0.0), steps=None):
    tracks = [np.asarray(t, float) for t in tracks]
    steps = steps or len(tracks[0])
    return types.SimpleNamespace(ego_index=ego, num_agents=len(tracks), num_steps=steps, dt=1.0,
                                 positions=np.concatenate([t.ravel() for t in tracks]).tolist(),
                                 goals=list(node_goals if node_goals is not None else [goals.UNKNOWN] * len(tracks)),
                                 wind=list(wind))


@pytest.fixture(scope="module")
def learned():
    return predictors.LearnedPredictor({"checkpoint": config_path("intent_model.pt")})


@pytest.fixture(scope="module")
def learned_service(learned, library):
    return service.IntentService(learned, library)


@pytest.fixture(scope="module")
def cv_service(library):
    return service.IntentService(predictors.ConstantVelocityPredictor(), library)


def group_mass(library, p, pred):
    return float(sum(p[i] for i in range(library.size) if pred(library.spec(i))))


# ---- goals and frames ---------------------------------------------------------------------

def test_goal_codes_from_file_names():
    assert goals.goal_from_filename("x/arrival_from_SW_to_26.csv") == 1
    assert goals.goal_from_filename("arrival_from_N_to_08.csv") == 0
    assert goals.goal_from_filename("departure_08_to_N.csv") == 2
    assert goals.goal_from_filename("departure_26_to_NW.csv") == 9
    assert goals.goal_from_filename("scene_000001.txt") is None
    assert goals.goal_code("other") == goals.UNKNOWN


def test_ego_frame_round_trip_and_heading():
    hist = torch.tensor(straight((100.0, 200.0, 700.0), 2.0, 40.0))[None]
    heading = frames.heading_of(hist)
    assert float(heading) == pytest.approx(2.0, abs=1e-9)
    local = frames.to_local(hist, hist[:, -1], heading)
    assert torch.allclose(local[0, :, 1], torch.zeros(10, dtype=local.dtype), atol=1e-9)   # on the x axis
    assert float(local[0, 0, 0]) == pytest.approx(-9 * 40.0)
    assert torch.allclose(frames.to_map(local, hist[:, -1], heading), hist)


def test_history_is_padded_with_the_oldest_sample_or_cut_to_the_latest():
    h = torch.arange(12, dtype=torch.float64).view(1, 4, 3)
    padded = frames.fit_history(h, 6)
    assert padded.shape == (1, 6, 3)
    assert torch.equal(padded[0, :3], h[0, :1].expand(3, 3)) and torch.equal(padded[0, 2:], h[0])
    assert torch.equal(frames.fit_history(h, 2)[0], h[0, 2:])


# ---- predictors -----------------------------------------------------------------------------

def test_constant_velocity_predictor_flies_straight_on_at_the_last_velocity():
    cv = predictors.ConstantVelocityPredictor()
    hist = straight((0.0, 0.0, 600.0), 0.5, 30.0, climb=2.0)
    raw = service.nodes_to_batch([make_node([hist])], cv.history_length, 0)
    fut = cv.predict(raw, 5)
    assert fut.shape == (1, 5, 20, 3)
    assert torch.equal(fut[:, 0], fut[:, 4])                              # one future, K times
    t = np.arange(1, 21)[:, None]
    expect = np.array([0.0, 0.0, 600.0]) + t * np.array([30 * math.cos(0.5), 30 * math.sin(0.5), 2.0])
    np.testing.assert_allclose(fut[0, 0].numpy(), expect, atol=1e-9)


def test_learned_predictor_gives_distinct_futures(learned):
    hist = straight((-2000.0, 1400.0, 685.0), math.pi, 45.0)
    raw = service.nodes_to_batch([make_node([hist], node_goals=[0])], learned.history_length, learned.neighbours)
    fut = learned.predict(raw, 20, torch.Generator().manual_seed(0))
    assert fut.shape == (1, 20, 20, 3) and torch.isfinite(fut).all()
    spread = (fut[0, :, -1] - fut[0, :, -1].mean(0)).norm(dim=-1).mean()
    assert float(spread) > 5.0                                           # K different futures


def test_missing_and_corrupt_checkpoints_fail_clearly(tmp_path):
    with pytest.raises(predictors.CheckpointError, match="does not exist"):
        predictors.load_checkpoint(str(tmp_path / "none.pt"))
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"not a checkpoint at all")
    with pytest.raises(predictors.CheckpointError, match="unreadable"):
        predictors.load_checkpoint(str(bad))
    with pytest.raises(ValueError, match="unknown predictor"):
        predictors.make_predictor("nonsense")


def test_a_user_predictor_class_is_loaded_by_name():
    p = predictors.make_predictor("sorts.intent.predictors:ConstantVelocityPredictor", {"horizon": 20})
    assert isinstance(p, predictors.ConstantVelocityPredictor)


# ---- p_theta over primitives -----------------------------------------------------------------

def test_primitive_placement_matches_the_library(library):
    scorer = action_probs.PrimitiveScorer(library, 20)
    mine = scorer.place(torch.tensor([[100.0, -50.0, 700.0]]), torch.tensor([1.1]))[0]
    theirs, _ = library.place_all(100.0, -50.0, 700.0, 1.1)
    np.testing.assert_allclose(mine.permute(0, 2, 1).numpy(), theirs, atol=1e-3)


def test_a_future_equal_to_a_primitive_gets_the_most_mass(library):
    scorer = action_probs.PrimitiveScorer(library, 20)
    pid = 100
    # The primitive's own future, sampled at 1 Hz (interpolating its 20 samples).
    placed, _ = library.place_all(0.0, 0.0, 500.0, 0.3)
    times = library.sample_times()
    fut = np.stack([np.interp(np.arange(1, 21), times, placed[pid, a]) for a in range(3)], axis=-1)
    p = scorer.probabilities(torch.tensor(fut)[None, None], torch.tensor([[0.0, 0.0, 500.0]]), torch.tensor([0.3]))
    assert int(p[0].argmax()) == pid
    assert float(p.sum()) == pytest.approx(1.0, abs=1e-5)


@pytest.mark.parametrize("which", ["learned", "constant_velocity"])
def test_long_straight_level_final_puts_most_mass_on_straight_level_at_its_speed(library, learned_service,
                                                                                 cv_service, which):
    srv = learned_service if which == "learned" else cv_service
    speed = 80 * KT                                         # a primitive airspeed
    hist = straight((-6000.0, 0.0, 380.0 + 300.0), 0.0, speed)
    p = srv.probabilities([make_node([hist], node_goals=[0])])[0]
    speeds = sorted({library.spec(i).airspeed for i in range(library.size)})
    nearest = min(speeds, key=lambda s: abs(s - speed))
    best = library.spec(int(p.argmax()))
    assert best.bank == 0.0 and best.vertical_rate == 0.0 and best.airspeed == nearest
    # Straight and level at that speed outweighs every other (bank, vertical rate) cell at any speed.
    sl = group_mass(library, p, lambda s: s.bank == 0 and s.vertical_rate == 0 and s.airspeed == nearest)
    assert sl == pytest.approx(float(p.max()))


def test_downwind_abeam_the_threshold_left_turns_gain_mass(library, learned_service, cv_service):
    # Runway 08's left-traffic downwind lies north (+y, 0.75 nmi out), flown west at
    # pattern altitude. Abeam the threshold the base turn comes next: some pilots turn
    # within the 20 s horizon (the real KBTP tracks have bases 426 and 563 m past it),
    # so left turns gain mass over midfield, where no turn is due, and over right turns;
    # 1000 m past abeam (threshold 36 degrees behind the wing) the left turn dominates.
    def p_at(x, srv):
        hist = straight((x, 1390.0, 380.0 + 305.0), math.pi, 85 * KT)
        return srv.probabilities([make_node([hist], node_goals=[0], wind=(-2.0, 0.0))])[0]

    def left(p):
        return group_mass(library, p, lambda s: s.bank > 0)

    def right(p):
        return group_mass(library, p, lambda s: s.bank < 0)

    abeam, midfield, late = (p_at(x, learned_service) for x in (0.0, 735.0, -1000.0))
    assert left(abeam) > left(midfield) + 0.01
    assert left(abeam) > right(abeam) + 0.02
    assert left(abeam) > left(p_at(0.0, cv_service)) + 0.01
    assert left(late) > 1.5 * right(late)
    # (The model trained on the stabilised-approach data already gives 0.38 of its mass to
    # left turns abeam, against 0.42 1 km later; the earlier one gave less abeam.)
    assert left(late) > left(abeam) + 0.02
    assert left(late) > left(p_at(-1000.0, cv_service)) + 0.1


# ---- the service's request handling -----------------------------------------------------------

def test_batches_of_mixed_nodes_give_one_distribution_per_node(learned_service):
    final = straight((-3000.0, 0.0, 600.0), 0.0, 33.0, steps=30)
    downwind = straight((-500.0, 1400.0, 685.0), math.pi, 45.0, steps=30)
    nodes = [make_node([final, downwind], ego=0, node_goals=[0, 0]),
             make_node([final[-2:], downwind[-2:]], ego=1, node_goals=[0, -1]),        # 2 steps: padded
             make_node([final, downwind, downwind + 3000.0], ego=2, node_goals=[0, 0, 5]),
             make_node([downwind[-10:]], ego=0, node_goals=[1])]
    p = learned_service.probabilities(nodes)
    assert p.shape == (4, 252)
    assert (p >= 0).all()
    np.testing.assert_allclose(p.sum(axis=1), 1.0, atol=1e-5)
    # Deterministic: the same request, the same answer.
    np.testing.assert_array_equal(p, learned_service.probabilities(nodes))


def test_a_node_gets_the_same_p_theta_whatever_its_batch_neighbours(learned_service):
    # The latent draws are seeded by each node's content, not by its place in
    # the batch: alone, first, last or between others, the same distribution.
    final = straight((-3000.0, 0.0, 600.0), 0.0, 33.0, steps=12)
    downwind = straight((-500.0, 1400.0, 685.0), math.pi, 45.0, steps=12)
    crosswind = straight((2500.0, -900.0, 500.0), math.pi / 2, 40.0, steps=12)
    node = make_node([final, downwind], ego=1, node_goals=[0, 0])
    others = [make_node([crosswind, final], ego=0, node_goals=[1, 0]),
              make_node([downwind], ego=0, node_goals=[0]),
              make_node([final, crosswind, downwind], ego=2, node_goals=[0, 1, 0])]
    alone = learned_service.probabilities([node])[0]
    for batch, at in (([node] + others, 0), (others + [node], 3), (others[:1] + [node] + others[1:], 1)):
        np.testing.assert_allclose(learned_service.probabilities(batch)[at], alone, rtol=0, atol=1e-6)
    # A different node is a different draw: the seed is the content, not a constant.
    assert service.node_seed(0, node) != service.node_seed(0, others[0])
    assert service.node_seed(0, node) != service.node_seed(1, node)
    # -0.0 is 0.0: the same query whichever zero its publisher wrote.
    zero = make_node([final, downwind], ego=1, node_goals=[0, 0], wind=[0.0, 0.0])
    signed = make_node([final, downwind], ego=1, node_goals=[0, 0], wind=[-0.0, -0.0])
    assert service.node_seed(0, zero) == service.node_seed(0, signed)


@pytest.mark.parametrize("agents, steps", [(1, 11), (2, 11), (4, 12), (5, 3)])
def test_the_vectorised_request_path_builds_exactly_the_node_by_node_batch(agents, steps):
    rng = np.random.default_rng(agents * 100 + steps)
    nodes = []
    for i in range(23):
        tracks = [straight(rng.normal(size=3) * 3000, rng.uniform(0, 6.3), rng.uniform(30, 50), steps=steps)
                  for _ in range(agents)]
        node_goals = rng.integers(-1, goals.NUM_CODES, size=agents).tolist()
        nodes.append(make_node(tracks, ego=i % agents, node_goals=node_goals, wind=rng.normal(size=2).tolist()))
    fast = service.nodes_to_batch(nodes, 10, 3)
    slow = service.node_by_node_batch(nodes, 10, 3)
    for name in ("ego", "others", "other_mask", "goal", "wind"):
        a, b = getattr(fast, name), getattr(slow, name)
        assert a.dtype == b.dtype and a.shape == b.shape, name
        assert torch.equal(a, b), name
    # The seeds read from the arrays are each node's node_seed (the same bytes hashed).
    assert service._row_seeds(5, *service._uniform_arrays(nodes)) == [service.node_seed(5, n) for n in nodes]
    # A request with one bad node still names it (the node-by-node check).
    nodes[7].positions = nodes[7].positions[:-1]
    with pytest.raises(service.RequestError, match="node 7"):
        service.nodes_to_batch(nodes, 10, 3)


@pytest.mark.parametrize("change, message", [
    (dict(ego_index=3), "ego_index"),
    (dict(num_steps=1), "num_steps"),
    (dict(positions=[0.0] * 5), "positions"),
    (dict(goals=[12]), "goal codes"),
    (dict(wind=[1.0]), "wind"),
    (dict(dt=0.5), "dt"),
])
def test_malformed_nodes_are_refused_with_a_message(cv_service, change, message):
    good = make_node([straight((0.0, 0.0, 700.0), 0.0, 40.0)])
    bad = make_node([straight((0.0, 0.0, 700.0), 0.0, 40.0)])
    for k, v in change.items():
        setattr(bad, k, v)
    ok, text, probs = cv_service.handle([good, bad])
    assert not ok and "node 1" in text and message in text and len(probs) == 0


def test_nan_positions_are_refused(cv_service):
    node = make_node([straight((0.0, 0.0, 700.0), 0.0, 40.0)])
    node.positions[4] = float("nan")
    ok, text, _ = cv_service.handle([node])
    assert not ok and "NaN" in text


# ---- windows, training and evaluation ---------------------------------------------------------

@pytest.fixture(scope="module")
def tiny_data(tmp_path_factory):
    from sorts.traffic.dataset import generate_dataset

    out = str(tmp_path_factory.mktemp("tiny_traffic"))
    generate_dataset(out, 24, seed=3)
    for split in ("train", "val", "test"):
        assert os.listdir(os.path.join(out, split)), "the tiny data set needs every split"
    return out


def test_windows_cut_from_a_scene_are_consistent(kbtp, tiny_data):
    win = W.folder_windows(kbtp, os.path.join(tiny_data, "test"), 10, 20, 3, 5)
    assert len(win) > 10
    assert win.ego.shape[1:] == (10, 3) and win.future.shape[1:] == (20, 3)
    # The future continues the history at 1 Hz (ground speeds of light aircraft).
    step = np.linalg.norm(win.future[:, 0, :2] - win.ego[:, -1, :2], axis=1)
    assert np.median(step) > 20.0 and step.max() < 120.0
    assert set(np.unique(win.goal)) <= set(range(-1, goals.NUM_CODES))


def _tiny_config(data):
    cfg = intent_config.from_dict({
        "model": {"hidden": 16, "neighbour_hidden": 8, "context": 32, "latent": 4, "decoder_hidden": 32},
        "data": {"folder": data, "train_stride": 4, "eval_stride": 10, "max_val_windows": 200},
        "train": {"threads": 1, "batch_size": 64, "learning_rate": 0.003, "epochs": 3, "steps_per_epoch": 15,
                  "patience": 5, "val_samples": 5, "best_of": 3}})
    return cfg


def test_training_reduces_the_loss_and_resumes_exactly(tiny_data, tmp_path):
    cfg = _tiny_config(tiny_data)
    summary = intent_train.train(cfg, str(tmp_path / "a"), export=str(tmp_path / "a.pt"), quiet=True)
    with open(tmp_path / "a" / "summary.json") as f:
        history = json.load(f)["history"]
    assert summary["epochs"] == 3
    assert history[-1]["loss"] < history[0]["loss"]
    # Interrupted after 2 epochs, then resumed: the same run as without interruption.
    cfg.train.epochs = 2
    intent_train.train(cfg, str(tmp_path / "b"), quiet=True)
    cfg.train.epochs = 3
    intent_train.train(cfg, str(tmp_path / "b"), quiet=True)
    with open(tmp_path / "b" / "summary.json") as f:
        resumed = json.load(f)["history"]
    assert [h["loss"] for h in resumed] == [h["loss"] for h in history]
    # The exported model loads as a predictor.
    assert predictors.LearnedPredictor({"checkpoint": str(tmp_path / "a.pt")}).horizon == 20


def test_intent_config_rejects_unknown_keys():
    with pytest.raises(ValueError, match="unknown key"):
        intent_config.from_dict({"train": {"sed": 1}})
    assert intent_config.load().model.horizon == 20


def test_eval_prints_one_json_object(tiny_data, capsys, library):
    assert cli.main(["intent", "eval", "--tracks", os.path.join(tiny_data, "test"), "--json", "--threads", "1"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result) == {"windows", "model", "constant_velocity", "p_theta"} and result["windows"] > 0
    assert set(result["p_theta"]) == {"model", "constant_velocity", "uniform"}
    for r in result["p_theta"].values():
        assert set(r) == {"nll", "top1", "top5"}
        assert math.isfinite(r["nll"]) and r["nll"] > 0.0 and 0.0 <= r["top1"] <= r["top5"] <= 1.0
    assert result["p_theta"]["uniform"]["nll"] == pytest.approx(math.log(library.size))
    keys = {"minADE_5", "minFDE_5", "minADE_20", "minFDE_20"}
    assert set(result["model"]) == keys and set(result["constant_velocity"]) == keys
    cv = result["constant_velocity"]
    assert cv["minADE_5"] == cv["minADE_20"] and cv["minFDE_5"] == cv["minFDE_20"]
    # Best of 20 is never worse than best of 5 of the same kind of samples.
    assert result["model"]["minFDE_20"] <= result["model"]["minFDE_5"] + 1e-9


class _Oracle(predictors.Predictor):
    """Predicts the windows' own futures (K copies): a perfect p_theta."""

    def __init__(self, futures):
        self.futures = torch.as_tensor(futures, dtype=torch.float64)

    def predict(self, raw, num_samples, generator=None):
        return self.futures.unsqueeze(1).expand(-1, num_samples, -1, -1)


def _flown_windows(library, pids, heading=0.4, speed=80 * KT):
    """One window per primitive id: 10 s straight and level at `speed`, then
    that primitive flown for 20 s from "now" along the ground track."""
    ego, fut = [], []
    times = library.sample_times()
    for pid in pids:
        hist = straight((500.0, -300.0, 700.0), heading, speed)
        placed, _ = library.place_all(*hist[-1], heading)
        fut.append(np.stack([np.interp(np.arange(1, 21), times, placed[pid, a]) for a in range(3)], axis=-1))
        ego.append(hist)
    n = len(pids)
    return W.Windows(np.asarray(ego, np.float32), np.zeros((n, 0, 10, 3), np.float32), np.zeros((n, 0), bool),
                     np.full(n, goals.UNKNOWN, np.int64), np.zeros((n, 2), np.float32), np.asarray(fut, np.float32))


def test_p_theta_scores_put_the_flown_primitive_first_for_a_perfect_predictor(library):
    turns = [i for i in range(library.size) if abs(library.spec(i).bank) >= math.radians(20)][:6]
    level = [i for i in range(library.size) if library.spec(i).bank == 0 and library.spec(i).vertical_rate == 0]
    win = _flown_windows(library, turns + level[:2])
    oracle = evaluate.p_theta_scores(_Oracle(win.future), win, library, samples=3)
    assert oracle["top1"] == 1.0 and oracle["top5"] == 1.0
    uniform = evaluate.uniform_scores(library.size)
    assert oracle["nll"] < 0.5 * uniform["nll"]
    # Constant velocity flies straight on: it misses every turn, and a turn it
    # puts nearly no mass on costs it more than uniform p_theta would.
    turning = _flown_windows(library, turns)
    cv = evaluate.p_theta_scores(predictors.ConstantVelocityPredictor(), turning, library)
    assert cv["top5"] == 0.0 and cv["nll"] > uniform["nll"]


def test_eval_refuses_a_folder_without_tracks(tmp_path, capsys):
    assert cli.main(["intent", "eval", "--tracks", str(tmp_path), "--json"]) == 1
    assert "no TrajAir scene files" in capsys.readouterr().err


def test_model_beats_constant_velocity_on_the_real_tracks(kbtp, learned):
    from sorts.paths import reference_dir

    ref = reference_dir()
    folder = ref and os.path.join(ref, "trajair_paths")
    if not folder or not os.path.isdir(folder):
        pytest.skip("shared reference tracks not found (../shared/reference or $SORTS_REFERENCE_DIR)")
    win, files = W.csv_windows(kbtp, folder, learned.history_length, learned.horizon, learned.neighbours, 10)
    assert len(files) == 32
    result = evaluate.evaluate(learned, win, library=primitives.load_library())
    assert result["model"]["minFDE_20"] < 0.7 * result["constant_velocity"]["minFDE_20"]
    assert result["model"]["minADE_5"] < result["constant_velocity"]["minADE_5"]
    # p_theta itself, what the planner uses (#17): the flown primitive is more
    # likely under the model than under constant velocity or uniform.
    p = result["p_theta"]
    assert p["model"]["nll"] < p["constant_velocity"]["nll"] and p["model"]["nll"] < p["uniform"]["nll"]
    assert p["model"]["top5"] > p["constant_velocity"]["top5"]
