#!/usr/bin/env python3
"""rostest node: /intent/query answers batches with valid distributions and
refuses malformed requests without going down."""
import math
import unittest

import rospy
import rostest

from sorts.msg import IntentNode
from sorts.srv import IntentQuery

SERVICE = "/intent/query"


def straight_track(x0, y0, z, heading, speed, steps):
    """Positions of an aircraft flying straight and level, oldest first, ending at (x0, y0, z)."""
    out = []
    for k in range(steps):
        back = (steps - 1 - k) * speed
        out += [x0 - back * math.cos(heading), y0 - back * math.sin(heading), z]
    return out


def node(ego, steps, agents):
    """A node with `agents` aircraft: one on final for 08, the others on the 08 downwind."""
    positions, goals = [], []
    for a in range(agents):
        if a == 0:
            positions += straight_track(-3000.0, 0.0, 600.0, 0.0, 33.0, steps)
        else:
            positions += straight_track(-500.0 * a, 1400.0, 685.0, math.pi, 45.0, steps)
        goals.append(0)
    return IntentNode(ego_index=ego, num_agents=agents, num_steps=steps, dt=1.0,
                      positions=positions, goals=goals, wind=[-3.0, 1.0])


class IntentServiceCheck(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_intent_service")
        rospy.wait_for_service(SERVICE, timeout=90.0)
        cls.query = rospy.ServiceProxy(SERVICE, IntentQuery)

    def assert_distributions(self, res, n):
        self.assertTrue(res.ok, res.message)
        self.assertEqual(res.num_primitives, 252)
        self.assertEqual(len(res.probabilities), n * 252)
        for i in range(n):
            row = res.probabilities[i * 252:(i + 1) * 252]
            self.assertGreaterEqual(min(row), 0.0)
            self.assertAlmostEqual(sum(row), 1.0, places=4)

    def test_batched_query(self):
        # Mixed nodes: different movers, aircraft counts and history lengths
        # (shorter than t_obs is padded, longer is cut).
        nodes = [node(0, 10, 2), node(1, 10, 2), node(0, 3, 3), node(2, 30, 4), node(0, 2, 1)]
        res = self.query(nodes=nodes)
        self.assert_distributions(res, len(nodes))
        # The aircraft on final (mover 0) and on downwind (mover 1) get different answers.
        self.assertNotEqual(list(res.probabilities[:252]), list(res.probabilities[252:504]))

    def test_malformed_queries_get_errors_and_the_service_stays_up(self):
        bad_size = node(0, 10, 2)
        bad_size.positions = bad_size.positions[:-3]
        bad_nan = node(0, 10, 2)
        bad_nan.positions = [float("nan")] + list(bad_nan.positions[1:])
        bad_ego = node(5, 10, 2)
        for bad, word in ((bad_size, "positions"), (bad_nan, "NaN"), (bad_ego, "ego_index")):
            res = self.query(nodes=[node(0, 10, 2), bad])
            self.assertFalse(res.ok)
            self.assertIn("node 1", res.message)
            self.assertIn(word, res.message)
            self.assertEqual(len(res.probabilities), 0)
        # Still serving.
        self.assert_distributions(self.query(nodes=[node(0, 10, 2)]), 1)

    def test_empty_query(self):
        res = self.query(nodes=[])
        self.assertTrue(res.ok)
        self.assertEqual(len(res.probabilities), 0)


if __name__ == "__main__":
    rostest.rosrun("sorts", "intent_service_check", IntentServiceCheck)
