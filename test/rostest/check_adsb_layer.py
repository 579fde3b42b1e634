#!/usr/bin/env python3
"""rostest node: true pictures published by hand go through the ADS-B layer
(test/fixtures/adsb_gaps.yaml: 30 m noise, 5 % lost reports, 10 s outages)
to two viewers, one of them a SoRTS planner (planner.launch adsb:=true)."""
import math
import time
import unittest

import numpy as np
import rosnode
import rospy
import rostest
from recording import Recording

from sorts.msg import AircraftCommand, AircraftState, PlannerDecision, Traffic

PICTURES = 120       # 1 s apart in sim time
DECISION_EVERY = 2   # pictures


def true_state(aid, role, t, x0, y0, heading_deg, speed=40.0, z=700.0):
    h = math.radians(heading_deg)
    s = AircraftState(id=aid, role=role, heading=h, airspeed=speed)
    s.header.stamp = rospy.Time.from_sec(max(t, 0.0))
    s.header.frame_id = "map"
    s.position.x, s.position.y, s.position.z = x0 + speed * t * math.cos(h), y0 + speed * t * math.sin(h), z
    s.velocity.x, s.velocity.y = speed * math.cos(h), speed * math.sin(h)
    return s


def picture(t):
    msg = Traffic(decision=t % DECISION_EVERY == 0)
    msg.header.stamp = rospy.Time(t)
    msg.header.frame_id = "map"
    msg.wind.x = 2.0
    msg.aircraft = [true_state(0, AircraftState.ROLE_AUTONOMOUS, t, 9000.0, 0.0, 180.0),        # 26's final, inbound
                    true_state(1, AircraftState.ROLE_AUTONOMOUS, t, -6000.0, 3000.0, 0.0),      # a viewer without planner
                    true_state(2, AircraftState.ROLE_SCRIPTED, t, 4000.0, -5000.0, 90.0, 35.0)]  # crossing north
    return msg


class AdsbLayer(Recording, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_adsb_layer")
        cls.init_recording()
        cls.seen = {0: [], 1: []}
        cls.commands, cls.telemetry = [], []
        for viewer in cls.seen:
            rospy.Subscriber("/adsb/traffic_%d" % viewer, Traffic, cls.on(cls.seen[viewer]), queue_size=500)
        rospy.Subscriber("/aircraft_command", AircraftCommand, cls.on(cls.commands))
        rospy.Subscriber("/planner_decision", PlannerDecision, cls.on(cls.telemetry))
        cls.pub = rospy.Publisher("/traffic", Traffic, queue_size=500)
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline and (cls.pub.get_num_connections() < 1 or not rosnode.rosnode_ping(
                "/planner_0/sorts_planner", max_count=1)):
            time.sleep(0.2)
        time.sleep(2.0)   # the layer's topics reach the planner and us

    def fly(self):
        """One episode: PICTURES pictures, with the same seed."""
        rospy.set_param("/adsb_layer/episode_seed", 42)
        with self.lock:
            start = {v: len(m) for v, m in self.seen.items()}
        for t in range(PICTURES):
            self.pub.publish(picture(t))
            time.sleep(0.03)
        self.wait_for("the layer's pictures", lambda: all(len(self.seen[v]) - start[v] >= PICTURES for v in self.seen),
                      timeout=60.0)
        with self.lock:
            return {v: list(self.seen[v][start[v]:start[v] + PICTURES]) for v in self.seen}

    def test_viewers_noise_losses_repeatability_and_a_planner_through_outages(self):
        first = self.fly()
        # Every decision picture answered, though aircraft 2 went missing for 10 s at a time.
        decisions = [rospy.Time(t) for t in range(0, PICTURES, DECISION_EVERY)]
        self.wait_for("an answer to every decision", lambda: {c.decision_stamp for c in self.commands
                                                               if c.aircraft_id == 0} >= set(decisions), timeout=120.0)
        self.assertTrue(rosnode.rosnode_ping("/planner_0/sorts_planner", max_count=1))

        for viewer, pictures in first.items():
            self.assertEqual([p.header.stamp.to_sec() for p in pictures], list(range(PICTURES)))
            for p in pictures:
                self.assertAlmostEqual(p.wind.x, 2.0)
                own = [a for a in p.aircraft if a.id == viewer]
                truth = {a.id: a for a in picture(p.header.stamp.to_sec()).aircraft}
                # Itself exactly, in every picture.
                self.assertEqual(len(own), 1)
                self.assertEqual((own[0].position.x, own[0].position.y), (truth[viewer].position.x,
                                                                          truth[viewer].position.y))
        # Others: reports 0.5 s old, ~30 m off, 25 ft altitude steps, some missing.
        errors, missing = [], 0
        for p in first[0]:
            t = p.header.stamp.to_sec()
            rep = {a.id: a for a in p.aircraft}
            if 2 not in rep:
                missing += 1
                continue
            a = rep[2]
            self.assertAlmostEqual(a.header.stamp.to_sec(), max(t - 0.5, 0.0), places=6)  # ROS time starts at 0
            then = true_state(2, AircraftState.ROLE_SCRIPTED, t - 0.5, 4000.0, -5000.0, 90.0, 35.0)
            errors.append((a.position.x - then.position.x, a.position.y - then.position.y))
            self.assertAlmostEqual(a.position.z / (25 * 0.3048), round(a.position.z / (25 * 0.3048)), places=6)
            self.assertEqual(a.role, AircraftState.ROLE_SCRIPTED)
        errors = np.array(errors)
        self.assertTrue(10 <= missing <= 70, missing)              # outages of 10 s plus 5 % single losses
        self.assertTrue(8.0 < np.sqrt(np.mean(errors ** 2)) < 60.0, np.sqrt(np.mean(errors ** 2)))
        self.assertGreater(np.min(np.hypot(errors[:, 0], errors[:, 1])), 0.0)

        # Both viewers receive the same broadcasts of aircraft 2.
        for p0, p1 in zip(first[0], first[1]):
            r0 = [(a.position.x, a.position.y, a.position.z) for a in p0.aircraft if a.id == 2]
            r1 = [(a.position.x, a.position.y, a.position.z) for a in p1.aircraft if a.id == 2]
            self.assertEqual(r0, r1)

        # The planner predicted aircraft 2 on through its outages, and only while it was missing.
        with self.lock:
            tel = {m.header.stamp: m for m in self.telemetry if m.aircraft_id == 0}
        coasted_2 = 0
        for p in first[0]:
            if p.header.stamp not in tel:
                continue
            present = {a.id for a in p.aircraft}
            self.assertFalse(set(tel[p.header.stamp].coasted) & present)
            coasted_2 += 2 in tel[p.header.stamp].coasted
        self.assertGreaterEqual(coasted_2, 2)

        # The same episode seed again (sim time goes back): the same reports and losses.
        again = self.fly()
        for p, q in zip(first[1], again[1]):
            self.assertEqual([(a.id, a.position.x, a.position.y, a.position.z) for a in p.aircraft],
                             [(a.id, a.position.x, a.position.y, a.position.z) for a in q.aircraft])


if __name__ == "__main__":
    rostest.rosrun("sorts", "adsb_layer", AdsbLayer)
