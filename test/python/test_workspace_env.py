"""Sourcing the built workspace is all a ROS user does: with only Debian's
PATH, `source install/setup.bash` gives a python3 that imports torch and
rospy (the nodes' `#!/usr/bin/env python3`), and finds the package; `rosrun
sorts planner_bench --json` and `roslaunch sorts self_play.launch` run in
such a shell."""
import csv
import json
import os
import subprocess
import warnings

import pytest

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
SETUP = os.path.join(ROOT, "install", "setup.bash")


@pytest.mark.skipif(not os.path.isfile(SETUP), reason="no built workspace (install/setup.bash): run make build")
def test_setup_bash_alone_is_enough_for_the_nodes():
    script = ("source %s && command -v python3 && python3 -c 'import torch, rospy, sorts.teleop; print(\"ok\")' "
              "&& rospack find sorts" % SETUP)
    env = {"HOME": os.environ.get("HOME", "/root"), "PATH": "/usr/bin:/bin"}
    out = subprocess.run(["bash", "-c", script], env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    lines = out.stdout.split()
    assert lines[0] == os.path.join(ROOT, ".venv", "bin", "python3")
    assert lines[1] == "ok"
    assert lines[2].startswith(ROOT)


def _text(data, stream):
    """The launch's log text. Now and then (3 of 8 runs on a loaded machine, and one CI run) roslaunch's
    stdout ends, after its own last line "done", with a few dozen bytes of what look like Python heap
    words (refcounts, type and heap pointers): written after roslaunch has stopped every node, so most
    likely by roslaunch's own interpreter as it finalises (Debian's ros-roslaunch, CPython 3.11), not by a
    node of ours. Such bytes must not fail a test of what the launch did: they are shown escaped, and
    named in a warning with the bytes around them, so that a new source would be seen."""
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        warnings.warn("%s of the sourced command has a byte that is not UTF-8 at %d: %r"
                      % (stream, e.start, data[max(0, e.start - 200):e.start + 60]))
        return data.decode("utf-8", errors="backslashreplace")


def _sourced(command, port, timeout):
    """`command` in a shell that only sourced the workspace (Debian's PATH, its own ROS master port)."""
    env = {"HOME": os.environ.get("HOME", "/root"), "PATH": "/usr/bin:/bin",
           "ROS_MASTER_URI": "http://localhost:%d" % port}
    out = subprocess.run(["bash", "-c", "source %s && %s" % (SETUP, command)], env=env, capture_output=True,
                         timeout=timeout)
    return subprocess.CompletedProcess(out.args, out.returncode, _text(out.stdout, "stdout"),
                                       _text(out.stderr, "stderr"))


@pytest.mark.skipif(not os.path.isfile(SETUP), reason="no built workspace (install/setup.bash): run make build")
def test_rosrun_planner_bench_needs_only_the_setup_file():
    # It starts a roscore and the intent service (torch) itself when none is up.
    out = _sourced("rosrun sorts planner_bench --json --decisions 1 --iterations 50 --service-searches 1 "
                   "--service-iterations 50", 31731, 300)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert result["service"]["measured"] is True
    assert all(s["service_fallback_decisions"] == 0 for s in result["situations"])


@pytest.mark.skipif(not os.path.isfile(SETUP), reason="no built workspace (install/setup.bash): run make build")
def test_roslaunch_self_play_needs_only_the_setup_file(tmp_path):
    # Not a test fixture with a script file: $(find sorts) is the install space here, without test/.
    scenario = tmp_path / "north_west.yaml"
    scenario.write_text('aircraft:\n  - {id: 0, position: [-6336.1, 7071.1, 837.2], heading_deg: -45.0, '
                        'airspeed_kt: 80, runway: "26", entry: NW}\n')
    out = _sourced("roslaunch -p 31741 sorts self_play.launch agents:=1 episodes:=1 scenario:=%s out:=%s"
                   % (scenario, tmp_path / "run"), 31741, 600)
    assert out.returncode == 0, out.stdout[-2000:] + out.stderr[-2000:]
    with open(tmp_path / "run" / "episodes.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["outcome"] for r in rows] == ["success"]
    assert rows[0]["intent_fallbacks"] == "0"          # the intent service (torch) answered
