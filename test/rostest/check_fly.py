#!/usr/bin/env python3
"""rostest node: fly.launch with a joystick and SoRTS as second pilot. The
person's aircraft 0 banks the way the stick says, the planner decides for
aircraft 1 and its commands are flown, and the pilot's view shows the HUD
over aircraft 0 and a label on aircraft 1."""
import math
import time
import unittest

import rospy
import rostest
from sensor_msgs.msg import Joy
from visualization_msgs.msg import MarkerArray

from sorts.msg import PlannerDecision, Traffic


def wait_for(predicate, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline and not rospy.is_shutdown():
        value = predicate()
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError("no %s after %.0f s" % (what, timeout))


class Fly(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_fly")
        cls.picture, cls.decisions, cls.view = None, [], None
        rospy.Subscriber("/traffic", Traffic, lambda m: setattr(cls, "picture", m), queue_size=10)
        rospy.Subscriber("/planner_decision", PlannerDecision, cls.decisions.append, queue_size=100)
        rospy.Subscriber("/pilot_view_markers", MarkerArray, lambda m: setattr(cls, "view", m), queue_size=10)
        cls.joy = rospy.Publisher("/joy", Joy, queue_size=10)
        wait_for(lambda: cls.picture is not None and len(cls.picture.aircraft) == 2, 60.0, "picture of two aircraft")
        wait_for(lambda: cls.joy.get_num_connections() > 0, 30.0, "teleop_joystick on /joy")

    def aircraft(self, ident):
        return next(a for a in self.picture.aircraft if a.id == ident)

    def test_1_the_second_pilot_plans_and_flies(self):
        wait_for(lambda: len([d for d in self.decisions if d.aircraft_id == 1]) >= 3, 90.0,
                 "three decisions of the second pilot")
        ones = [d for d in self.decisions if d.aircraft_id == 1]
        self.assertTrue(all(d.planner == "sorts" and 0 <= d.primitive_id < 252 for d in ones))
        self.assertFalse(any(d.aircraft_id == 0 for d in self.decisions))  # nobody plans for the person

    def test_2_the_stick_banks_the_persons_aircraft(self):
        for _ in range(3):
            self.joy.publish(Joy(axes=[1.0, 0.5, 0.0, 0.0], buttons=[]))  # full left, half climb
            time.sleep(0.1)
        a = wait_for(lambda: (lambda s: s if s.bank > math.radians(29.0) else None)(self.aircraft(0)), 30.0,
                     "aircraft 0 banked 30 deg left")
        self.assertGreater(a.bank, math.radians(29.0))
        wait_for(lambda: self.aircraft(0).vertical_rate > 2.0, 30.0, "aircraft 0 climbing at 500 ft/min")

    def test_3_the_pilots_view(self):
        def hud_and_label():
            v = self.view
            if v is None:
                return None
            hud = [m for m in v.markers if m.ns == "hud"]
            labels = [m for m in v.markers if m.ns == "traffic_label" and m.id == 1]
            return (hud, labels) if hud and labels else None
        hud, labels = wait_for(hud_and_label, 30.0, "HUD and traffic label")
        own = self.aircraft(0)
        self.assertIn("KT", hud[0].text)
        self.assertIn("FT MSL", hud[0].text)
        self.assertLess(math.hypot(hud[0].pose.position.x - own.position.x,
                                   hud[0].pose.position.y - own.position.y), 2000.0)
        self.assertIn("NM", labels[0].text)
        self.assertTrue(labels[0].text.startswith("1 "))


if __name__ == "__main__":
    rostest.rosrun("sorts", "fly", Fly)
