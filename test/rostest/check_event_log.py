#!/usr/bin/env python3
"""rostest node: the event log of a run holds its traffic and events, and
replays with the standard lcm-logplayer and with `sorts replay`."""
import os
import subprocess
import sys
import time
import unittest

import rosnode
import rospy
import rostest

from sorts.viz import event_log
from geometry_msgs.msg import Point

from sorts.msg import AircraftCommand, Traffic
from sorts.srv import RemoveAircraft, SpawnAircraft



class EventLog(unittest.TestCase):
    def test_log_replays(self):
        rospy.init_node("check_event_log")
        log_path = rospy.get_param("/event_logger/log_file")
        commands = rospy.Publisher("/aircraft_command", AircraftCommand, queue_size=10)
        seen = []
        rospy.Subscriber("/traffic", Traffic, seen.append)
        deadline = time.monotonic() + 30.0
        while len(seen) < 40 and time.monotonic() < deadline:
            time.sleep(0.05)
        commands.publish(AircraftCommand(aircraft_id=99, mode=AircraftCommand.MODE_PRIMITIVE, primitive_id=1))
        rospy.ServiceProxy("/flight_sim/spawn", SpawnAircraft)(
            id=5, role=0, position=Point(0.0, -3000.0, 700.0), heading=0.0, airspeed=40.0)
        time.sleep(0.5)
        rospy.ServiceProxy("/flight_sim/remove", RemoveAircraft)(id=5)
        time.sleep(1.0)
        rosnode.kill_nodes(["/event_logger"])  # closes the log
        deadline = time.monotonic() + 10.0
        while "/event_logger" in rosnode.get_node_names() and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(0.5)

        log = event_log.read(log_path)
        self.assertGreaterEqual(len(log["TRAFFIC"]), 30)
        self.assertIn(("spawn", 5), [(e.kind, e.aircraft_id) for e in log["EVENT"]])
        self.assertIn(("removed", 5), [(e.kind, e.aircraft_id) for e in log["EVENT"]])
        self.assertEqual(log["COMMAND"][0].aircraft_id, 99)
        tracks = event_log.tracks(log["TRAFFIC"])
        t, xyz, role = tracks[1]
        self.assertEqual(role, 1)
        # The fixture: aircraft 1 flies x = -6000 + 41 t.
        for ti, p in zip(t, xyz):
            self.assertAlmostEqual(p[0], -6000.0 + 41.0 * ti, delta=1e-3)

        # The standard player reads it: replay it into a second log file (LCM's file provider).
        copy = log_path + ".copy.lcm"
        if os.path.exists(copy):
            os.remove(copy)
        subprocess.run(["lcm-logplayer", "-s", "1000", "-l", "file://%s?mode=w" % copy, log_path], check=True,
                       timeout=60, capture_output=True)
        replayed = event_log.read(copy)
        self.assertEqual(len(replayed["TRAFFIC"]), len(log["TRAFFIC"]))
        self.assertEqual(replayed["TRAFFIC"][-1].encode(), log["TRAFFIC"][-1].encode())

        png = log_path + ".png"
        run = subprocess.run([sys.executable, "-m", "sorts.cli", "replay", log_path, "--out", png],
                             capture_output=True, text=True, timeout=120)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertIn("TRAFFIC", run.stdout)
        self.assertGreater(os.path.getsize(png), 20000)


if __name__ == "__main__":
    rostest.rosrun("sorts", "event_log", EventLog)
