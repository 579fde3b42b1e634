#!/usr/bin/env python3
"""rostest node: kill a planner node mid-episode and check that only its
aircraft fails (planner_failed) while the run goes on: the other aircraft
lands, the node is respawned and the next episode lands both. ~out: the
self-play folder; ~kill: the node; ~kill_at_s: sim time of episode 0 to kill
it at; ~timeout: wall seconds to wait."""
import csv
import json
import os
import time
import unittest

import rosnode
import rospy
import rostest

from sorts.msg import Traffic


class PlannerFailure(unittest.TestCase):
    def test_a_dead_planner_fails_only_its_aircraft(self):
        rospy.init_node("check_planner_failure")
        out = rospy.get_param("~out")
        victim = rospy.get_param("~kill")
        kill_at = float(rospy.get_param("~kill_at_s", 60.0))
        deadline = time.monotonic() + float(rospy.get_param("~timeout", 600.0))
        seen = []
        rospy.Subscriber("/traffic", Traffic, lambda m: seen.append(m.header.stamp.to_sec()), queue_size=10)
        while time.monotonic() < deadline and not (seen and seen[-1] >= kill_at):
            time.sleep(0.05)
        self.assertTrue(seen and seen[-1] >= kill_at, "episode 0 never reached t = %.0f s" % kill_at)
        killed, failed = rosnode.kill_nodes([victim])
        self.assertEqual(killed, [victim], "could not kill %s (%s)" % (victim, failed))
        metrics = os.path.join(out, "metrics.json")
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if os.path.isfile(metrics):
                with open(metrics) as f:
                    if json.load(f).get("episodes", 0) >= 2:
                        break
            time.sleep(1.0)
        with open(os.path.join(out, "episodes.csv"), newline="") as f:
            rows = {(int(r["episode"]), int(r["aircraft"])): r for r in csv.DictReader(f)}
        self.assertEqual(sorted(rows), [(0, 0), (0, 1), (1, 0), (1, 1)])
        self.assertEqual(rows[(0, 1)]["outcome"], "planner_failed", rows[(0, 1)])
        self.assertIn("planner node %s" % victim, rows[(0, 1)]["detail"])
        self.assertGreaterEqual(float(rows[(0, 1)]["time_s"]), kill_at)
        self.assertEqual(rows[(0, 0)]["outcome"], "success", rows[(0, 0)])   # the other flew on and landed
        for a in (0, 1):                                                    # the respawned planner flies again
            self.assertEqual(rows[(1, a)]["outcome"], "success", rows[(1, a)])
        with open(metrics) as f:
            self.assertEqual(json.load(f)["planner_failed_rate"]["count"], 1)


if __name__ == "__main__":
    rostest.rosrun("sorts", "planner_failure", PlannerFailure)
