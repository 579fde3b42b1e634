#!/usr/bin/env python3
"""rostest node: a headless rviz screenshot of the pilot's view shows the
person's aircraft (magenta, the human role) in the middle of the 3D view,
seen from behind, the green HUD text above it, and green range rings around
it (pixels of their colours where the follower camera puts them)."""
import os
import unittest

import numpy as np
import rospy
import rostest
from visualization_msgs.msg import MarkerArray

from sorts.paths import share_dir
from sorts.viz import screenshot

from pixels import read_rgb, view_box

OUT = os.path.join(os.environ.get("ROS_HOME", os.path.expanduser("~/.ros")), "sorts_pilot_view_test.png")


class PilotViewScreenshot(unittest.TestCase):
    def test_aircraft_hud_and_rings_where_the_camera_puts_them(self):
        rospy.init_node("check_pilot_view_screenshot")
        rospy.wait_for_message("/pilot_view_markers", MarkerArray, timeout=30.0)
        rospy.wait_for_message("/traffic_markers", MarkerArray, timeout=30.0)
        screenshot.capture(OUT, config=os.path.join(share_dir(), "rviz", "pilot.rviz"), settle=6.0)
        img = read_rgb(OUT)
        box = view_box(img)  # pilot.rviz keeps sorts.rviz's background, 20; 24; 32
        self.assertIsNotNone(box, "no 3D view found in %s" % OUT)
        x0, x1, y0, y1 = box
        view = np.zeros(img.shape[:2], dtype=bool)
        view[y0:y1 + 1, x0:x1 + 1] = True
        r, g, b = img[..., 0], img[..., 1], img[..., 2]
        width = x1 - x0

        magenta = view & (r > 120) & (b > 120) & (g < 0.6 * r) & (g < 0.6 * b)
        self.assertGreater(magenta.sum(), 50, "no aircraft pixels in %s" % OUT)
        ys, xs = np.nonzero(magenta)
        ac_x, ac_y = np.median(xs), np.median(ys)
        self.assertAlmostEqual(ac_x, 0.5 * (x0 + x1), delta=0.15 * width)  # behind it: in the middle

        # HUD green (0.3, 1.0, 0.3): the text, and the fainter range rings.
        green = view & (g > 120) & (g > r + 60) & (g > b + 60)
        self.assertGreater(green.sum(), 200, "no HUD or range-ring pixels in %s" % OUT)
        bright = view & (g > 200) & (r < 140) & (b < 140)
        gy, gx = np.nonzero(bright)
        self.assertGreater(len(gx), 50, "no HUD text pixels in %s" % OUT)
        near = np.abs(gx - ac_x) < 0.2 * width
        self.assertGreater(near.sum(), 30, "no HUD text over the aircraft in %s" % OUT)
        self.assertLess(np.median(gy[near]), ac_y, "the HUD is not above the aircraft in %s" % OUT)


if __name__ == "__main__":
    rostest.rosrun("sorts", "pilot_view_screenshot", PilotViewScreenshot)
