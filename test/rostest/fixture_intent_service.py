#!/usr/bin/env python3
"""TEST FIXTURE, not the intent model: a small deterministic rospy server of
/intent/query (sorts/IntentQuery) so the planner-node rostests run before the
real intent service lands. It checks each request's shape like the real
service must, and answers every node with a fixed, mild distribution that
depends on the node's mover's recent track: level flight and gentle banks are
likelier, and a little more so the vertical rate closest to the track's climb
or descent (kept weak so that it does not feed back into endless climbs).
~num_primitives (252) and ~rates (7, vertical rates per airspeed/bank) fix the
library layout; ~delay_s delays every answer (for deadline tests; read at
each call, so a test can make the service slow and fast again); ~service
names the service (default /intent/query)."""
import math
import time

import rospy

from sorts.srv import IntentQuery, IntentQueryResponse


class FixtureIntent:
    def __init__(self):
        self.num_primitives = int(rospy.get_param("~num_primitives", 252))
        self.rates = int(rospy.get_param("~rates", 7))
        self.banks = int(rospy.get_param("~banks", 9))
        self.delay = float(rospy.get_param("~delay_s", 0.0))
        self.calls = 0
        self.rows = [self.make_row(i) for i in range(self.rates)]  # one row per observed climb class
        rospy.Service(rospy.get_param("~service", "/intent/query"), IntentQuery, self.on_query)

    def row(self, node):
        n, s = node.num_agents, node.num_steps
        base = (node.ego_index * s) * 3
        climb = 0.0
        if s >= 2:
            climb = (node.positions[base + (s - 1) * 3 + 2] - node.positions[base + 2]) / ((s - 1) * node.dt)
        # Vertical-rate index closest to the observed climb (-5.08 .. 5.08 m/s grid).
        rate_index = min(range(self.rates), key=lambda i: abs((i - self.rates // 2) * 1.7 - climb))
        return self.rows[rate_index]

    def make_row(self, rate_index):
        w = []
        for pid in range(self.num_primitives):
            r = pid % self.rates
            b = (pid // self.rates) % self.banks
            w.append(math.exp(-0.15 * abs(r - rate_index) - 0.3 * abs(r - self.rates // 2)
                              - 0.15 * abs(b - self.banks // 2)))
        total = sum(w)
        return [x / total for x in w]

    def on_query(self, req):
        delay = float(rospy.get_param("~delay_s", self.delay))
        if delay > 0.0:
            time.sleep(delay)
        out = []
        for k, node in enumerate(req.nodes):
            if node.num_agents < 1 or node.num_steps < 1 or not 0 <= node.ego_index < node.num_agents:
                return IntentQueryResponse(ok=False, message="node %d: bad num_agents / num_steps / ego_index" % k)
            if len(node.positions) != node.num_agents * node.num_steps * 3 or len(node.goals) != node.num_agents:
                return IntentQueryResponse(ok=False, message="node %d: positions or goals of the wrong length" % k)
            out.extend(self.row(node))
        self.calls += 1
        return IntentQueryResponse(ok=True, message="", num_primitives=self.num_primitives, probabilities=out)


if __name__ == "__main__":
    rospy.init_node("fixture_intent_service")
    FixtureIntent()
    rospy.spin()
