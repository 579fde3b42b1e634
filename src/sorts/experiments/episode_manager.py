"""The episode manager node: runs self-play episodes in the flight simulator.

For each episode it builds the scenario (random from the seed and the
episode index, or a scenario YAML), tells each planner its goal (rosparams
<planner_ns>/runway and <planner_ns>/entry, with planner_ns =
~planner_namespace % aircraft id, default /planner_<id>/sorts_planner, which
the planner node re-reads at every decision), resets the simulator with the scenario's
wind and time held at 0, spawns the aircraft, releases the clock, judges every
traffic picture, hands aircraft that landed to the simulator's roll-out
(/flight_sim/land: they stay traffic on the runway until they turn off),
removes aircraft that failed and confirms the
picture on /flight_sim/judged (in lockstep with ~wait_for_judge the simulator
waits for that, so removals take effect at a defined picture), freezes the
simulator again once all are decided, and writes the episode's rows,
tracks (CSV), LCM log and PNG, and updates metrics.json. With ~humans K
(self_play humans:=K) each episode also has K human aircraft flown by the
pilot_model node (their runway, profile and seed set under
~pilot_namespace/aircraft_<id> before the release); after the episode each
is flown again alone (sorts.experiments.disturbance) and its row, with the
delay, extra distance and go-arounds the others caused, goes to humans.csv.
A progress line per episode goes to the console. Re-running with the same arguments and out
folder continues where a run stopped.
"""

import collections
import os
import queue
import time

import numpy as np
import rospy
from geometry_msgs.msg import Point
from std_msgs.msg import Time
from std_srvs.srv import Trigger

from sorts.maps import airport as airport_model
from sorts.experiments import episode, results
from sorts.viz import event_log
from sorts.maps import reference_paths
from sorts.msg import AircraftCommand, Event, PlannerDecision, Traffic
from sorts.paths import config_path
from sorts.pilot import profiles
from sorts.srv import LandAircraft, RemoveAircraft, ResetSimulation, SpawnAircraft


