#!/usr/bin/env python3
"""rostest node: pictures published by hand. Without an intent service the
planner decides in fallback; a decision picture without its aircraft or with
its state NaN gets no answer (the next answer is for the next good picture),
a NaN state of another aircraft is ignored; a planner with an unknown runway
stays up and silent; dynamic_reconfigure changes the budget; a baseline
planner answers for its aircraft in fallback when its service misses the
deadline; the wind the planner plans with is the picture's, and its cost
map slice that of its runway, in calm air too."""
import math
import time
import unittest

import dynamic_reconfigure.client
import rosnode
import rospy
import rostest
from recording import Recording

from sorts.msg import AircraftCommand, AircraftState, PlannerDecision, Traffic

KT = 1852.0 / 3600.0


def state(aid, t, x0, y0, heading_deg, z=685.0, speed_kt=80.0):
    h = math.radians(heading_deg)
    v = speed_kt * KT
    s = AircraftState(id=aid, role=AircraftState.ROLE_AUTONOMOUS, heading=h, airspeed=v)
    s.header.stamp = rospy.Time(t)
    s.header.frame_id = "map"
    s.position.x, s.position.y, s.position.z = x0 + v * t * math.cos(h), y0 + v * t * math.sin(h), z
    s.velocity.x, s.velocity.y = v * math.cos(h), v * math.sin(h)
    return s


