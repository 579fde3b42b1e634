#!/usr/bin/env python3
"""rostest node: two sorts_planner instances answer every decision picture of
the lockstep simulator for their own aircraft, within their budget, using the
intent service (no fallbacks), and the tree markers come when asked for."""
import unittest

import rospy
import rostest
from recording import Recording

from sorts.msg import AircraftCommand, PlannerDecision, Traffic
from visualization_msgs.msg import MarkerArray

BUDGET = 200
IDS = (7, 9)


class PlannerNode(Recording, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_planner_node")
        cls.init_recording()
        cls.decision_stamps = []
        cls.commands = []
        cls.telemetry = []
        cls.markers = []
        rospy.Subscriber("/aircraft_command", AircraftCommand, cls.on(cls.commands))
        rospy.Subscriber("/planner_decision", PlannerDecision, cls.on(cls.telemetry))
        rospy.Subscriber("/planner_tree_markers", MarkerArray, cls.on(cls.markers))
        rospy.Subscriber("/traffic", Traffic, cls.on_traffic)

    @classmethod
    def on_traffic(cls, msg):
        if msg.decision:
            with cls.lock:
                cls.decision_stamps.append(msg.header.stamp)

    def test_both_aircraft_are_answered_within_budget(self):
        def per_aircraft(n):
            return lambda: all(sum(1 for c in self.commands if c.aircraft_id == i) >= n for i in IDS)
        self.wait_for("4 commands per aircraft", per_aircraft(4))
        with self.lock:
            commands = list(self.commands)
            telemetry = list(self.telemetry)
            stamps = set(s.to_nsec() for s in self.decision_stamps)
        for i in IDS:
            mine = [c for c in commands if c.aircraft_id == i]
            # One answer per decision picture, each naming a picture that was published.
            answered = [c.decision_stamp.to_nsec() for c in mine]
            self.assertEqual(len(answered), len(set(answered)), "aircraft %d answered a picture twice" % i)
            self.assertTrue(set(answered) <= stamps, "aircraft %d answered an unknown picture" % i)
            for c in mine:
                self.assertEqual(c.mode, AircraftCommand.MODE_PRIMITIVE)
                self.assertTrue(0 <= c.primitive_id < 252, c.primitive_id)
            tel = [t for t in telemetry if t.aircraft_id == i]
            self.assertGreaterEqual(len(tel), 3)
            for t in tel:
                self.assertEqual(t.planner, "sorts")
                self.assertGreater(t.iterations, 0)
                self.assertFalse(t.cornered)  # it searched: some move was clear
                self.assertEqual(t.escape_partner, -1)
                # decision_order: by_id, the default: only a lower id is waited for.
                self.assertTrue(all(j < i for j in t.announced_by), list(t.announced_by))
                self.assertLessEqual(t.iterations, BUDGET)
                self.assertGreater(t.intent_calls, 0)
                self.assertGreater(t.leaves_evaluated, 0)
                self.assertEqual(t.intent_fallbacks, 0)
                self.assertGreater(len(t.top_actions), 0)
                self.assertEqual(len(t.top_actions), len(t.top_visits))
                self.assertEqual(t.top_actions[0], t.primitive_id)
                self.assertEqual(list(t.top_visits), sorted(t.top_visits, reverse=True))
                self.assertLessEqual(sum(t.top_visits), BUDGET)

    def test_tree_markers_show_the_ego_futures(self):
        self.wait_for("tree markers", lambda: any(m.markers and m.markers[0].points for m in self.markers))
        with self.lock:
            m = [m for m in self.markers if m.markers and m.markers[0].points][-1].markers[0]
        self.assertEqual(m.ns, "planner_7")
        self.assertEqual(m.header.frame_id, "map")
        self.assertEqual(len(m.points), len(m.colors))
        self.assertEqual(len(m.points) % 2, 0)


if __name__ == "__main__":
    rostest.rosrun("sorts", "planner_node", PlannerNode)
