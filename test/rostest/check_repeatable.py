#!/usr/bin/env python3
"""rostest node: lockstep self-play repeats exactly. self_play.launch (beside
it) flies the same scenario as episodes 0 and 1 with the same planner and
intent-service processes; while episode 1 flies, CPU-burning processes load
every core. Both episodes must give the same tracks CSV, the same outcome
columns of episodes.csv and, for the scenario's pilot-model aircraft, the
same rows of humans.csv: nothing may depend on wall-clock timing, machine
load, or what the planners, the pilot model and the intent service did
before.
~out: the run's folder; ~agents; ~timeout: wall seconds to wait."""
import csv
import json
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest

# Wall-clock figures: the only columns that may differ.
TIMING_COLUMNS = {"decision_ms_median", "decision_ms_p95"}
# What tells the two episodes apart by construction.
EPISODE_COLUMNS = {"episode", "seed"}


def episodes_done(out):
    path = os.path.join(out, "metrics.json")
    if not os.path.isfile(path):
        return 0
    with open(path) as f:
        return json.load(f).get("episodes", 0)


def track_rows(out, episode):
    with open(os.path.join(out, "episodes", "ep_%04d_tracks.csv" % episode), newline="") as f:
        return [{k: v for k, v in r.items() if k != "episode"} for r in csv.DictReader(f)]


class Repeatable(unittest.TestCase):
    def wait_for(self, out, count, deadline):
        while episodes_done(out) < count and time.monotonic() < deadline and not rospy.is_shutdown():
            time.sleep(0.5)
        self.assertGreaterEqual(episodes_done(out), count, "episode %d did not finish in time" % (count - 1))

    def test_the_same_scenario_flies_the_same_under_load(self):
        rospy.init_node("check_repeatable")
        out = rospy.get_param("~out")
        agents = int(rospy.get_param("~agents"))
        deadline = time.monotonic() + float(rospy.get_param("~timeout", 800.0))
        self.wait_for(out, 1, deadline)
        # Busy loops that end with this process, however it ends.
        burn = "import os\nparent = %d\nwhile os.getppid() == parent: pass\n" % os.getpid()
        burners = [subprocess.Popen([sys.executable, "-c", burn]) for _ in range(os.cpu_count() or 2)]
        try:
            self.wait_for(out, 2, deadline)
        finally:
            for p in burners:
                p.kill()
                p.wait()
        with open(os.path.join(out, "episodes.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        by_episode = {e: sorted((r for r in rows if int(r["episode"]) == e), key=lambda r: int(r["aircraft"]))
                      for e in (0, 1)}
        self.assertEqual([len(by_episode[0]), len(by_episode[1])], [agents, agents])
        for a, b in zip(by_episode[0], by_episode[1]):
            for column in a:
                if column not in TIMING_COLUMNS | EPISODE_COLUMNS:
                    self.assertEqual(a[column], b[column], "aircraft %s: %s differs" % (a["aircraft"], column))
            self.assertEqual(a["intent_fallbacks"], "0", "an intent call fell back in lockstep: %s" % a)
        pilots_path = os.path.join(out, "humans.csv")
        if os.path.isfile(pilots_path):
            with open(pilots_path, newline="") as f:
                pilots = list(csv.DictReader(f))
            p0 = [r for r in pilots if int(r["episode"]) == 0]
            p1 = [r for r in pilots if int(r["episode"]) == 1]
            self.assertTrue(p0 and len(p0) == len(p1), "pilot rows of both episodes")
            for a, b in zip(p0, p1):
                for column in a:
                    if column not in EPISODE_COLUMNS:
                        self.assertEqual(a[column], b[column], "pilot %s: %s differs" % (a["aircraft"], column))
        first, second = track_rows(out, 0), track_rows(out, 1)
        self.assertGreater(len(first), 100)
        self.assertEqual(len(first), len(second), "the tracks differ in length")
        for i, (a, b) in enumerate(zip(first, second)):
            self.assertEqual(a, b, "tracks differ from sample %d on" % i)


if __name__ == "__main__":
    rostest.rosrun("sorts", "repeatable", Repeatable)
