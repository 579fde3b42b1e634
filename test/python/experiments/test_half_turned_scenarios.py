"""tools/half_turned_scenarios.py: its files load as scenarios and hold the
exact half-turned image of the random episodes they come from."""
import math
import os
import subprocess
import sys

import numpy as np

from sorts.experiments import episode

ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TOOL = os.path.join(ROOT, "tools", "half_turned_scenarios.py")


def test_the_half_turned_scenes_are_the_images_of_the_random_ones(kbtp, tmp_path):
    run = subprocess.run([sys.executable, TOOL, "--out", str(tmp_path), "--episodes", "3", "--seed", "5"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    ref = np.asarray(kbtp.reference_point)
    for i in range(3):
        original = episode.random_scenario(kbtp, 3, episode.episode_seed(5, i), runway="26")
        turned = episode.load_scenario(str(tmp_path / ("mirror_%02d.yaml" % i)))
        assert len(turned.aircraft) == len(original.aircraft) == 3
        for a, b in zip(original.aircraft, turned.aircraft):
            assert b.id == a.id and a.runway == "26" and b.runway == "08"
            np.testing.assert_allclose(np.asarray(b.position[:2]) - ref, -(np.asarray(a.position[:2]) - ref),
                                       atol=1e-3)
            assert b.position[2] == a.position[2]
            assert abs(math.remainder(b.heading - a.heading - math.pi, 2 * math.pi)) < 1e-9
            # Its entry is the sector opposite the original's (N <-> S, NE <-> SW, ...).
            names = [e.name for e in kbtp.entry_directions]
            assert names.index(b.entry) == (names.index(a.entry) + len(names) // 2) % len(names)
