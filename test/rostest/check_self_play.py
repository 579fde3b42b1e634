#!/usr/bin/env python3
"""rostest node: a self-play run (launched beside it by self_play.launch)
finishes its episodes and writes results whose outcomes are as expected.
~out: the run's folder; ~episodes; ~expect: "landed" (every aircraft lands
and separation is kept), "sequenced" (landed, and one after the other on
the shared runway: each lands no sooner than the airport's runway
occupancy time after the one before, with no runway conflict) or "decided"
(every aircraft has an outcome);
~min_closest_m: with "decided", no aircraft came closer than this to another
(0: not checked); ~humans: pilot-model aircraft per episode (ids after the
autonomous ones; with "landed" or "sequenced" they must land too, keep
separation and have their disturbance against flying alone in humans.csv,
and "sequenced" orders all landings); ~runway: the runway every aircraft's
row must name (the runway in use); ~departures: how many aircraft of each
episode depart (their rows say task departure; "landed" means they left
through their exit sector, after a take-off roll that began only when the
runway was clear); ~dynamics: the flight dynamics config.json must record
("": not checked), with ~runway_margin_s the planners' margin and
~terrain_threshold_height_m their final approach floor over the threshold
that it records;
~decision_order: "by_id": config.json records it, and in each episode's
LCM log aircraft 0 never waited for anyone while every other aircraft
decided each picture with the moves of exactly the lower ids that decided
it within 3 km, and some with all of them; "independent": config.json
records it and no decision waited for anyone; "": not checked;
~timeout: wall seconds to wait."""
import csv
import json
import math
import os
import time
import unittest

import rospy
import rostest

from sorts.viz import event_log


