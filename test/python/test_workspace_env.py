"""Sourcing the built workspace is all a ROS user does: with only Debian's
PATH, `source install/setup.bash` gives a python3 that imports torch and
rospy (the nodes' `#!/usr/bin/env python3`), and finds the package."""
import os
import subprocess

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
