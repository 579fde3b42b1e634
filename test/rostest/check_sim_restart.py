#!/usr/bin/env python3
"""rostest node: kill the simulator (SIGKILL, a crash) during episode 1 of
a 2-episode self-play run and check that the run survives it: episode 0's rows and
files are untouched, episode 1 is noted in interrupted.csv and flown again
from its start (its tracks begin at t = 0 and never repeat a time), and,
the scenario being the same, it lands exactly as episode 0 did. ~out: the
self-play folder; ~kill_at_s: sim time of episode 1 to kill at; ~timeout:
wall seconds to wait."""
import csv
import json
import os
import signal
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest

from sorts.msg import Traffic

KEPT = ("outcome", "time_s", "steps", "closest_approach_m", "reference_error_km")


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class SimRestart(unittest.TestCase):
    def episodes_done(self):
        try:
            with open(os.path.join(self.out, "metrics.json")) as f:
                return json.load(f).get("episodes", 0)
        except (OSError, ValueError):
            return 0

    def wait(self, what, predicate):
        while time.monotonic() < self.deadline and not rospy.is_shutdown():
            if predicate():
                return
            time.sleep(0.05)
        self.fail("timed out waiting for " + what)

    def test_a_restarted_simulator_interrupts_one_episode_and_loses_nothing(self):
        rospy.init_node("check_sim_restart")
        self.out = rospy.get_param("~out")
        kill_at = float(rospy.get_param("~kill_at_s", 60.0))
        self.deadline = time.monotonic() + float(rospy.get_param("~timeout", 600.0))
        seen = []
        rospy.Subscriber("/traffic", Traffic, lambda m: seen.append(m.header.stamp.to_sec()), queue_size=10)

        self.wait("episode 0", lambda: self.episodes_done() >= 1)
        before = read(os.path.join(self.out, "episodes.csv"))
        with open(os.path.join(self.out, "episodes", "ep_0000_tracks.csv"), "rb") as f:
            tracks0 = f.read()
        # Episode 1's clock starts again at 0: its start is the first picture
        # older than the one before it (found in the pictures themselves, not
        # by when this thread noticed episode 0's end, which under load can
        # come after episode 1's first pictures). Kill once it has flown kill_at s.
        def episode_1_time():
            stamps = list(seen)
            restarts = [i for i in range(1, len(stamps)) if stamps[i] < stamps[i - 1]]
            return stamps[-1] if restarts else None

        self.wait("episode 1 at t = %.0f s" % kill_at,
                  lambda: (episode_1_time() or -1.0) >= kill_at and self.episodes_done() == 1)
        # A crash, not a clean shutdown: SIGKILL leaves its registration with
        # the master until roslaunch's respawn takes the name.
        code, _, pid = xmlrpc.client.ServerProxy(rosgraph.Master("/check_sim_restart").lookupNode(
            "/flight_sim")).getPid("/check_sim_restart")
        self.assertEqual(code, 1)
        os.kill(int(pid), signal.SIGKILL)

        self.wait("episode 1 flown again", lambda: self.episodes_done() >= 2)
        rows = read(os.path.join(self.out, "episodes.csv"))
        self.assertEqual(rows[:len(before)], before, "episode 0's rows changed")
        self.assertEqual([r["episode"] for r in rows], ["0", "1"])
        with open(os.path.join(self.out, "episodes", "ep_0000_tracks.csv"), "rb") as f:
            self.assertEqual(f.read(), tracks0, "episode 0's tracks changed")
        noted = read(os.path.join(self.out, "interrupted.csv"))
        self.assertEqual([(r["episode"], r["attempt"]) for r in noted], [("1", "1")])
        self.assertIn("simulator", noted[0]["reason"])
        # Flown again from its start: one track from t = 0, no time twice.
        times = [float(r["t_s"]) for r in read(os.path.join(self.out, "episodes", "ep_0001_tracks.csv"))
                 if r["aircraft"] == "0"]
        self.assertEqual(times[0], 0.0)
        self.assertEqual(times, sorted(set(times)))
        # The same scenario, lockstep: the re-run lands as episode 0 did.
        self.assertEqual(rows[1]["outcome"], "success", rows[1])
        self.assertEqual({k: rows[1][k] for k in KEPT}, {k: rows[0][k] for k in KEPT})


if __name__ == "__main__":
    rostest.rosrun("sorts", "sim_restart", SimRestart)
