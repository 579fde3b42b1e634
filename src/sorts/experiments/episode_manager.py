"""The episode manager node: runs self-play episodes in the flight simulator.

For each episode it builds the scenario (random from the seed and the
episode index, or a scenario YAML), tells each planner its goal (rosparams
<planner_ns>/runway, <planner_ns>/entry, <planner_ns>/task (arrival |
departure) and <planner_ns>/exit (a departure's exit direction), with planner_ns =
~planner_namespace % aircraft id, default /planner_<id>/sorts_planner, which
the planner node re-reads at every decision), flies it in the simulator
(``sim_episode.SimulatorClient``: reset, spawn, release, judge every
picture, roll out the landed, remove the failed; flown again from its start
should the simulator restart during it, noted in interrupted.csv), and
writes the episode's rows,
tracks (CSV), LCM log and PNG, and updates metrics.json. With ~humans K
(self_play humans:=K) each episode also has K human aircraft flown by the
pilot_model node (their runway, profile and seed set under
~pilot_namespace/aircraft_<id> before the release); after the episode each
is flown again alone (sorts.experiments.disturbance) and its row, with the
delay, extra distance and go-arounds the others caused, goes to humans.csv.
A progress line per episode goes to the console. Re-running with the same arguments and out
folder continues where a run stopped.
"""

import math
import os

import numpy as np
import rospy