class PlannerInput(Recording, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_planner_input")
        cls.init_recording()
        cls.commands = []
        cls.telemetry = []
        rospy.Subscriber("/aircraft_command", AircraftCommand, cls.on(cls.commands))
        rospy.Subscriber("/planner_decision", PlannerDecision, cls.on(cls.telemetry))
        cls.pub = rospy.Publisher("/traffic", Traffic, queue_size=50)
        deadline = time.monotonic() + 60.0
        while cls.pub.get_num_connections() < 3 and time.monotonic() < deadline:
            time.sleep(0.1)
        # ... and the planners' command publishers reach us.
        time.sleep(1.0)
        cls.t = 0

    def picture(self, decision, ego=True, ego_nan=False, other_nan=False, wind=(0.0, 0.0)):
        type(self).t += 1
        t = self.t
        msg = Traffic(decision=decision)
        msg.header.stamp = rospy.Time(t)
        msg.header.frame_id = "map"
        msg.wind.x, msg.wind.y = wind
        if ego:
            s = state(7, t, -6000.0, 0.0, 0.0)
            if ego_nan:
                s.position.y = float("nan")
            msg.aircraft.append(s)
        other = state(3, t, 2600.0, 1400.0, 180.0, speed_kt=90.0)
        if other_nan:
            other.heading = float("nan")
        msg.aircraft.append(other)
        msg.aircraft.append(state(8, t, 4000.0, 5000.0, -135.0))
        self.pub.publish(msg)
        time.sleep(0.05)  # keep pictures in order and 1 Hz-like for the tracks
        return rospy.Time(t)

    def next_command(self, count):
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline:
            with self.lock:
                mine = [c for c in self.commands if c.aircraft_id == 7]
                if len(mine) >= count:
                    return mine[count - 1]
            time.sleep(0.05)
        self.fail("no command %d" % count)

    def telemetry_for(self, stamp):
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            with self.lock:
                for t in self.telemetry:
                    if t.aircraft_id == 7 and t.header.stamp == stamp:
                        return t
            time.sleep(0.05)
        self.fail("no telemetry for the picture at %s" % stamp.to_sec())

    def test_decisions_bad_input_and_reconfigure(self):
        for _ in range(10):
            self.picture(False)
        first = self.picture(True)
        c = self.next_command(1)
        self.assertEqual(c.decision_stamp, first)
        self.assertEqual(c.mode, AircraftCommand.MODE_PRIMITIVE)
        tel = self.telemetry_for(first)
        self.assertGreater(tel.iterations, 0)
        self.assertLessEqual(tel.iterations, 100)
        self.assertEqual(tel.intent_fallbacks, 1)  # no intent service in this test

        # Bad pictures: no answer; the next answer is for the next good picture.
        self.picture(True, ego=False)
        self.picture(True, ego_nan=True)
        good = self.picture(True, other_nan=True)
        c = self.next_command(2)
        self.assertEqual(c.decision_stamp, good)
        self.assertEqual(self.telemetry_for(good).intent_fallbacks, 2)

        # dynamic_reconfigure: a smaller budget takes effect at the next decision.
        client = dynamic_reconfigure.client.Client("/planner_7/sorts_planner/config/planner", timeout=30)
        cfg = client.update_configuration({"max_iterations": 37, "c2": 4.0})
        self.assertEqual(cfg["max_iterations"], 37)
        self.assertEqual(rospy.get_param("/planner_7/sorts_planner/config/planner/max_iterations"), 37)
        after = self.picture(True)
        c = self.next_command(3)
        self.assertEqual(c.decision_stamp, after)
        tel = self.telemetry_for(after)
        self.assertGreater(tel.iterations, 0)
        self.assertLessEqual(tel.iterations, 37)

        # The planner with an unknown runway is alive and never answered.
        self.assertTrue(rosnode.rosnode_ping("/planner_8/sorts_planner", max_count=1))
        with self.lock:
            self.assertFalse([c for c in self.commands if c.aircraft_id == 8])
        self.assertTrue(rosnode.rosnode_ping("/planner_7/sorts_planner", max_count=1))

        # The baseline planner of aircraft 3 answered the good pictures too,
        # though its service answers after the deadline: in fallback.
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            with self.lock:
                if len([t for t in self.telemetry if t.aircraft_id == 3]) >= 3:
                    break
            time.sleep(0.05)
        with self.lock:
            base = [t for t in self.telemetry if t.aircraft_id == 3]
            base_commands = [c for c in self.commands if c.aircraft_id == 3]
        self.assertTrue(base)
        self.assertTrue(base_commands)
        for t in base:
            self.assertEqual(t.planner, "baseline")
            self.assertTrue(0 <= t.primitive_id < 252)
            self.assertEqual(t.intent_calls, 1)
        self.assertGreaterEqual(len(base), 3)
        self.assertEqual([t.intent_fallbacks for t in base], list(range(1, len(base) + 1)))

    def test_wind_comes_with_the_picture_and_the_cost_map_slice_with_the_runway(self):
        # Aircraft 7 lands on 08 (planner.launch's default runway). A wind
        # from the east: the intent queries' wind is the picture's, and the
        # cost map's slice is runway 08's traffic (-1).
        stamp = self.picture(True, wind=(-5.0, 0.5))
        tel = self.telemetry_for(stamp)
        self.assertAlmostEqual(tel.wind.x, -5.0, places=6)
        self.assertAlmostEqual(tel.wind.y, 0.5, places=6)
        self.assertEqual(tel.traffic_runway, "08")
        self.assertEqual(tel.cost_map_wind_sign, -1)
        # Calm air: still 08's slice (the wind's sign, x = 0, would name 26's traffic).
        tel = self.telemetry_for(self.picture(True))
        self.assertEqual((tel.wind.x, tel.wind.y), (0.0, 0.0))
        self.assertEqual(tel.cost_map_wind_sign, -1)
        # The episode manager names runway 26 in a westerly: 26's slice from the next decision on.
        rospy.set_param("/planner_7/sorts_planner/runway", "26")
        rospy.set_param("/planner_7/sorts_planner/entry", "E")
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            tel = self.telemetry_for(self.picture(True, wind=(5.0, 0.0)))
            if tel.traffic_runway == "26":
                break
        self.assertEqual(tel.traffic_runway, "26")
        self.assertEqual(tel.cost_map_wind_sign, +1)
        self.assertAlmostEqual(tel.wind.x, 5.0, places=6)
        self.assertTrue(rosnode.rosnode_ping("/planner_7/sorts_planner", max_count=1))


if __name__ == "__main__":
    rostest.rosrun("sorts", "planner_input", PlannerInput)