class SelfPlay(unittest.TestCase):
    def test_run_finishes_with_the_expected_outcomes(self):
        rospy.init_node("check_self_play")
        out = rospy.get_param("~out")
        episodes = int(rospy.get_param("~episodes", 1))
        expect = rospy.get_param("~expect", "decided")
        min_closest = float(rospy.get_param("~min_closest_m", 0.0))
        agents = int(rospy.get_param("~agents"))
        runway = str(rospy.get_param("~runway", ""))   # every aircraft lands on this runway ("" : not checked)
        humans = int(rospy.get_param("~humans", 0))
        departures = int(rospy.get_param("~departures", 0))
        deadline = time.monotonic() + float(rospy.get_param("~timeout", 600.0))
        metrics_path = os.path.join(out, "metrics.json")
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if os.path.isfile(metrics_path):
                with open(metrics_path) as f:
                    if json.load(f).get("episodes", 0) >= episodes:
                        break
            time.sleep(1.0)
        self.assertTrue(os.path.isfile(metrics_path), "no metrics.json in %s" % out)
        dynamics = str(rospy.get_param("~dynamics", ""))
        if dynamics:
            with open(os.path.join(out, "config.json")) as f:
                config = json.load(f)
            self.assertEqual(config["dynamics"], dynamics)
            self.assertEqual(config["runway_margin_s"], float(rospy.get_param("~runway_margin_s", 0.0)))
            self.assertEqual(config["terrain_threshold_height_m"],
                             float(rospy.get_param("~terrain_threshold_height_m", 0.0)))
        with open(os.path.join(out, "episodes.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), episodes * agents, "every aircraft of every episode has a row")
        self.assertEqual(sorted({r["aircraft"] for r in rows}), [str(i) for i in range(agents)])
        for r in rows:
            self.assertIn(r["outcome"], ("success", "loss_of_separation", "runway_conflict", "timeout", "off_track",
                                         "wrong_exit"))
            if r["task"] == "departure" and expect in ("landed", "sequenced"):
                self.assertIn("left towards %s" % r["exit"], r["detail"], r)
            if runway:
                self.assertEqual(r["runway"], runway, r)
            if expect in ("landed", "sequenced"):
                self.assertEqual(r["outcome"], "success", r)
                self.assertTrue(r["closest_approach_m"] == "" or float(r["closest_approach_m"]) >= 500.0, r)
            elif min_closest > 0.0:
                self.assertTrue(r["closest_approach_m"] == "" or float(r["closest_approach_m"]) >= min_closest, r)
        for e in range(episodes):
            self.assertEqual(sum(r["task"] == "departure" for r in rows if int(r["episode"]) == e), departures,
                             "episode %d: %d departures" % (e, departures))
        pilots = []
        if humans:
            with open(os.path.join(out, "humans.csv"), newline="") as f:
                pilots = list(csv.DictReader(f))
            self.assertEqual(len(pilots), episodes * humans, "every pilot-model aircraft has a row")
            self.assertEqual(sorted({r["aircraft"] for r in pilots}), [str(i) for i in range(agents, agents + humans)])
            for r in pilots:
                if expect in ("landed", "sequenced"):
                    self.assertEqual(r["outcome"], "success", r)
                    self.assertGreaterEqual(float(r["closest_approach_m"]), 500.0, r)
                    self.assertEqual(r["alone_outcome"], "success", r)
                    self.assertTrue(math.isfinite(float(r["delay_s"])), r)   # landed both times: a delay
                    self.assertGreaterEqual(int(r["go_arounds_caused"]), 0, r)
            with open(os.path.join(out, "metrics.json")) as f:
                self.assertEqual(json.load(f)["pilots"]["aircraft"], episodes * humans)
        if expect == "sequenced":
            occupancy = float(rospy.get_param("/airport/runway_use/occupancy_s"))
            for e in range(episodes):
                landings = sorted(float(r["time_s"]) for r in rows + pilots
                                  if int(r["episode"]) == e and r.get("task", "arrival") == "arrival")
                gaps = [b - a for a, b in zip(landings, landings[1:])]
                self.assertTrue(all(g >= occupancy for g in gaps),
                                "episode %d: landings at %s s, closer than the %.0f s the runway stays occupied"
                                % (e, landings, occupancy))
        if rospy.get_param("~decision_order", "") == "independent":
            with open(os.path.join(out, "config.json")) as f:
                self.assertEqual(json.load(f)["decision_order"], "independent")
            for e in range(episodes):
                decisions = event_log.read(os.path.join(out, "episodes", "ep_%04d.lcm" % e))["PLANNER_DECISION"]
                self.assertTrue(decisions)
                waited = [(d.aircraft_id, d.utime) for d in decisions if d.num_announced or d.announce_wait_ms > 0]
                self.assertEqual(waited, [], "decision_order: independent, yet these decisions waited")
        if rospy.get_param("~decision_order", "") == "by_id":
            with open(os.path.join(out, "config.json")) as f:
                self.assertEqual(json.load(f)["decision_order"], "by_id")
            for e in range(episodes):
                log = event_log.read(os.path.join(out, "episodes", "ep_%04d.lcm" % e))
                decisions = log["PLANNER_DECISION"]
                decided = {(d.aircraft_id, d.utime) for d in decisions}
                where = {p.utime: {a.id: a.position for a in p.aircraft} for p in log["TRAFFIC"]}
                for i in range(agents):
                    own = [d for d in decisions if d.aircraft_id == i]
                    announced = [d for d in own if d.num_announced > 0]
                    for d in announced:
                        self.assertTrue(all(j < i and (j, d.utime) in decided for j in d.announced_by), d.announced_by)
                    for d in own:
                        # Every lower id that decided the same picture within 3 km
                        # (decision_order_range_m) was waited for, in time.
                        me = where[d.utime][i]
                        near = [j for j in range(i) if (j, d.utime) in decided
                                and math.hypot(where[d.utime][j][0] - me[0], where[d.utime][j][1] - me[1]) <= 3000.0]
                        self.assertEqual(sorted(d.announced_by), near, "aircraft %d at %.0f s" % (i, d.utime * 1e-6))
                    if i == 0:
                        self.assertEqual(announced, [], "aircraft 0 decides first: it waits for nobody")
                    else:
                        self.assertTrue(any(sorted(d.announced_by) == list(range(i)) for d in announced),
                                        "episode %d: aircraft %d never decided with the lower ids' moves" % (e, i))
        for e in range(episodes):
            for suffix in ("_tracks.csv", ".lcm", ".png"):
                self.assertTrue(os.path.isfile(os.path.join(out, "episodes", "ep_%04d%s" % (e, suffix))))


if __name__ == "__main__":
    rostest.rosrun("sorts", "self_play", SelfPlay)
