"""The sweep's jobs, shards and merge, and the report table (no ROS needed)."""
import json
import signal
import subprocess
import sys
import time

import pytest

from sorts.experiments import sweep, report, results
from test_results import CONFIG, rows


def test_jobs_and_shards_cover_the_sweep_once():
    all_jobs = sweep.jobs(["sorts", "baseline"], [2, 3, 4], episodes=100, chunk=25)
    assert len(all_jobs) == 2 * 3 * 4
    parts = [sweep.shard(all_jobs, i, 5) for i in range(5)]
    assert sorted(j.name for p in parts for j in p) == sorted(j.name for j in all_jobs)
    assert sum(j.count for j in all_jobs if j.planner == "sorts" and j.agents == 3) == 100
    # Chunk by chunk: the first six jobs are the first chunk of every cell.
    assert {(j.planner, j.agents, j.first) for j in all_jobs[:6]} == {
        (p, n, 0) for p in ("sorts", "baseline") for n in (2, 3, 4)}
    assert sweep.parse_shard("1/4") == (1, 4)
    with pytest.raises(ValueError):
        sweep.parse_shard("4/4")


def test_merge_joins_chunks_and_report_reads_them(tmp_path):
    for first in (0, 2):
        store = results.ResultStore(str(tmp_path / "sweep" / "sorts_2" / ("chunk_%04d" % first)),
                                    dict(CONFIG, first_episode=first, episodes=2))
        for e in (first, first + 1):
            if e == 2:
                store.add_interruption(e, 1, "the simulator node restarted")
            store.add_episode(rows(e, ["success", "success" if e != 3 else "loss_of_separation"]))
        store.metrics()
    (merged,) = sweep.merge([str(tmp_path / "sweep")], str(tmp_path / "merged"))
    noted = results.read_interruptions(merged)
    assert [(r["episode"], r["attempt"], r["reason"]) for r in noted] == [(2, 1, "the simulator node restarted")]
    m = json.loads((tmp_path / "merged" / "sorts_2" / "metrics.json").read_text())
    assert m["episodes"] == 4 and m["success_rate"]["value"] == pytest.approx(7 / 8)
    text, png = report.write([str(tmp_path / "merged")], str(tmp_path / "report.md"))
    assert "| 2 | sorts | 4 | 87.5 [" in text and "| 96.5 |" in text
    assert (tmp_path / "report.png").stat().st_size > 5000


def _job_that_writes(n_episodes, touch_stop=False):
    """A stand-in for one roslaunch job: a real subprocess that writes the
    episodes.csv rows a finished chunk has (and optionally asks the sweep to stop)."""
    def command(job, folder, port, seed, launch_args):
        script = ("import os, sys\n"
                  "open(os.path.join(sys.argv[1], 'episodes.csv'), 'w').write("
                  "'episode\\n' + ''.join('%%d\\n' %% e for e in range(%d)))\n" % n_episodes)
        if touch_stop:
            script += "open(os.path.join(sys.argv[1], '..', '..', 'STOP'), 'w').close()\n"
        return [sys.executable, "-c", script, folder]
    return command


def test_run_counts_short_chunks_as_failed(tmp_path):
    todo = sweep.jobs(["sorts"], [2], episodes=4, chunk=2)
    codes = sweep.run(todo, str(tmp_path), workers=2, log=lambda *_: None, command=_job_that_writes(1))
    assert codes == {"sorts_2/chunk_0000": 1, "sorts_2/chunk_0002": 1}
    codes = sweep.run(todo, str(tmp_path), workers=2, log=lambda *_: None, command=_job_that_writes(2))
    assert set(codes.values()) == {0}


def test_stop_file_lets_running_jobs_finish_and_starts_no_more(tmp_path):
    todo = sweep.jobs(["sorts", "baseline"], [2, 3], episodes=2, chunk=2)
    messages = []
    codes = sweep.run(todo, str(tmp_path), workers=1, log=messages.append,
                            command=_job_that_writes(2, touch_stop=True))
    assert codes[todo[0].name] == 0
    assert [codes[j.name] for j in todo[1:]] == [sweep.NOT_STARTED] * 3
    assert any("STOP" in m for m in messages)
    # The stop file stays (every runner sharing the folder must see it): a run
    # refuses to start until it is removed, then goes on.
    with pytest.raises(RuntimeError, match="remove it"):
        sweep.run(todo, str(tmp_path), workers=1, log=messages.append, command=_job_that_writes(2))
    (tmp_path / sweep.STOP_FILE).unlink()
    codes = sweep.run(todo, str(tmp_path), workers=1, log=messages.append, command=_job_that_writes(2))
    assert set(codes.values()) == {0}


def test_a_job_that_cannot_start_fails_instead_of_looking_stopped(tmp_path):
    todo = sweep.jobs(["sorts"], [2, 3], episodes=1, chunk=1)
    missing = lambda job, folder, port, seed, args: [str(tmp_path / "no_such_roslaunch")]  # noqa: E731
    messages = []
    codes = sweep.run(todo, str(tmp_path), workers=1, log=messages.append, command=missing)
    assert set(codes.values()) == {127}
    assert any("could not run" in m for m in messages)


