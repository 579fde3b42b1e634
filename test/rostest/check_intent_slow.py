#!/usr/bin/env python3
"""rostest node: the planner's intent service turns slow (answers in 5 s,
past the planner's 1.5 s deadline), then fast again. While it is slow every
decision is still made and commanded, in fallback (the telemetry's counter
grows); once it is fast the planner uses it again: later decisions call the
service and the counter stops growing."""
import unittest

import rospy
import rostest
from recording import Recording

from sorts.msg import AircraftCommand, PlannerDecision, Traffic


class IntentSlow(Recording, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_intent_slow")
        cls.init_recording()
        cls.commands = []
        cls.telemetry = []
        cls.delay_param = rospy.get_param("~fixture") + "/delay_s"
        rospy.Subscriber("/aircraft_command", AircraftCommand, cls.on(cls.commands))
        rospy.Subscriber("/planner_decision", PlannerDecision, cls.on(cls.telemetry))
        rospy.Subscriber("/traffic", Traffic, lambda msg: None)  # the simulator waits for two subscribers

    def counts(self):
        return len(self.telemetry), len(self.commands)

    def test_a_slow_service_falls_back_and_a_fast_one_is_used_again(self):
        self.wait_for("3 decisions with a fast service", lambda: len(self.telemetry) >= 3)
        with self.lock:
            for t in self.telemetry:
                self.assertEqual(t.intent_fallbacks, 0, t)
                self.assertGreater(t.intent_calls, 0, t)

        rospy.set_param(self.delay_param, 5.0)
        with self.lock:
            n_tel, n_cmd = self.counts()
            before = self.telemetry[-1].intent_fallbacks
        # The decision in flight may still be answered in time; the ones after
        # it are not: at least 3 more decisions made in fallback, each commanded.
        self.wait_for("3 decisions in fallback", lambda: self.telemetry[-1].intent_fallbacks >= before + 3
                      and len(self.commands) > n_cmd + 3, timeout=120.0)
        with self.lock:
            slow = self.telemetry[n_tel:]
            commands = self.commands[n_cmd:]
        for t in slow:
            self.assertGreater(t.iterations, 0, t)          # the search went on with uniform p_theta
        for c in commands:
            self.assertEqual(c.aircraft_id, 7)
            self.assertTrue(0 <= c.primitive_id < 252)
        self.assertEqual(len(commands), len({c.decision_stamp.to_sec() for c in commands}))

        rospy.set_param(self.delay_param, 0.0)
        with self.lock:
            n_fast = len(self.telemetry)

        # The slow call in flight at the change may still cost one or two decisions.
        self.wait_for("the service used again", lambda: self.fallbacks_steady(n_fast), timeout=120.0)
        with self.lock:
            last = self.telemetry[-1]
        self.assertGreaterEqual(last.intent_fallbacks, before + 3)   # the count of the slow phase is kept


if __name__ == "__main__":
    rostest.rosrun("sorts", "intent_slow", IntentSlow)