class EpisodeManager:
    def __init__(self):
        p = rospy.get_param
        self.agents = int(p("~agents", 2))
        self.humans = int(p("~humans", 0))
        self.human_profile = str(p("~human_profile", profiles.DEFAULT_PROFILE))
        self.pilot_ns = str(p("~pilot_namespace", "/pilot_model"))
        if not 0 <= self.humans <= 8:
            raise ValueError("~humans must be 0-8, not %d" % self.humans)
        self.profiles = profiles.load(str(p("~profiles_file", "") or profiles.default_path()))
        if self.human_profile not in self.profiles:
            raise ValueError("unknown ~human_profile %r (known: %s)" % (self.human_profile, sorted(self.profiles)))
        self.planner = str(p("~planner", "sorts"))
        self.episodes = int(p("~episodes", 10))
        self.first_episode = int(p("~first_episode", 0))  # a shard runs [first, first + episodes)
        self.seed = int(p("~seed", 1))
        self.scenario_file = str(p("~scenario", ""))
        self.runway = str(p("~runway", "26"))
        self.compass = bool(p("~compass", False))
        self.separation = float(p("~separation_m", 500.0))
        self.max_episode = float(p("~max_episode_s", 1200.0))
        self.wall_limit = float(p("~max_episode_wall_s", 1800.0))
        self.planner_ns = str(p("~planner_namespace", "/planner_%d/sorts_planner"))
        # What the first planner searches with, read from its own parameters
        # (roslaunch sets them before any node starts), so that a resume with
        # another budget or margin is refused rather than mixed in.
        search = p(self.planner_ns % 0 + "/config/planner", {})
        self.budget = int(search.get("max_iterations", 0))
        self.separation_margin = float(search.get("separation_horizontal_m", self.separation)) - self.separation
        # roslaunch starts nodes in $ROS_HOME; a relative out:= means the
        # folder roslaunch was started from, which its PWD still names.
        out = os.path.expanduser(str(p("~out", "out/self_play")))
        self.out = out if os.path.isabs(out) else os.path.join(os.environ.get("PWD", os.getcwd()), out)
        self.airport = airport_model.from_rosparam(p("~airport_namespace", "/airport"))
        self.paths = reference_paths.load(str(p("~reference_paths", "") or config_path("reference_paths.csv")),
                                          self.airport)
        config = {"agents": self.agents, "planner": self.planner, "episodes": self.episodes,
                  "first_episode": self.first_episode, "seed": self.seed,
                  "scenario": self.scenario_file, "runway": self.runway, "compass": self.compass,
                  "separation_m": self.separation, "max_episode_s": self.max_episode,
                  "budget": self.budget, "separation_margin_m": self.separation_margin,
                  "humans": self.humans, "human_profile": self.human_profile}
        self.store = results.ResultStore(self.out, config)

        self.pictures = queue.Queue()
        self.latencies = collections.defaultdict(list)
        self.fallbacks = {}
        self.log = None
        self.go_arounds = collections.Counter()      # human aircraft id -> go-arounds this episode
        rospy.Subscriber("/traffic", Traffic, self.pictures.put, queue_size=1000)
        rospy.Subscriber("/sorts/events", Event, self.on_event, queue_size=1000)
        rospy.Subscriber("/planner_decision", PlannerDecision, self.on_decision, queue_size=100)
        rospy.Subscriber("/aircraft_command", AircraftCommand, self.on_command, queue_size=100)
        self.events = rospy.Publisher("/sorts/events", Event, queue_size=100)
        self.judged = rospy.Publisher("/flight_sim/judged", Time, queue_size=1000)
        for name in ("/flight_sim/reset", "/flight_sim/spawn", "/flight_sim/remove", "/flight_sim/land",
                     "/flight_sim/release"):
            rospy.wait_for_service(name, timeout=60.0)
        # Episodes must not start before the planners and their intent model
        # are up, or the first decisions would differ from run to run.
        if bool(p("~wait_for_intent", False)):
            rospy.wait_for_service("/intent/query", timeout=120.0)
        self.wait_for_planners(int(p("~wait_for_planners", self.agents)))
        self.reset = rospy.ServiceProxy("/flight_sim/reset", ResetSimulation)
        self.spawn = rospy.ServiceProxy("/flight_sim/spawn", SpawnAircraft)
        self.remove = rospy.ServiceProxy("/flight_sim/remove", RemoveAircraft)
        self.land = rospy.ServiceProxy("/flight_sim/land", LandAircraft)
        self.release = rospy.ServiceProxy("/flight_sim/release", Trigger)

    @staticmethod
    def wait_for_planners(count, timeout=120.0):
        """Until `count` nodes publish /aircraft_command and listen to /traffic."""
        import rosgraph

        master = rosgraph.Master(rospy.get_name())
        deadline = time.monotonic() + timeout
        while count > 0 and not rospy.is_shutdown():
            pubs, subs, _ = master.getSystemState()
            commanders = set(next((n for t, n in pubs if t == "/aircraft_command"), []))
            listeners = set(next((n for t, n in subs if t == "/traffic"), []))
            if len(commanders & listeners) >= count:
                return
            if time.monotonic() > deadline:
                raise RuntimeError("only %d of %d planners are up after %.0f s" % (
                    len(commanders & listeners), count, timeout))
            time.sleep(0.2)

    # ---- telemetry ---------------------------------------------------------------------
    def on_decision(self, msg):
        self.latencies[msg.aircraft_id].append(msg.latency_ms)
        self.fallbacks[msg.aircraft_id] = msg.intent_fallbacks
        if self.log is not None:
            self.log.write("PLANNER_DECISION", event_log.decision_to_lcm(msg))

    def on_event(self, msg):
        if msg.kind == "go_around":
            self.go_arounds[msg.aircraft_id] += 1

    def on_command(self, msg):
        if self.log is not None:
            stamp = msg.header.stamp if msg.header.stamp.to_sec() > 0 else msg.decision_stamp
            self.log.write("COMMAND", event_log.command_to_lcm(msg, event_log.utime(stamp)))

    def event(self, t, kind, ident, text):
        msg = Event(kind=kind, aircraft_id=ident, text=text)
        msg.header.stamp = rospy.Time.from_sec(max(t, 0.0))
        self.events.publish(msg)
        if self.log is not None:
            self.log.event(int(max(t, 0.0) * 1e6), kind, ident, text)

    # ---- one episode -------------------------------------------------------------------
    def scenario(self, index):
        if self.scenario_file:
            return episode.load_scenario(self.scenario_file)
        return episode.random_scenario(self.airport, self.agents, episode.episode_seed(self.seed, index),
                                       runway=self.runway, compass=self.compass, humans=self.humans)

    def reference(self, spec):
        path = reference_paths.lookup(self.paths, self.airport, "arrival", spec.runway, spec.entry)
        return None if path is None else np.asarray(path.points).T

    def run_episode(self, index):
        sc = self.scenario(index)
        for spec in sc.autonomous():
            ns = self.planner_ns % spec.id
            rospy.set_param(ns + "/runway", spec.runway)
            rospy.set_param(ns + "/entry", spec.entry)
        for spec in sc.humans():
            rospy.set_param("%s/aircraft_%d" % (self.pilot_ns, spec.id), {
                "runway": spec.runway, "profile": self.human_profile, "seed": self.pilot_seed(spec, index)})
        self.go_arounds.clear()
        self.latencies.clear()
        self.fallbacks.clear()
        reply = self.reset(wind=list(sc.wind), gust_std=0.0, seed=episode.episode_seed(self.seed, index), hold=True)
        if not reply.ok:
            raise RuntimeError("simulator reset refused: %s" % reply.message)
        while not self.pictures.empty():  # pictures of the previous episode
            self.pictures.get_nowait()
        self.log = event_log.EventLogWriter(self.store.episode_path(index, ".lcm"))
        for spec in sc.aircraft:
            reply = self.spawn(id=spec.id, role=spec.role, position=Point(*spec.position), heading=spec.heading,
                               airspeed=spec.airspeed, script_file=spec.script_file,
                               script_aircraft_id=spec.script_aircraft_id, script_time_offset=0.0)
            if not reply.ok:
                raise RuntimeError("cannot spawn aircraft %d: %s" % (spec.id, reply.message))
            self.event(0.0, "spawn", spec.id, "%s -> runway %s via %s" % (
                {0: "autonomous", 1: "scripted", 2: "human"}[spec.role], spec.runway, spec.entry))
        reply = self.release()  # every aircraft starts at t = 0, whatever the spawns took
        if not reply.success:
            raise RuntimeError("simulator release refused: %s" % reply.message)

        judge = episode.EpisodeJudge(self.airport, sc, self.separation, self.max_episode)
        wall_start = time.monotonic()
        last_t = 0.0
        started = False  # the released episode's first picture (t = 0) seen
        while not judge.done() and not rospy.is_shutdown():
            if time.monotonic() - wall_start > self.wall_limit:
                rospy.logwarn("episode %d: wall-clock limit %.0f s reached", index, self.wall_limit)
                break
            try:
                pic = self.pictures.get(timeout=1.0)
            except queue.Empty:
                continue
            t = pic.header.stamp.to_sec()
            # Anything before the released t = 0 picture is from before the reset
            # (afterwards the simulator publishes nothing of another episode).
            if not started and t > 1e-6:
                continue
            started = True
            last_t = t
            self.log.write("TRAFFIC", event_log.traffic_to_lcm(pic))
            states = [{"id": a.id, "position": (a.position.x, a.position.y, a.position.z), "heading": a.heading,
                       "velocity": (a.velocity.x, a.velocity.y), "vertical_rate": a.vertical_rate,
                       "on_runway": a.on_runway} for a in pic.aircraft]
            for ident, outcome, detail in judge.update(t, states, pic.decision):
                self.event(t, outcome, ident, detail)
                self.leave(ident, outcome, sc)
            if not judge.done():
                self.judged.publish(Time(data=pic.header.stamp))
        # Freeze the simulator while the results are written (the next episode resets it anyway).
        try:
            if not rospy.is_shutdown():
                self.reset(wind=[], gust_std=0.0, seed=0, hold=True)
        except (rospy.ServiceException, rospy.ROSInterruptException) as e:
            rospy.logwarn("episode %d: could not hold the simulator after the episode: %s", index, e)
        if rospy.is_shutdown():
            self.log.close()
            self.log = None
            return None  # interrupted: this episode is run again on resume
        rows = judge.rows({s.id: self.reference(s) for s in sc.autonomous()}, dict(self.latencies),
                          dict(self.fallbacks))
        for r in rows:
            r.update(episode=index, seed=episode.episode_seed(self.seed, index), scenario=sc.name,
                     planner=self.planner, agents=len(sc.autonomous()))
        self.event(last_t, "episode_end", -1, ", ".join("%d %s" % (r["aircraft"], r["outcome"]) for r in rows))
        self.log.close()
        self.log = None
        results.write_tracks_csv(self.store.episode_path(index, "_tracks.csv"), index, judge.tracks,
                                 {a.id: a.role for a in sc.aircraft})
        self.plot(index, sc, judge)
        humans = self.human_rows(index, sc, judge)
        for r in humans:
            r.update(episode=index, seed=episode.episode_seed(self.seed, index), scenario=sc.name,
                     planner=self.planner, agents=len(sc.autonomous()))
        return rows, humans, last_t, time.monotonic() - wall_start

    def pilot_seed(self, spec, index):
        """Which pilot flies a human aircraft: a random scenario's are new
        pilots each episode (the episode's seed); a scenario file's are the
        scenario's (`pilot_seed`, else one per run seed), so that a scenario
        flies the same in every episode."""
        if spec.pilot_seed is not None:
            return spec.pilot_seed
        return episode.episode_seed(self.seed, 0 if self.scenario_file else index)

    def human_rows(self, index, sc, judge):
        """The pilot-model aircraft's rows: how each fared, and how it would
        have flown alone (the same pilot, spawn and wind)."""
        from sorts.experiments import disturbance

        out = []
        for row in judge.human_rows():
            spec = judge.specs[row["aircraft"]]
            alone = disturbance.fly_alone(self.airport, spec, self.profiles[self.human_profile],
                                          self.pilot_seed(spec, index), sc.wind, max_time=self.max_episode)
            r = disturbance.disturbance(row, alone, self.go_arounds[spec.id])
            r.update(profile=self.human_profile, route=alone.route_type)
            out.append(r)
        return out

    def leave(self, ident, outcome, sc):
        """A landed aircraft rolls out (it stays traffic on the runway); any
        other decided aircraft leaves the simulator."""
        if outcome == "success":
            runway = next(a.runway for a in sc.aircraft if a.id == ident)
            reply = self.land(id=ident, runway=runway)
            if reply.ok:
                return
            rospy.logwarn("episode manager: aircraft %d cannot roll out (%s); removing it", ident, reply.message)
        self.remove(id=ident)

    def plot(self, index, sc, judge):
        from sorts.viz import plots

        roles = {a.id: a.role for a in sc.aircraft}
        tracks = {}
        for i, samples in judge.tracks.items():
            if samples:
                arr = np.array(samples)
                tracks[i] = (arr[:, 0], arr[:, 1:4], roles.get(i, 0))
        events = [(t, outcome, i) for i, (outcome, t, _) in judge.outcome.items()]
        title = "episode %d (%s, %d aircraft): %s" % (index, self.planner, len(sc.autonomous()), ", ".join(
            "%d %s" % (i, o[0]) for i, o in sorted(judge.outcome.items())))
        try:
            plots.plot_tracks(self.airport, tracks, self.store.episode_path(index, ".png"), title, events)
        except (ValueError, OSError) as e:
            rospy.logwarn("episode %d: no plot: %s", index, e)

    # ---- the run -----------------------------------------------------------------------
    def run(self):
        done = set(self.store.done_episodes())
        if done:
            rospy.loginfo("episode_manager: %s holds %d finished episodes; continuing", self.out, len(done))
        last = self.first_episode + self.episodes
        for index in range(self.first_episode, last):
            if index in done:
                continue
            outcome = self.run_episode(index)
            if outcome is None:
                break
            rows, humans, sim_t, wall = outcome
            self.store.add_episode(rows, humans)
            m = self.store.metrics()
            pilots = "" if not humans else " | pilots: %s" % ", ".join(
                "%d %s%s" % (r["aircraft"], r["outcome"], "" if r["delay_s"] is None else " %+.0f s" % r["delay_s"])
                for r in humans)
            print("[episode %d/%d] %s: %s%s | %.0f s sim in %.1f s wall | so far: success %.1f%%, LoS %.1f%% "
                  "(%d aircraft)" % (index + 1, last, self.planner,
                                     ", ".join("%d %s" % (r["aircraft"], r["outcome"]) for r in rows), pilots, sim_t,
                                     wall, 100 * m["success_rate"]["value"], 100 * m["los_rate"]["value"],
                                     m["aircraft"]),
                  flush=True)
        if set(range(self.first_episode, last)) <= set(self.store.done_episodes()):
            m = self.store.metrics()
            print("episode_manager: %d episodes -> %s/metrics.json (success %.1f%% [%.1f, %.1f])" % (
                m["episodes"], self.out, 100 * m["success_rate"]["value"], 100 * m["success_rate"]["ci95"][0],
                100 * m["success_rate"]["ci95"][1]), flush=True)


def main():
    rospy.init_node("episode_manager")
    try:
        manager = EpisodeManager()
        manager.run()
    except (ValueError, RuntimeError, OSError, rospy.ROSException) as e:
        rospy.logfatal("episode_manager: %s", e)
        raise SystemExit(1)
    rospy.signal_shutdown("episodes finished")
