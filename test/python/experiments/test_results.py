"""The experiment folder: rows appended per episode, resume, and metrics.json."""
import json

import pytest

from sorts.experiments import results


def rows(episode, outcomes):
    return [{"episode": episode, "seed": 10 + episode, "scenario": "s", "planner": "sorts", "agents": len(outcomes),
             "aircraft": i, "runway": "26", "entry": "E", "outcome": o, "detail": "", "time_s": 300.0,
             "steps": 30, "closest_approach_m": 800.0, "time_below_d_s": 0.0,
             "reference_error_km": 0.4 if o == "success" else None, "reference_error_aligned_km": None,
             "decision_ms_median": 20.0, "decision_ms_p95": 30.0, "intent_fallbacks": 0}
            for i, o in enumerate(outcomes)]


CONFIG = {"agents": 2, "planner": "sorts", "seed": 1, "scenario": "", "separation_m": 500.0, "runway": "26",
          "compass": False, "max_episode_s": 1200.0, "episodes": 3}


def test_resume_keeps_finished_episodes_and_metrics_match(tmp_path):
    store = results.ResultStore(str(tmp_path), CONFIG)
    store.add_episode(rows(0, ["success", "success"]))
    store.add_episode(rows(1, ["success", "loss_of_separation"]))
    partial = store.metrics()
    again = results.ResultStore(str(tmp_path), CONFIG)  # the run was interrupted, then resumed
    assert again.done_episodes() == [0, 1]
    again.add_episode(rows(2, ["timeout", "success"]))
    resumed = again.metrics()
    fresh = results.ResultStore(str(tmp_path / "fresh"), CONFIG)
    for e, o in ((0, ["success", "success"]), (1, ["success", "loss_of_separation"]), (2, ["timeout", "success"])):
        fresh.add_episode(rows(e, o))
    assert resumed == fresh.metrics()
    assert partial["episodes"] == 2 and resumed["episodes"] == 3
    on_disk = json.loads((tmp_path / "metrics.json").read_text())
    assert on_disk["success_rate"]["value"] == pytest.approx(4 / 6)
    assert set(on_disk) >= {"success_rate", "los_rate", "timeout_rate", "offtrack_rate", "reference_error_km"}
    assert on_disk["reference_error_km"]["value"] == pytest.approx(0.4)


def test_resume_with_other_arguments_is_refused(tmp_path):
    results.ResultStore(str(tmp_path), CONFIG).add_episode(rows(0, ["success"]))
    with pytest.raises(ValueError, match="other arguments"):
        results.ResultStore(str(tmp_path), dict(CONFIG, agents=3))
