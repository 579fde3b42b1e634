#!/usr/bin/env python3
"""rostest node: closed loop. One autonomous aircraft starts on the 10 km ring
and flies the planner's primitives in the lockstep simulator until it lands on
its runway (sorts.maps.landing, the stabilised-approach definition the
planner's terminal test and the judge use), having flown the pattern as
pilots do (~entry: its entry direction; a downwind of 20 s or more, as the
report measures it, unless the entry is a straight-in). Prints the track it
flew."""
import math
import threading
import time
import unittest

import rospy
import rostest

from sorts.experiments import pattern_conformance
from sorts.maps import airport as airport_model
from sorts.maps import landing
from sorts.msg import PlannerDecision, Traffic

AIRCRAFT = 5


class ClosedLoopLanding(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_closed_loop_landing")
        cls.airport = airport_model.from_rosparam("/airport")
        cls.runway = rospy.get_param("~runway", "08")
        cls.entry = rospy.get_param("~entry", "")
        cls.samples = []
        cls.max_sim_time = float(rospy.get_param("~max_sim_time", 900.0))
        cls.lock = threading.Lock()
        cls.landed_at = None
        cls.approach = landing.ApproachProgress()
        cls.last = None
        cls.decisions = 0
        rospy.Subscriber("/planner_decision", PlannerDecision, cls.on_decision)
        rospy.Subscriber("/traffic", Traffic, cls.on_traffic)

    @classmethod
    def on_decision(cls, msg):
        with cls.lock:
            cls.decisions += 1

    @classmethod
    def on_traffic(cls, msg):
        for a in msg.aircraft:
            if a.id != AIRCRAFT:
                continue
            t = msg.header.stamp.to_sec()
            with cls.lock:
                cls.last = (t, a.position.x, a.position.y, a.position.z)
                if cls.landed_at is None:
                    cls.samples.append(cls.last)
                runway = cls.airport.runway_index(cls.runway)
                course = math.atan2(a.velocity.y, a.velocity.x)
                if landing.advance_approach(cls.airport, runway, cls.approach, a.position.x, a.position.y,
                                            a.position.z, course, a.vertical_rate) and cls.landed_at is None:
                    cls.landed_at = t

    def test_lands_from_the_ring(self):
        # Wall-clock guard only against a hung run; the criterion is sim time.
        deadline = time.monotonic() + 400.0
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                if self.landed_at is not None or (self.last and self.last[0] > self.max_sim_time):
                    break
            time.sleep(0.2)
        with self.lock:
            track = ["t=%.0f (%.0f, %.0f, %.0f)" % p for p in self.samples[::30]]
            rospy.loginfo("closed loop: %d decisions; track: %s", self.decisions, "; ".join(track))
            self.assertGreater(self.decisions, 0)
            self.assertIsNotNone(self.landed_at, "not landed by sim time %s; last %s" %
                                 (self.max_sim_time, self.last))
            print("landed after %.0f sim s, %d decisions" % (self.landed_at, self.decisions))
            samples = list(self.samples)
        runway = self.airport.runway_index(self.runway)
        flown = pattern_conformance.approach(self.airport, runway, [p[0] for p in samples],
                                             [p[1:] for p in samples], entry=self.entry or None)
        print("flown: %.0f s of downwind, established %.0f m, crossed the field low: %s"
              % (flown.downwind_s, flown.established_final_m or 0.0, flown.crossed_field_low))
        self.assertIsNotNone(flown.established_final_m, "the track does not land by the definition")
        self.assertGreaterEqual(flown.established_final_m, self.airport.landing.min_established)
        if self.entry and not flown.straight_in:
            self.assertTrue(flown.flew_downwind, "a pattern entry without a downwind")


if __name__ == "__main__":
    rostest.rosrun("sorts", "closed_loop_landing", ClosedLoopLanding)
