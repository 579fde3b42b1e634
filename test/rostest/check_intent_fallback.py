#!/usr/bin/env python3
"""rostest node: the planner uses the intent service while it runs; once the
service is killed, every decision falls back to p_theta uniform (the
telemetry's fallback counter grows) and the aircraft keeps getting commands;
once a new service process is up, the planner reconnects and uses it again."""
import unittest

import rosnode
import roslaunch
import rospy
import rostest
from recording import Recording

from sorts.msg import AircraftCommand, PlannerDecision, Traffic


class IntentFallback(Recording, unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_intent_fallback")
        cls.init_recording()
        cls.commands = []
        cls.telemetry = []
        rospy.Subscriber("/aircraft_command", AircraftCommand, cls.on(cls.commands))
        rospy.Subscriber("/planner_decision", PlannerDecision, cls.on(cls.telemetry))
        rospy.Subscriber("/traffic", Traffic, lambda msg: None)  # the simulator waits for two subscribers

    def test_killing_the_service_falls_back_and_keeps_deciding(self):
        self.wait_for("3 decisions with the service", lambda: len(self.telemetry) >= 3)
        with self.lock:
            before = list(self.telemetry)
        for t in before:
            self.assertEqual(t.intent_fallbacks, 0)
            self.assertGreater(t.intent_calls, 0)
        killed, failed = rosnode.kill_nodes(["/intent_service"])
        self.assertEqual(failed, [])
        self.assertEqual(killed, ["/intent_service"])
        with self.lock:
            n_commands = len(self.commands)
            n_tel = len(self.telemetry)
        # Decisions go on, and (after at most the one in flight at the kill)
        # each of them counts a fallback.
        self.wait_for("4 more decisions", lambda: len(self.telemetry) >= n_tel + 4 and
                      len(self.commands) >= n_commands + 4)
        with self.lock:
            after = self.telemetry[n_tel:]
            commands = self.commands[n_commands:]
        counts = [t.intent_fallbacks for t in after]
        self.assertEqual(counts, sorted(counts))
        self.assertGreaterEqual(counts[-1] - counts[0], 2, counts)
        self.assertGreaterEqual(counts[-1], 3, counts)
        for t in after:
            self.assertGreater(t.iterations, 0)
        for c in commands:
            self.assertEqual(c.aircraft_id, 7)
            self.assertTrue(0 <= c.primitive_id < 252)
        stamps = [c.decision_stamp.to_sec() for c in commands]
        self.assertEqual(stamps, sorted(stamps))
        self.assertEqual(len(stamps), len(set(stamps)))

        # The service comes back (a new process, the real model): the planner
        # reconnects at a later decision and stops counting fallbacks (an
        # unchanged counter over 3 decisions: each was answered by the service).
        # roslaunch's API resolves the node as the .test file does (rosrun
        # would find the script in both the devel and the install space here).
        launch = roslaunch.scriptapi.ROSLaunch()
        launch.start()
        self.addCleanup(launch.stop)
        service = launch.launch(roslaunch.core.Node("sorts", "intent_service", name="intent_service",
                                                    output="screen"))
        with self.lock:
            n_back = len(self.telemetry)

        self.wait_for("decisions with the restarted service", lambda: self.fallbacks_steady(n_back), timeout=150.0)
        self.assertTrue(service.is_alive(), "the restarted intent service exited")
        with self.lock:
            self.assertGreaterEqual(self.telemetry[-1].intent_fallbacks, counts[-1])   # the count is kept


if __name__ == "__main__":
    rostest.rosrun("sorts", "intent_fallback", IntentFallback)
