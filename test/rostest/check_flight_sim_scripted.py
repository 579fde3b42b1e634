#!/usr/bin/env python3
"""rostest node: the simulator publishes the traffic picture and TF at the
configured rate in sim time, replays scripted tracks, and refuses malformed
commands and spawns while it keeps running."""
import math
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import Point

from sorts.msg import AircraftCommand, AircraftState, SimStatus, Traffic
from sorts.srv import RemoveAircraft, SpawnAircraft


def collect(count, timeout=30.0):
    """The next `count` traffic pictures (waiting at most `timeout` wall seconds)."""
    got = []
    sub = rospy.Subscriber("/traffic", Traffic, got.append)
    deadline = time.monotonic() + timeout
    while len(got) < count and time.monotonic() < deadline and not rospy.is_shutdown():
        time.sleep(0.05)
    sub.unregister()
    return got


class ScriptedReplay(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_flight_sim_scripted")
        rospy.wait_for_service("/flight_sim/spawn", timeout=30.0)
        cls.spawn = rospy.ServiceProxy("/flight_sim/spawn", SpawnAircraft)
        cls.remove = rospy.ServiceProxy("/flight_sim/remove", RemoveAircraft)
        cls.commands = rospy.Publisher("/aircraft_command", AircraftCommand, queue_size=10)

    def test_1_pictures_at_the_configured_rate_in_sim_time(self):
        pictures = collect(12)
        self.assertGreaterEqual(len(pictures), 12)
        stamps = [p.header.stamp.to_sec() for p in pictures]
        for a, b in zip(stamps, stamps[1:]):
            self.assertAlmostEqual(b - a, 0.5, places=6)  # rate:=2 pictures per sim second
        last = pictures[-1]
        self.assertEqual(last.header.frame_id, "map")
        by_id = {a.id: a for a in last.aircraft}
        self.assertEqual(sorted(by_id), [1, 2])
        t = last.header.stamp.to_sec()
        one = by_id[1]
        self.assertEqual(one.role, AircraftState.ROLE_SCRIPTED)
        # The fixture: aircraft 1 flies x = -6000 + 41 t at y = 2000, z = 685.
        self.assertAlmostEqual(one.position.x, -6000.0 + 41.0 * t, delta=1e-3)
        self.assertAlmostEqual(one.position.y, 2000.0, delta=1e-3)
        self.assertAlmostEqual(one.velocity.x, 41.0, delta=1e-6)
        self.assertAlmostEqual(one.heading, 0.0, delta=1e-6)
        self.assertAlmostEqual(by_id[2].heading, math.pi / 2, delta=0.05)

    def test_2_tf_follows_the_aircraft(self):
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        tf = buffer.lookup_transform("map", "aircraft_2", rospy.Time(0), rospy.Duration(10.0))
        self.assertAlmostEqual(tf.transform.translation.x, 5000.0, delta=1e-3)
        t = tf.header.stamp.to_sec()
        self.assertAlmostEqual(tf.transform.translation.y, -6000.0 + 35.0 * t, delta=1e-3)

    def test_3_malformed_commands_and_spawns_are_refused_and_the_node_stays_up(self):
        bad = [AircraftCommand(aircraft_id=99, mode=AircraftCommand.MODE_PRIMITIVE, primitive_id=3),
               AircraftCommand(aircraft_id=1, mode=AircraftCommand.MODE_SETPOINTS, airspeed=40.0),  # scripted
               AircraftCommand(aircraft_id=1, mode=9)]
        rospy.sleep(0.5)
        for cmd in bad:
            self.commands.publish(cmd)
        refused = self.spawn(id=5, role=AircraftState.ROLE_AUTONOMOUS,
                             position=Point(float("nan"), 0.0, 700.0), heading=0.0, airspeed=40.0)
        self.assertFalse(refused.ok)
        self.assertIn("NaN", refused.message)
        self.assertFalse(self.spawn(id=1, role=AircraftState.ROLE_AUTONOMOUS, position=Point(0, 0, 700),
                                    heading=0.0, airspeed=40.0).ok)  # duplicate id
        ok = self.spawn(id=5, role=AircraftState.ROLE_AUTONOMOUS, position=Point(0.0, -3000.0, 700.0),
                        heading=0.0, airspeed=40.0)
        self.assertTrue(ok.ok, ok.message)
        # NaN set-points refused, primitive out of range refused, huge airspeed clamped.
        for cmd in (AircraftCommand(aircraft_id=5, mode=AircraftCommand.MODE_SETPOINTS, airspeed=float("nan")),
                    AircraftCommand(aircraft_id=5, mode=AircraftCommand.MODE_PRIMITIVE, primitive_id=999),
                    AircraftCommand(aircraft_id=5, mode=AircraftCommand.MODE_SETPOINTS, airspeed=500.0,
                                    bank=0.0, vertical_rate=0.0)):
            self.commands.publish(cmd)
        pictures = collect(20)
        self.assertGreaterEqual(len(pictures), 20)  # still publishing
        five = [a for a in pictures[-1].aircraft if a.id == 5][0]
        self.assertTrue(all(math.isfinite(v) for v in (five.position.x, five.position.y, five.airspeed)))
        self.assertLessEqual(five.airspeed, 140 * 1852.0 / 3600.0 + 1e-6)
        self.assertGreater(five.airspeed, 45.0)  # accelerating towards the clamped command
        self.assertTrue(self.remove(id=5).ok)
        self.assertFalse(self.remove(id=5).ok)
        status = rospy.wait_for_message("/flight_sim/status", SimStatus, timeout=10.0)
        self.assertGreater(status.real_time_factor, 5.0)


if __name__ == "__main__":
    rostest.rosrun("sorts", "flight_sim_scripted", ScriptedReplay)
