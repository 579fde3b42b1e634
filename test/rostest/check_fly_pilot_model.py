#!/usr/bin/env python3
"""rostest node: fly.launch with the reactive pilot model as second pilot.
The pilot model flies aircraft 1 (set-points answering the pictures, at its
own cruise speed) and is told to leave the person's aircraft 0 alone."""
import time
import unittest

import rospy
import rostest

from sorts.msg import AircraftCommand, Traffic


class FlyWithPilotModel(unittest.TestCase):
    def test_the_pilot_model_flies_aircraft_1_only(self):
        rospy.init_node("check_fly_pilot_model")
        pictures, commands = [], []
        rospy.Subscriber("/traffic", Traffic, pictures.append, queue_size=100)
        rospy.Subscriber("/aircraft_command", AircraftCommand, commands.append, queue_size=1000)
        deadline = time.monotonic() + 120.0
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if pictures and pictures[-1].header.stamp.to_sec() > 90.0:
                break
            time.sleep(0.2)
        self.assertTrue(pictures and pictures[-1].header.stamp.to_sec() > 90.0, "90 s of sim time")
        mine = [c for c in commands if c.aircraft_id == 1]
        self.assertGreater(len(mine), 60, "about one answer per picture")
        self.assertTrue(all(c.mode == AircraftCommand.MODE_SETPOINTS and c.decision_stamp.to_sec() >= 0.0
                            for c in mine))
        # Aircraft 0 is the person's: the pilot model is told to fly aircraft 1 only.
        self.assertEqual(rospy.get_param("/pilot_model/aircraft_ids"), [1])
        first = next(a for a in pictures[0].aircraft if a.id == 1)
        last = next(a for a in pictures[-1].aircraft if a.id == 1)
        # Spawned at 90 kt, it flies its own cruise speed (95-118 kt, as the generator's pilots).
        self.assertGreater(last.airspeed - first.airspeed, 2.0)
        self.assertTrue(all(c.airspeed > 90 * 0.5144 for c in mine[-10:]))


if __name__ == "__main__":
    rostest.rosrun("sorts", "fly_pilot_model", FlyWithPilotModel)
