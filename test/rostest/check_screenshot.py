#!/usr/bin/env python3
"""rostest node: a headless rviz screenshot contains the runway goal regions
and the aircraft marker, at the places the airport model and the traffic
picture put them (pixels of their colours, not just a file)."""
import os
import unittest

import numpy as np
import rospy
import rostest
from visualization_msgs.msg import MarkerArray

from sorts.msg import Traffic
from sorts.viz import screenshot

from pixels import read_rgb, view_box

OUT = os.path.join(os.environ.get("ROS_HOME", os.path.expanduser("~/.ros")), "sorts_screenshot_test.png")


def blobs_x(mask):
    """Centroids (x, y) of the left and right halves of a mask's pixels."""
    ys, xs = np.nonzero(mask)
    mid = np.median(xs)
    return [(xs[sel].mean(), ys[sel].mean()) for sel in (xs < mid, xs >= mid)]


class Screenshot(unittest.TestCase):
    def test_runway_and_aircraft_are_drawn_where_they_are(self):
        rospy.init_node("check_screenshot")
        rospy.wait_for_message("/traffic_markers", MarkerArray, timeout=30.0)
        screenshot.capture(OUT, settle=6.0)
        traffic = rospy.wait_for_message("/traffic", Traffic, timeout=10.0)
        self.assertTrue(os.path.getsize(OUT) > 10000)
        img = read_rgb(OUT)
        # The 3D view: the bounding box of rviz's background colour (sorts.rviz: 20; 24; 32),
        # so the panels and their icons around it do not count.
        box = view_box(img)
        self.assertIsNotNone(box, "no 3D view found in %s" % OUT)
        x0, x1, y0, y1 = box
        view = np.zeros(img.shape[:2], dtype=bool)
        view[y0:y1 + 1, x0:x1 + 1] = True
        r, g, b = img[..., 0], img[..., 1], img[..., 2]

        # Goal regions: translucent green boxes on short final of 08 (x = -650 m)
        # and of 26 (x = 2120 m), both on the runway centreline (y = 0).
        green = view & (g > 80) & (g > r + 45) & (g > b + 35)
        self.assertGreater(green.sum(), 100, "no goal-region pixels in %s" % OUT)
        (x08, y08), (x26, y26) = blobs_x(green)
        self.assertAlmostEqual(y08, y26, delta=3.0)            # the runway is horizontal (x to the right)
        px_per_m = (x26 - x08) / (2120.0 - (-650.0))
        self.assertGreater(px_per_m, 0.01)

        # The scripted aircraft (orange) relative to the 08 goal region.
        # Orange, including its anti-aliased and translucent (ring) shades.
        orange = view & (r > 70) & (r > 1.3 * g) & (g > 1.4 * b)
        self.assertGreater(orange.sum(), 20, "no aircraft pixels in %s" % OUT)
        ys, xs = np.nonzero(orange)
        ac = [a for a in traffic.aircraft if a.id == 3][0]
        expect_x = x08 + (ac.position.x - (-650.0)) * px_per_m
        expect_y = y08 - ac.position.y * px_per_m               # north is up
        self.assertAlmostEqual(xs.mean(), expect_x, delta=15.0)
        self.assertAlmostEqual(ys.mean(), expect_y, delta=15.0)


if __name__ == "__main__":
    rostest.rosrun("sorts", "screenshot", Screenshot)