from sorts.maps import airport as airport_model
from sorts.experiments import episode, results, sim_episode
from sorts.maps import reference_paths, wind
from sorts.paths import config_path
from sorts.pilot import profiles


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
        self.scenario_file = self.from_launch_dir(str(p("~scenario", "")))
        self.runway = str(p("~runway", "26"))   # the calm-wind runway of random scenarios
        self.wind, self.gust_std, self.random_wind = self.wind_args(p)
        # Share of the autonomous aircraft that depart (self_play departures:=F).
        try:
            self.departures = float(p("~departures", 0.0))
        except (TypeError, ValueError):
            raise ValueError("~departures must be a number in [0, 1]") from None
        if not (math.isfinite(self.departures) and 0.0 <= self.departures <= 1.0):
            raise ValueError("~departures is the share of aircraft that depart, in [0, 1], not %r" % self.departures)
        if self.scenario_file and self.departures:
            raise ValueError("scenario %s says which aircraft depart (task: departure); departures:= is for random "
                             "scenarios" % self.scenario_file)
        # Planners see the others through the ADS-B layer (self_play adsb:=true); its noise is part of the run.
        self.adsb = None
        if bool(p("~adsb", False)):
            from sorts.traffic import adsb_layer
            self.adsb = adsb_layer.load_config(str(p("~adsb_config", "")) or None)
        self.adsb_ns = str(p("~adsb_namespace", "/adsb_layer"))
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
        self.out = self.from_launch_dir(str(p("~out", "out/self_play")))
        self.airport = airport_model.from_rosparam(p("~airport_namespace", "/airport"))
        self.paths = reference_paths.load(str(p("~reference_paths", "") or config_path("reference_paths.csv")),
                                          self.airport)
        config = {"agents": self.agents, "planner": self.planner, "episodes": self.episodes,
                  "first_episode": self.first_episode, "seed": self.seed,
                  "scenario": self.scenario_file, "runway": self.runway, "compass": self.compass,
                  "separation_m": self.separation, "max_episode_s": self.max_episode,
                  "budget": self.budget, "separation_margin_m": self.separation_margin,
                  "runway_margin_s": float(search.get("runway_margin_s", 0.0)),
                  "humans": self.humans, "human_profile": self.human_profile,
                  # The simulator's, as roslaunch set it before any node started.
                  "decision_period_s": float(p("/flight_sim/decision_period", 10.0)),
                  # Which constants file the planners read ("" for the package's own).
                  "planner_config": self.planner_config_name(str(p("~planner_config", ""))),
                  "wind_kt": self.wind_kt, "wind_from_deg": self.wind_from_deg, "gust_kt": self.gust_kt,
                  "random_wind": self.random_wind.as_dict() if self.random_wind else False,
                  "adsb": self.adsb.as_dict() if self.adsb else False, "departures": self.departures,
                  # Which flight dynamics flew the episodes (flight_sim.launch dynamics:=).
                  "dynamics": str(p("/flight_sim/dynamics", "point_mass")),
                  # The planners' terrain floor (#18; a folder from before it was planned without).
                  "terrain_clearance_m": float(search.get("terrain_clearance_m", 60.0)),
                  "terrain_threshold_height_m": float(search.get("terrain_threshold_height_m", 0.0)),
                  # Their pattern speed near the field (0: off; folders from before it: off).
                  "pattern_max_airspeed_kt": float(search.get("pattern_max_airspeed_kt", 0.0)),
                  "pattern_speed_radius_m": float(search.get("pattern_speed_radius_m", 3000.0)),
                  # And where they may cross the field (0: anywhere).
                  "field_crossing_above_pattern_m": float(search.get("field_crossing_above_pattern_m", 0.0)),
                  # How a cornered aircraft escapes, and how much it counts on others giving way (#14).
                  "cornered_escape": str(search.get("cornered_escape", "straight_on")),
                  "yield_risk_weight": float(search.get("yield_risk_weight", 0.0)),
                  # Whether a lower id decides first and announces its move (#14; by_id by default).
                  "decision_order": str(search.get("decision_order", "by_id")),
                  # What the tree takes the ego's first move to be (#14; whole by default).
                  "root_move": str(search.get("root_move", "whole"))}
        if config["dynamics"] not in ("point_mass", "jsbsim"):
            # The simulator refuses it too, but it respawns: say so here and stop.
            raise ValueError("dynamics:=%s is not point_mass or jsbsim" % config["dynamics"])
        self.store = results.ResultStore(self.out, config)

        self.sim = sim_episode.SimulatorClient(bool(p("~wait_for_intent", False)),
                                               int(p("~wait_for_planners", self.agents)), self.wall_limit,
                                               self.planner_ns, int(p("~planner_failure_decisions", 3)))

    def wind_args(self, p):
        """The wind of the run's episodes from ~wind_kt, ~wind_from_deg,
        ~gust_kt (one wind for every random scenario) or ~random_wind (each
        draws its own, config/random_wind.yaml or ~random_wind_file): (steady
        wind (x, y, 0) [m/s], gust_std [m/s], RandomWind or None), and the
        arguments as given in self.wind_kt, wind_from_deg, gust_kt (config.json).
        A scenario file brings its own wind: a wind argument with one is an
        error, not silently ignored."""
        try:
            speed, from_deg, gust = (float(p(k, 0.0)) for k in ("~wind_kt", "~wind_from_deg", "~gust_kt"))
        except (TypeError, ValueError):
            raise ValueError("~wind_kt, ~wind_from_deg and ~gust_kt must be numbers")
        if not (math.isfinite(gust) and 0.0 <= gust <= wind.MAX_WIND_KT):
            raise ValueError("~gust_kt must be 0-%g kt, not %r" % (wind.MAX_WIND_KT, gust))
        xy = wind.from_compass(speed, from_deg)  # a clear error on a bad speed or direction
        random_wind = None
        if bool(p("~random_wind", False)):
            if speed or gust:
                raise ValueError("random_wind draws each episode's wind: give it without wind_kt / gust_kt")
            random_wind = wind.load_random_wind(str(p("~random_wind_file", "")) or None)
        if self.scenario_file and (speed or gust or random_wind):
            raise ValueError("scenario %s brings its own wind (its 'wind' and 'gust_kt'); wind_kt, gust_kt and "
                             "random_wind are for random scenarios" % self.scenario_file)
        self.wind_kt, self.wind_from_deg, self.gust_kt = speed, from_deg, gust
        return (xy[0], xy[1], 0.0), gust * wind.KT, random_wind

    @staticmethod
    def from_launch_dir(path):
        """roslaunch starts nodes in $ROS_HOME; a relative path (out:=,
        scenario:=) means the folder roslaunch was started from, which its
        PWD still names."""
        if not path:
            return path
        path = os.path.expanduser(path)
        return path if os.path.isabs(path) else os.path.join(os.environ.get("PWD", os.getcwd()), path)

    @staticmethod
    def planner_config_name(path):
        """The planners' constants file as config.json records it: "" for
        the package's config/planner.yaml (or its installed copy), else its
        absolute path."""
        return results.planner_config_name(path, config_path("planner.yaml"))

    # ---- one episode -------------------------------------------------------------------
    def scenario(self, index):
        if self.scenario_file:
            return episode.load_scenario(self.scenario_file)
        seed = episode.episode_seed(self.seed, index)
        steady, gust = self.random_wind.draw(seed) if self.random_wind else (self.wind, self.gust_std)
        sc = episode.random_scenario(self.airport, self.agents, seed, runway=self.runway, compass=self.compass,
                                     humans=self.humans, wind=steady, gust_std=gust, departures=self.departures)
        if self.random_wind:   # the scenario column says which wind each episode drew
            sc.name += " wind %s rwy %s" % (wind.describe(steady, gust).replace(" ", "_"),
                                            sc.aircraft[0].runway)
        return sc

    def reference(self, spec):
        path = (reference_paths.lookup(self.paths, self.airport, "departure", spec.runway, spec.exit) if spec.departing
                else reference_paths.lookup(self.paths, self.airport, "arrival", spec.runway, spec.entry))
        return None if path is None else np.asarray(path.points).T

    def run_episode(self, index):
        sc = self.scenario(index)
        for spec in sc.autonomous():
            ns = self.planner_ns % spec.id
            rospy.set_param(ns + "/runway", spec.runway)
            rospy.set_param(ns + "/entry", spec.entry)
            rospy.set_param(ns + "/task", spec.task)
            rospy.set_param(ns + "/exit", spec.exit)
        for spec in sc.humans():
            rospy.set_param("%s/aircraft_%d" % (self.pilot_ns, spec.id), {
                "runway": spec.runway, "profile": self.human_profile, "seed": self.pilot_seed(spec, index)})
        seed = episode.episode_seed(self.seed, index)
        if self.adsb:   # read by the layer at the episode's first picture, after the release
            rospy.set_param(self.adsb_ns + "/episode_seed", seed)
        flown = self.sim.fly_episode(
            sc, seed, lambda: episode.EpisodeJudge(self.airport, sc, self.separation, self.max_episode),
            self.store.episode_path(index, ".lcm"), "episode %d" % index,
            interrupted=lambda attempt, why: self.store.add_interruption(index, attempt, why))
        if flown is None:
            return None  # ROS shut down: this episode is run again on resume
        judge, last_t, wall = flown
        rows = judge.rows({s.id: self.reference(s) for s in sc.autonomous()}, dict(self.sim.latencies),
                          dict(self.sim.fallbacks))
        for r in rows:
            r.update(episode=index, seed=episode.episode_seed(self.seed, index), scenario=sc.name,
                     planner=self.planner, agents=len(sc.autonomous()))
        self.sim.event(last_t, "episode_end", -1, ", ".join("%d %s" % (r["aircraft"], r["outcome"]) for r in rows))
        self.sim.close_log()
        results.write_tracks_csv(self.store.episode_path(index, "_tracks.csv"), index, judge.tracks,
                                 {a.id: a.role for a in sc.aircraft})
        self.plot(index, sc, judge)
        humans = self.human_rows(index, sc, judge)
        for r in humans:
            r.update(episode=index, seed=episode.episode_seed(self.seed, index), scenario=sc.name,
                     planner=self.planner, agents=len(sc.autonomous()))
        return rows, humans, last_t, wall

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
                                          self.pilot_seed(spec, index), sc.wind, max_time=self.max_episode,
                                          dynamics=self.store.config["dynamics"])
            r = disturbance.disturbance(row, alone, self.sim.go_arounds[spec.id])
            r.update(profile=self.human_profile, route=alone.route_type)
            out.append(r)
        return out

    def plot(self, index, sc, judge):
        title = "episode %d (%s, %d aircraft): %s" % (index, self.planner, len(sc.autonomous()), ", ".join(
            "%d %s" % (i, o[0]) for i, o in sorted(judge.outcome.items())))
        sim_episode.plot(self.airport, sc, judge, self.store.episode_path(index, ".png"), title)

    # ---- the run -----------------------------------------------------------------------
    def run(self):
        if self.random_wind:
            rospy.loginfo("episode_manager: each episode draws its wind (%s); the runway in use follows it "
                          "(calm: runway %s)", self.random_wind.as_dict(), self.runway)
        elif not self.scenario_file:
            calm = self.airport.runway_index(self.runway)
            if calm >= 0:
                rospy.loginfo("episode_manager: wind %s: runway %s in use", wind.describe(self.wind, self.gust_std),
                              self.airport.runways[self.airport.runway_in_use(self.wind[0], self.wind[1], calm)].name)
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
