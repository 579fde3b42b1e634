#!/usr/bin/env python3
"""rostest node: in lockstep, sim time waits for the planner's answer to each
decision picture; the answered primitive is flown; a missed deadline lets
time go on with the last command and is counted."""
import threading
import time
import unittest

import rospy
import rostest

from sorts.msg import AircraftCommand, SimStatus, Traffic

KT = 1852.0 / 3600.0
STRAIGHT_LEVEL_80KT = 94  # (airspeed 1 * 9 banks + bank 4) * 7 vertical rates + rate 3


class Lockstep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_flight_sim_lockstep")
        cls.answer = True
        cls.pictures = []
        cls.lock = threading.Lock()
        cls.commands = rospy.Publisher("/aircraft_command", AircraftCommand, queue_size=10)
        # Like a planner: be connected for answers before listening for pictures
        # (the simulator starts when /traffic has its first subscriber).
        deadline = time.monotonic() + 20.0
        while cls.commands.get_num_connections() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        rospy.Subscriber("/traffic", Traffic, cls.on_traffic)

    @classmethod
    def on_traffic(cls, msg):
        with cls.lock:
            cls.pictures.append(msg)
        if msg.decision and cls.answer:
            cls.commands.publish(AircraftCommand(aircraft_id=7, mode=AircraftCommand.MODE_PRIMITIVE,
                                                 primitive_id=STRAIGHT_LEVEL_80KT, decision_stamp=msg.header.stamp))

    def wait_sim_time(self, t, timeout=30.0):
        """The last picture once sim time reaches t (waiting in wall time)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            with self.lock:
                if self.pictures and self.pictures[-1].header.stamp.to_sec() >= t:
                    return self.pictures[-1]
            time.sleep(0.05)
        self.fail("sim time did not reach %.0f s" % t)

    def test_1_answered_decisions_fly_the_primitive(self):
        last = self.wait_sim_time(40.0)
        with self.lock:
            decisions = [p for p in self.pictures if p.decision]
        self.assertGreaterEqual(len(decisions), 8)
        steps = [b.header.stamp.to_sec() - a.header.stamp.to_sec() for a, b in zip(decisions, decisions[1:])]
        self.assertTrue(all(abs(s - 5.0) < 1e-6 for s in steps), steps)
        ac = [a for a in last.aircraft if a.id == 7][0]
        t = last.header.stamp.to_sec()
        # Straight and level at 80 kt from x = -6000 m along +x.
        self.assertAlmostEqual(ac.position.x, -6000.0 + 80 * KT * t, delta=30.0)
        self.assertAlmostEqual(ac.position.y, 0.0, delta=5.0)
        self.assertAlmostEqual(ac.position.z, 685.0, delta=5.0)
        status = rospy.wait_for_message("/flight_sim/status", SimStatus, timeout=10.0)
        self.assertEqual(list(status.aircraft_ids), [7])
        self.assertEqual(list(status.deadline_misses), [0])

    def test_2_a_silent_planner_misses_the_deadline_and_time_goes_on(self):
        type(self).answer = False
        with self.lock:
            start = self.pictures[-1].header.stamp.to_sec()
        self.wait_sim_time(start + 12.0, timeout=20.0)
        status = rospy.wait_for_message("/flight_sim/status", SimStatus, timeout=10.0)
        self.assertGreaterEqual(status.deadline_misses[0], 2)


if __name__ == "__main__":
    rostest.rosrun("sorts", "flight_sim_lockstep", Lockstep)
