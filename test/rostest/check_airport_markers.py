#!/usr/bin/env python3
"""rostest node: the airport markers match the airport model loaded as rosparams."""
import math
import unittest

import rospy
import rostest
from visualization_msgs.msg import Marker, MarkerArray


class AirportMarkers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("check_airport_markers")
        cls.msg = rospy.wait_for_message("/airport_markers", MarkerArray, timeout=30.0)
        cls.params = rospy.get_param("/airport")

    def markers(self, ns):
        return [m for m in self.msg.markers if m.ns == ns]

    def test_runways_are_where_the_config_puts_them(self):
        strips = self.markers("runway")
        self.assertEqual(len(strips), len(self.params["runways"]))
        for strip, rwy in zip(strips, self.params["runways"]):
            self.assertEqual(strip.type, Marker.CUBE)
            self.assertEqual(strip.header.frame_id, "map")
            self.assertAlmostEqual(strip.scale.x, rwy["length_m"], places=6)
            heading = math.radians(rwy["landing_heading_deg"])
            mid_x = rwy["threshold_m"][0] + 0.5 * rwy["length_m"] * math.cos(heading)
            self.assertAlmostEqual(strip.pose.position.x, mid_x, places=6)
            self.assertAlmostEqual(strip.pose.position.z, self.params["field_elevation_m"], places=6)
        self.assertEqual(sorted(m.text for m in self.markers("runway_number")), ["08", "26"])

    def test_goal_regions_lie_on_each_final(self):
        goals = self.markers("goal")
        self.assertEqual(len(goals), 2)
        # 08's final is west of its threshold (x < 0), 26's east of x = 1470 m.
        self.assertLess(goals[0].pose.position.x, 0.0)
        self.assertGreater(goals[1].pose.position.x, 1470.0)
        for g in goals:
            self.assertAlmostEqual(g.pose.position.y, 0.0, places=6)

    def test_left_traffic_patterns(self):
        patterns = {m.id: m for m in self.markers("pattern")}
        # Downwind of 08 lies north (+y), of 26 south (-y), at pattern altitude.
        pattern_z = self.params["field_elevation_m"] + self.params["pattern_altitude_agl_m"]
        downwind_08, downwind_26 = patterns[0].points[1], patterns[1].points[1]
        self.assertGreater(downwind_08.y, 500.0)
        self.assertLess(downwind_26.y, -500.0)
        self.assertAlmostEqual(downwind_08.z, pattern_z, places=6)

    def test_spawn_ring_and_boundary_radii(self):
        center = self.params["reference_point_m"]
        for ns, radius in (("spawn_ring", self.params["spawn_ring_radius_m"]),
                           ("boundary", self.params["boundary_radius_m"])):
            (ring,) = self.markers(ns)
            for p in ring.points:
                self.assertAlmostEqual(math.hypot(p.x - center[0], p.y - center[1]), radius, places=3)
        self.assertEqual(len(self.markers("entry_direction")), 8)


if __name__ == "__main__":
    rostest.rosrun("sorts", "airport_markers_check", AirportMarkers)
