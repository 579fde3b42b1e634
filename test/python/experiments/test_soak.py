"""The soak: its figures from hand-made samples, and a short real run
watched from outside (roslaunch, the real nodes)."""
import csv
import json
import os
import subprocess
import sys

import pytest

from sorts.experiments import soak

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def _memory(node, pids_rss):
    return [{"episode": e, "wall_s": 10.0 * e, "node": node, "pid": pid, "rss_mb": rss}
            for e, (pid, rss) in enumerate(pids_rss)]


def _episode(e, ms, misses=0, fallbacks=0, rtf=30.0):
    return {"episode": e, "decision_ms_median": ms, "deadline_misses": misses, "late_answers": 0, "judge_misses": 0,
            "intent_fallbacks": fallbacks, "real_time_factor": rtf}


def test_growth_is_measured_from_the_end_of_the_warm_up():
    memory = (_memory("/planner_0/sorts_planner", [(7, 50.0), (7, 90.0), (7, 100.0), (7, 101.0), (7, 103.0)])
              + _memory("/intent_service", [(9, 900.0), (9, 950.0), (12, 700.0), (12, 700.0), (12, 707.0)]))
    episodes = [_episode(e, 400.0 + 10 * e, misses=int(e == 3), fallbacks=2 * int(e == 4)) for e in range(5)]
    s = soak.summarise(memory, episodes, warmup=2)
    planner = s["nodes"]["/planner_0/sorts_planner"]
    assert planner["rss_mb_after_warmup"] == 100.0 and planner["rss_mb_last"] == 103.0
    assert planner["growth_pct"] == pytest.approx(3.0) and planner["restarts"] == 0
    service = s["nodes"]["/intent_service"]
    assert service["growth_pct"] == pytest.approx(1.0) and service["restarts"] == 1   # a new pid: restarted
    assert s["max_growth_pct"] == pytest.approx(3.0) and s["restarts"] == 1
    assert s["deadline_misses"] == 1 and s["intent_fallbacks"] == 2 and s["episodes"] == 5
    assert s["decision_ms_median_first"] == 405.0 and s["decision_ms_median_last"] == 435.0
    # Fewer episodes than the warm-up: the last sample only, growth 0.
    short = soak.summarise(memory[:1], episodes[:1], warmup=20)
    assert short["nodes"]["/planner_0/sorts_planner"]["growth_pct"] == 0.0


def test_each_episode_gets_the_simulators_final_status_of_its_own_run():
    import types

    watch = soak.StatusWatch()
    status = lambda t, misses: types.SimpleNamespace(sim_time=t, deadline_misses=[misses])  # noqa: E731
    for t in range(0, 301):                      # episode 0 flies to t = 300 s, then the simulator is held
        watch.on_status(status(float(t), 1 if t > 100 else 0))
    for t in range(0, 41):                       # episode 1 has begun before episode 0's rows are read
        watch.on_status(status(float(t), 0))
    first = watch.take(300.0)
    assert first.sim_time == 300.0 and first.deadline_misses == [1]
    for t in range(41, 512):
        watch.on_status(status(float(t), 2 if t > 400 else 0))
    second = watch.take(511.0)
    assert second.sim_time == 511.0 and second.deadline_misses == [2]
    assert watch.take(511.0) is None             # a block is given out once


def test_resident_memory_of_a_process():
    assert soak.rss_mb(os.getpid()) > 10.0
    assert soak.rss_mb(2 ** 22 + 12345) is None          # beyond pid_max: no such process


def test_a_short_soak_watches_a_real_run(tmp_path):
    out = tmp_path / "soak"
    scenario = os.path.join(ROOT, "test", "fixtures", "self_play_scripted.yaml")
    run = subprocess.run([sys.executable, "-m", "sorts.cli", "soak", "--out", str(out), "--episodes", "2",
                          "--agents", "1", "--warmup", "1", "--port", "31511", "--launch-arg",
                          "scenario:=%s" % scenario], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    assert "[soak 2/2]" in run.stdout
    with open(out / "soak.json") as f:
        summary = json.load(f)
    assert summary["episodes"] == 2 and summary["restarts"] == 0
    assert summary["deadline_misses"] == 0 and summary["intent_fallbacks"] == 0
    assert summary["real_time_factor_median"] > 1.0
    for node in ("/flight_sim", "/episode_manager", "/planner_0/sorts_planner", "/intent_service"):
        assert summary["nodes"][node]["rss_mb_last"] > 10.0, node
    with open(out / "episodes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["outcomes"] for r in rows] == ["success", "success"]
    assert all(float(r["decision_ms_median"]) > 0 for r in rows)
    with open(out / "memory.csv", newline="") as f:
        memory = list(csv.DictReader(f))
    assert {r["episode"] for r in memory} == {"0", "1"}
    # A folder that holds a soak is not overwritten.
    again = subprocess.run([sys.executable, "-m", "sorts.cli", "soak", "--out", str(out), "--episodes", "1"],
                           capture_output=True, text=True, timeout=60)
    assert again.returncode == 1 and "holds a soak already" in again.stderr


def test_the_scale_scenario_has_8_planned_and_8_scripted_aircraft():
    from sorts.experiments import episode
    from sorts.paths import config_path

    sc = episode.load_scenario(config_path(os.path.join("scenarios", "bench", "scale_16.yaml")))
    autonomous = sorted(a.id for a in sc.autonomous())
    scripted = [a for a in sc.aircraft if a.role == episode.SCRIPTED]
    assert autonomous == list(range(8)) and len(scripted) == 8
    assert sorted(a.entry for a in sc.autonomous()) == sorted(["N", "NE", "E", "SE", "S", "SW", "W", "NW"])
    for a in scripted:
        assert os.path.isfile(a.script_file), a.script_file
        with open(a.script_file) as f:
            assert any(int(line.split()[1]) == a.script_aircraft_id for line in f)