def test_interrupting_the_runner_interrupts_its_jobs_and_starts_no_more(tmp_path):
    # The runner in its own process, as `sorts experiments run` is, with jobs
    # that would take a minute; SIGINT to the runner alone must end it all.
    driver = (
        "import json, sys, time\n"
        "from sorts.experiments import sweep\n"
        "todo = sweep.jobs(['sorts'], [2, 3, 4], episodes=1, chunk=1)\n"
        "sleep = lambda job, folder, port, seed, args: [sys.executable, '-c', 'import time; time.sleep(60)']\n"
        "codes = sweep.run(todo, sys.argv[1], workers=2, log=lambda m: print(m, flush=True), command=sleep)\n"
        "print(json.dumps(codes))\n")
    proc = subprocess.Popen([sys.executable, "-c", driver, str(tmp_path)], stdout=subprocess.PIPE, text=True)
    try:
        # Each job's log is opened just before the job starts.
        logs = [tmp_path / name / "chunk_0000" / "roslaunch.log" for name in ("sorts_2", "sorts_3")]
        deadline = time.monotonic() + 30.0
        while not all(p.exists() for p in logs) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert all(p.exists() for p in logs), "the two jobs did not start"
        time.sleep(0.5)
        # Ctrl-C, then an impatient SIGTERM: a second signal must not hang the runner.
        proc.send_signal(signal.SIGINT)
        time.sleep(0.05)
        proc.send_signal(signal.SIGTERM)
        out, _ = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    codes = json.loads(out.strip().splitlines()[-1])
    assert "stopping" in out
    assert codes["sorts_4/chunk_0000"] is None  # never started
    assert codes["sorts_2/chunk_0000"] != 0 and codes["sorts_3/chunk_0000"] != 0


def test_merging_again_into_the_sweep_folder_reads_only_the_chunks(tmp_path):
    sweep_dir = tmp_path / "sweep"
    for first in (0, 2):
        store = results.ResultStore(str(sweep_dir / "sorts_2" / ("chunk_%04d" % first)),
                                    dict(CONFIG, first_episode=first, episodes=2))
        for e in (first, first + 1):
            store.add_episode(rows(e, ["success", "success"]))
    # As `sorts experiments run` does: DIR/merged, and again after a resume.
    for _ in range(2):
        (merged,) = sweep.merge([str(sweep_dir)], str(sweep_dir / "merged"))
        m = json.loads((sweep_dir / "merged" / "sorts_2" / "metrics.json").read_text())
        assert m["episodes"] == 4


def test_a_duplicated_episode_keeps_the_rows_and_files_of_one_folder(tmp_path):
    for first, tag in ((0, "first"), (1, "second")):  # both folders hold episode 1
        store = results.ResultStore(str(tmp_path / "sweep" / "sorts_2" / ("chunk_%04d" % first)),
                                    dict(CONFIG, first_episode=first, episodes=2))
        for e in (first, first + 1):
            store.add_episode(rows(e, ["success", "success"]))
            with open(store.episode_path(e, "_tracks.csv"), "w") as f:
                f.write(tag)
    sweep.merge([str(tmp_path / "sweep")], str(tmp_path / "merged"))
    episodes = tmp_path / "merged" / "sorts_2" / "episodes"
    assert (episodes / "ep_0001_tracks.csv").read_text() == "first"
    assert (episodes / "ep_0002_tracks.csv").read_text() == "second"


def test_a_job_run_elsewhere_or_on_a_taken_port_is_not_started_twice(tmp_path):
    """Two sweeps must not share a chunk folder or a ROS master port: the
    second is refused with the reason and the folder is left as it was."""
    import fcntl
    import socket

    todo = sweep.jobs(["sorts"], [2], episodes=2, chunk=2)
    folder = tmp_path / todo[0].name
    folder.mkdir(parents=True)
    messages = []
    with open(folder / sweep.LOCK_FILE, "w") as held:       # another runner has it
        fcntl.flock(held, fcntl.LOCK_EX | fcntl.LOCK_NB)
        codes = sweep.run(todo, str(tmp_path), workers=1, log=messages.append, command=_job_that_writes(2))
    assert codes == {todo[0].name: sweep.BUSY_FOLDER}
    assert any("another process is running" in m for m in messages)
    assert not (folder / "episodes.csv").exists()
    with socket.socket() as master:                          # another sweep's master on our port
        master.bind(("127.0.0.1", 0))
        master.listen(1)
        port = master.getsockname()[1]
        codes = sweep.run(todo, str(tmp_path), workers=1, log=messages.append, command=_job_that_writes(2),
                          base_port=port)
    assert codes == {todo[0].name: sweep.BUSY_PORT}
    assert any("port %d already has a listener" % port in m for m in messages)
    # Free again: it runs.
    codes = sweep.run(todo, str(tmp_path), workers=1, log=messages.append, command=_job_that_writes(2),
                      base_port=port)
    assert codes == {todo[0].name: 0}
