#!/usr/bin/env python3
"""rostest node: keys into teleop_keyboard and Joy messages into
teleop_joystick fly the simulator's human aircraft the way they say: bank
left turns left (heading up, counter-clockwise), climb climbs, faster speeds
up, and the reverse."""
import math
import time
import unittest

import rospy
import rostest
from sensor_msgs.msg import Joy
from std_msgs.msg import String

from sorts.msg import Traffic

KT, FPM = 0.514444, 0.00508


class Latest:
    def __init__(self):
        self.picture = None
        rospy.Subscriber("/traffic", Traffic, self.on_traffic, queue_size=10)

    def on_traffic(self, msg):
        self.picture = msg

    def state(self, ident, timeout=20.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            p = self.picture
            found = [a for a in p.aircraft if a.id == ident] if p is not None else []
            if found:
                return found[0], p.header.stamp.to_sec()
            time.sleep(0.05)
        raise AssertionError("aircraft %d not in the traffic picture after %.0f s" % (ident, timeout))

    def after_sim_seconds(self, ident, seconds):
        """(the aircraft's state `seconds` of sim time from now, how far it
        turned meanwhile [rad], counter-clockwise positive: the sum of the
        heading changes between the pictures seen, so whole circles count)."""
        a, t0 = self.state(ident)
        turned, last = 0.0, a.heading
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            a, t = self.state(ident)
            turned += unwrap(last, a.heading)
            last = a.heading
            if t >= t0 + seconds:
                return a, turned
            time.sleep(0.02)
        raise AssertionError("sim time did not advance %.0f s" % seconds)


def unwrap(a, b):
    return math.atan2(math.sin(b - a), math.cos(b - a))


class Teleop(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_teleop")
        cls.latest = Latest()
        cls.keys = rospy.Publisher("/teleop_keyboard/keys", String, queue_size=10)
        cls.joy = rospy.Publisher("/joy", Joy, queue_size=10)
        cls.latest.state(1)
        cls.latest.state(2)
        deadline = time.monotonic() + 20.0
        while (cls.keys.get_num_connections() == 0 or cls.joy.get_num_connections() == 0) and \
                time.monotonic() < deadline:
            time.sleep(0.05)

    def test_1_keyboard_bank_left_climb_faster(self):
        before, _ = self.latest.state(1)
        self.assertAlmostEqual(before.bank, 0.0, delta=0.02)  # the config's start: wings level, level, 80 kt
        self.keys.publish(String(data="aaa" + "ww" + "ee"))    # 15 deg left, +500 ft/min, 90 kt
        a, turned = self.latest.after_sim_seconds(1, 20.0)
        self.assertAlmostEqual(a.bank, math.radians(15.0), delta=math.radians(1.0))
        self.assertGreater(turned, math.radians(20.0))  # turned left
        self.assertAlmostEqual(a.vertical_rate, 500 * FPM, delta=0.3)
        self.assertGreater(a.position.z, before.position.z + 20.0)
        self.assertAlmostEqual(a.airspeed, 90 * KT, delta=1.0)

    def test_2_keyboard_the_reverse(self):
        self.keys.publish(String(data="x" + "d" * 6 + "c" + "sss" + "q" * 6))  # 30 deg right, -750 ft/min, 60 kt
        b, _ = self.latest.after_sim_seconds(1, 3.0)
        a, turned = self.latest.after_sim_seconds(1, 20.0)
        self.assertAlmostEqual(a.bank, -math.radians(30.0), delta=math.radians(1.0))
        self.assertLess(turned, -math.radians(40.0))  # turned right
        self.assertAlmostEqual(a.vertical_rate, -750 * FPM, delta=0.3)
        self.assertLess(a.position.z, b.position.z - 30.0)
        self.assertAlmostEqual(a.airspeed, 60 * KT, delta=1.0)

    def test_3_joystick_axes(self):
        # Full right bank, full descent, throttle back (axes 0, 1, 3 by config/teleop.yaml).
        msg = Joy(axes=[-1.0, -1.0, 0.0, -1.0], buttons=[0, 0])
        for _ in range(3):
            self.joy.publish(msg)
            time.sleep(0.1)
        a, turned = self.latest.after_sim_seconds(2, 20.0)
        self.assertAlmostEqual(a.bank, -math.radians(30.0), delta=math.radians(1.0))
        self.assertLess(turned, -math.radians(40.0))
        self.assertAlmostEqual(a.vertical_rate, -1000 * FPM, delta=0.3)
        self.assertLess(a.airspeed, 62 * KT)
        # Stick back to rest: wings level, level flight, mid-range speed (90 kt).
        self.joy.publish(Joy(axes=[0.0, 0.0, 0.0, 0.0], buttons=[0, 0]))
        a, _ = self.latest.after_sim_seconds(2, 25.0)
        self.assertAlmostEqual(a.bank, 0.0, delta=math.radians(1.0))
        self.assertAlmostEqual(a.vertical_rate, 0.0, delta=0.3)
        self.assertAlmostEqual(a.airspeed, 90 * KT, delta=1.5)


if __name__ == "__main__":
    rostest.rosrun("sorts", "teleop", Teleop)
