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


def human_rows(episode, outcomes):
    return [{"episode": episode, "seed": 10 + episode, "scenario": "s", "planner": "sorts", "agents": 2,
             "aircraft": 2 + i, "profile": "average", "runway": "26", "entry": "S", "route": "entry_45",
             "outcome": o, "detail": "", "time_s": 400.0, "distance_m": 18000.0, "closest_approach_m": 900.0,
             "alone_outcome": "success", "alone_time_s": 380.0, "alone_distance_m": 17000.0,
             "delay_s": 20.0 if o == "success" else None, "extra_distance_m": 1000.0 if o == "success" else None,
             "go_arounds": 1, "go_arounds_alone": 0, "go_arounds_caused": 1}
            for i, o in enumerate(outcomes)]


def test_pilot_model_rows_are_kept_with_their_episodes_and_summarised(tmp_path):
    config = dict(CONFIG, humans=2, human_profile="average")
    store = results.ResultStore(str(tmp_path), config)
    store.add_episode(rows(0, ["success", "success"]), human_rows(0, ["success", "timeout"]))
    # A stop after an episode's pilot rows were written but before the episode was: they are dropped.
    with open(tmp_path / "humans.csv", "a") as f:
        f.write("1,11,s,sorts,2,2,average,26,S,entry_45,success,,1,1,1,success,1,1,0,0,0,0,0\n")
    again = results.ResultStore(str(tmp_path), config)
    assert again.done_episodes() == [0] and [r["episode"] for r in again.human_rows] == [0, 0]
    with open(tmp_path / "humans.csv") as f:
        assert len(f.read().splitlines()) == 3              # header and episode 0's two rows
    m = again.metrics()["pilots"]
    assert m["aircraft"] == 2 and m["success_rate"]["count"] == 1 and m["timeout_rate"]["count"] == 1
    assert m["delay_s"]["median"] == 20.0 and m["go_arounds_caused"]["total"] == 2
    # A folder of a run without pilot models resumes only as one (humans defaults to 0).
    plain = tmp_path / "plain"
    results.ResultStore(str(plain), CONFIG)
    with pytest.raises(ValueError, match="other arguments"):
        results.ResultStore(str(plain), dict(CONFIG, humans=1))
    results.ResultStore(str(plain), dict(CONFIG, humans=0, human_profile="average"))


def test_a_humans_csv_of_another_version_is_refused(tmp_path):
    store = results.ResultStore(str(tmp_path), CONFIG)
    store.add_episode(rows(0, ["success", "success"]))
    (tmp_path / "humans.csv").write_text("episode,aircraft\n0,2\n")
    with pytest.raises(ValueError, match="humans.csv: columns"):
        results.ResultStore(str(tmp_path), CONFIG)


@pytest.mark.parametrize("cut", ["short", "long"])
def test_a_truncated_or_extended_row_is_named_and_nothing_is_overwritten(tmp_path, cut):
    store = results.ResultStore(str(tmp_path), CONFIG)
    store.add_episode(rows(0, ["success", "success"]))
    store.add_episode(rows(1, ["success", "timeout"]))
    path = tmp_path / "episodes.csv"
    text = path.read_text()
    # A stop while the last row was written (cut in the middle), or a row edited to have one field too many.
    mangled = text[:text.rstrip("\n").rfind(",", 0, len(text) - 40)] + "\n" if cut == "short" else text.rstrip("\n") + ",x\n"
    path.write_text(mangled)
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()}
    with pytest.raises(ValueError, match=r"episodes.csv, row 5: \d+ fields where there are %d columns"
                                         % len(results.COLUMNS)):
        results.ResultStore(str(tmp_path), CONFIG)
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir() if p.is_file()} == before


def test_a_mangled_episodes_csv_is_named_with_its_row(tmp_path):
    store = results.ResultStore(str(tmp_path), CONFIG)
    store.add_episode(rows(0, ["success", "success"]))
    text = (tmp_path / "episodes.csv").read_text().splitlines()
    text[2] = text[2].replace(",300.0,", ",three hundred,", 1)
    (tmp_path / "episodes.csv").write_text("\n".join(text) + "\n")
    with pytest.raises(ValueError, match=r"episodes.csv, row 3: .*three hundred"):
        results.ResultStore(str(tmp_path), CONFIG)


def test_a_folder_from_before_departures_resumes_as_arrivals(tmp_path):
    """An episodes.csv without the task and exit columns (written before
    departures) reads as arrivals and is rewritten with them, so the rows a
    resumed run appends fit; departure rows count in their own rate."""
    old = [c for c in results.COLUMNS if c not in results.ADDED_COLUMNS]
    lines = [",".join(old)]
    for r in rows(0, ["success", "timeout"]):
        lines.append(",".join("" if r.get(c) is None else str(r[c]) for c in old))
    (tmp_path / "episodes.csv").write_text("\n".join(lines) + "\n")
    store = results.ResultStore(str(tmp_path), CONFIG)
    assert [r["task"] for r in store.rows] == ["arrival", "arrival"]
    assert (tmp_path / "episodes.csv").read_text().splitlines()[0] == ",".join(results.COLUMNS)
    store.add_episode([dict(r, task="departure", exit="W") for r in rows(1, ["success", "wrong_exit"])])
    again = results.ResultStore(str(tmp_path), CONFIG)
    m = again.metrics()
    assert again.done_episodes() == [0, 1] and m["departing_aircraft"] == 2
    assert m["departure_success_rate"]["value"] == pytest.approx(0.5)
    assert m["wrong_exit_rate"]["count"] == 1
    assert m["reference_error_km"]["value"] == pytest.approx(0.4)   # the arrival's only


def test_the_packages_own_planner_constants_are_recorded_as_the_default(tmp_path):
    """roslaunch names the installed copy of config/planner.yaml, the sweep's
    Python the checkout's: both are the package's file, recorded as "", and a
    folder that recorded the installed copy's path resumes as the default."""
    checkout = tmp_path / "src" / "config" / "planner.yaml"
    checkout.parent.mkdir(parents=True)
    checkout.write_text("planner: {}\n")
    installed = tmp_path / "ws" / "install" / "share" / "sorts" / "config" / "planner.yaml"
    installed.parent.mkdir(parents=True)
    installed.write_text("planner: {}\n")
    tuned = tmp_path / "tuned.yaml"
    tuned.write_text("planner: {c1: 1.0}\n")
    assert results.planner_config_name("", str(checkout)) == ""
    assert results.planner_config_name(str(checkout), str(checkout)) == ""
    assert results.planner_config_name(str(installed), str(checkout)) == ""
    assert results.planner_config_name(str(tuned), str(checkout)) == str(tuned.resolve())
    folder = tmp_path / "run"
    results.ResultStore(str(folder), dict(CONFIG, planner_config=str(installed))).add_episode(rows(0, ["success"]))
    assert results.ResultStore(str(folder), dict(CONFIG, planner_config="")).done_episodes() == [0]
    with pytest.raises(ValueError, match="other arguments"):
        results.ResultStore(str(folder), dict(CONFIG, planner_config=str(tuned.resolve())))
