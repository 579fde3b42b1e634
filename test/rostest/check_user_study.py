#!/usr/bin/env python3
"""rostest node: a user-study session (launched beside it by
user_study.launch with a pilot-model participant) records its three trials
as the protocol says and its second pilots fly as expected. ~study: the
study folder; ~participant; ~timeout: wall seconds to wait."""
import csv
import os
import time
import unittest

import rospy
import rostest

from sorts.study import protocol, records


class UserStudy(unittest.TestCase):
    def test_a_session_records_three_rated_trials(self):
        rospy.init_node("check_user_study")
        study = rospy.get_param("~study")
        participant = rospy.get_param("~participant")
        deadline = time.monotonic() + float(rospy.get_param("~timeout", 600.0))
        rows = []
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if os.path.isfile(records.trials_path(study)):
                rows = records.load(study, allow_empty=True)   # every row checked: ratings 1-5, known pilots
                if len(rows) >= 3:
                    break
            time.sleep(1.0)
        self.assertEqual(len(rows), 3, "three trials in %s" % records.trials_path(study))
        self.assertEqual({r["participant"] for r in rows}, {participant})
        self.assertEqual({r["session"] for r in rows}, {1})
        self.assertEqual([r["trial"] for r in rows], [1, 2, 3])
        seed = rows[0]["order_seed"]
        self.assertEqual([r["second_pilot"] for r in rows], protocol.trial_order(int(seed)),
                         "the trials follow the order drawn from the recorded seed")
        by_pilot = {r["second_pilot"]: r for r in rows}
        for kind in ("sorts", "human"):
            r = by_pilot[kind]
            self.assertEqual(r["outcome"], "success", r)
            self.assertEqual(r["ls_duration_s"], 0.0, r)
            self.assertGreaterEqual(r["closest_approach_m"], 500.0, r)
            self.assertEqual(r["participant_outcome"], "success", r)
            self.assertIsNotNone(r["reference_error_km"], r)
            self.assertLess(r["reference_error_km"], 1.0, r)
        for r in rows:
            self.assertEqual(r["rated_by"], "pilot_model")
            folder = os.path.join(study, "sessions", "%s_s1" % participant)
            stem = os.path.join(folder, "trial%d" % r["trial"])
            for suffix in (".png", ".lcm"):
                self.assertGreater(os.path.getsize(stem + suffix), 1000, stem + suffix)
            with open(stem + "_tracks.csv", newline="") as f:
                flown = {int(t["aircraft"]) for t in csv.DictReader(f)}
            self.assertEqual(flown, {0, protocol.SECOND_PILOT_IDS[r["second_pilot"]]})


if __name__ == "__main__":
    rostest.rosrun("sorts", "user_study", UserStudy)
