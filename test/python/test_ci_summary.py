"""tools/test_summary.py, which decides whether `make test` (and CI) passed."""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
WRAPPER = ('<?xml version="1.0"?><testsuite name="rostest" tests="1" errors="0" failures="0">'
           '<testcase classname="rostest.runner.RosTest" name="test%s" time="1.0"/></testsuite>')
UNIT = ('<?xml version="1.0"?><testsuite name="unit" tests="%d" errors="0" failures="0">%s</testsuite>')


def summary(folder):
    r = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "test_summary.py"), "--suites", "rostest", "--",
                        str(folder)], capture_output=True, text=True)
    return r.returncode, r.stdout


def test_a_rostest_whose_test_node_ran_no_case_fails(tmp_path):
    (tmp_path / "rostest-test_rostest_good.xml").write_text(WRAPPER % "good_check")
    (tmp_path / "rosunit-good_check.xml").write_text(UNIT % (1, '<testcase classname="C" name="test_it"/>'))
    assert summary(tmp_path) == (0, "[test] rostest  1 passed, 0 failed\n1 passed, 0 failed\n")
    # rostest calls this SUCCESS: its test node was shut down before it ran (e.g. a node took its name).
    (tmp_path / "rostest-test_rostest_silent.xml").write_text(WRAPPER % "silent_check")
    (tmp_path / "rosunit-silent_check.xml").write_text(UNIT % (0, ""))
    code, out = summary(tmp_path)
    assert code == 1 and "testsilent_check" in out and "wrote no test case" in out
    os.remove(tmp_path / "rosunit-silent_check.xml")
    code, out = summary(tmp_path)
    assert code == 1 and "rosunit-silent_check.xml missing or empty" in out
