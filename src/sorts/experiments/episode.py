"""Self-play episodes without ROS: scenarios (random or from YAML) and the
judge that decides each aircraft's outcome from the traffic pictures.

Outcomes (the paper's protocol, with a stabilised-approach landing, and
departures): an
autonomous aircraft succeeds when it lands on its runway by the definition
the planner uses (``sorts.maps.landing``: across the threshold after an
unbroken established final of at least 1/4 statute mile) while no other
aircraft is on that runway; landing on an occupied runway is a
``runway_conflict``. It fails by loss of separation when it and another
aircraft come closer than d horizontally, at a picture or between two (both
flying straight between them; both fail; judged before landing in the same
picture, so a loss of separation at the moment of landing counts),
off-track when it leaves the boundary, or by timeout; ``planner_failed``
when the node flying it died or stopped answering (decided by the episode's
runner, ``fail``). An aircraft that has
failed leaves the episode; one that landed rolls out on the runway (the
simulator flags it ``on_runway``) and stays traffic until it turns off: it
occupies the runway and counts for everybody's separation. Human aircraft
(a person, or the reactive pilot model) are judged by the same rules, so
that they too land, roll out and keep the runway occupied; their rows are
apart (``human_rows``). Scripted aircraft are traffic: they are not judged,
but they can cause a loss of separation. A departure (task departure)
succeeds when it crosses the 10 km exit ring outward through its exit's
sector above the departure height (``sorts.maps.departure``, the planner's
terminal test) and then leaves the simulator; crossing it elsewhere or lower
is ``wrong_exit``. Until it starts its roll (``SimulatorClient``: once ready
and the runway is clear) it is not in the pictures; on its roll it is
``on_runway`` traffic like a landed aircraft, so an arrival that lands then
is a runway conflict.
"""

import dataclasses
import math
import os
import zlib

import numpy as np
import yaml

from sorts.experiments import metrics
from sorts.intent import goals
from sorts.maps import departure, landing

AUTONOMOUS, SCRIPTED, HUMAN = 0, 1, 2
ROLES = {"autonomous": AUTONOMOUS, "scripted": SCRIPTED, "human": HUMAN}
ARRIVAL, DEPARTURE = "arrival", "departure"
TASKS = (ARRIVAL, DEPARTURE)
KT = 1852.0 / 3600.0
# Random scenarios' departures are ready to roll at a uniform time in this
# window [s]: the arrivals spawned 10 km out reach the pattern after 3-5
# minutes, so departures meet them on the upwind, the crosswind and the exits.
DEPARTURE_READY_S = (60.0, 420.0)
# A departure may not start its roll while an aircraft is on short final:
# flying within this far [m] before the threshold of the runway (or past
# it, over the runway), within SHORT_FINAL_CROSS_M of the extended
# centreline, below pattern altitude and heading within SHORT_FINAL_COURSE_DEG
# of the landing direction. 1 NM: what pilots call short final (the last
# 30-60 s of the approach), wider than the landing funnel so that an
# aircraft turning onto final counts too.
SHORT_FINAL_M = 1852.0
SHORT_FINAL_CROSS_M = 300.0
SHORT_FINAL_COURSE_DEG = 45.0
# ... nor while a flying aircraft is within this far [m] of the runway: the
# judge's separation d (500 m) is horizontal, so one that close (a departure
# just airborne ahead or climbing out towards us off the reciprocal, traffic
# low over the field) could lose it during the half minute of the roll, in
# which the departure cannot give way. 2 d.
TAKEOFF_CLEAR_M = 1000.0


@dataclasses.dataclass
class AircraftSpec:
    id: int
    role: int = AUTONOMOUS
    position: tuple = (0.0, 0.0, 0.0)   # [m] map (ignored for scripted aircraft)
    heading: float = 0.0                 # [rad]
    airspeed: float = 80 * KT            # [m/s]
    runway: str = "26"                   # goal runway
    entry: str = "E"                     # entry direction (selects the reference path)
    script_file: str = ""
    script_aircraft_id: int = 0
    pilot_seed: int = None               # human aircraft flown by the pilot model: its pilot (None: the run's)
    task: str = "arrival"                # arrival | departure (autonomous aircraft only)
    exit: str = ""                       # departures: the compass direction it leaves towards
    ready_s: float = 0.0                 # departures: earliest sim time it may start its take-off roll

    @property
    def departing(self):
        return self.task == DEPARTURE


@dataclasses.dataclass
class Scenario:
    name: str
    aircraft: list
    wind: tuple = (0.0, 0.0, 0.0)        # [m/s] steady air motion in map
    gust_std: float = 0.0                # [m/s] gust strength (std of each horizontal component; 0: steady)

    def autonomous(self):
        return [a for a in self.aircraft if a.role == AUTONOMOUS]

    def humans(self):
        return [a for a in self.aircraft if a.role == HUMAN]

    def departures(self):
        return [a for a in self.aircraft if a.departing]

    def judged(self):
        """The aircraft whose outcome is judged: autonomous and human ones."""
        return [a for a in self.aircraft if a.role in (AUTONOMOUS, HUMAN)]


def episode_seed(seed, episode):
    """A seed per episode that depends only on (seed, episode index), so a
    resumed run replays exactly the episodes it has not finished."""
    return zlib.crc32(("%d/%d" % (seed, episode)).encode()) & 0x7FFFFFFF  # fits int32 fields


def sector_name(airport, bearing):
    """Name of the compass entry direction nearest to a bearing."""
    best = min(airport.entry_directions,
               key=lambda e: abs(math.remainder(bearing - e.bearing, 2 * math.pi)))
    return best.name


def random_scenario(airport, agents, seed, runway="26", compass=False, min_separation_deg=30.0,
                    entry_altitude_agl=None, airspeed=80 * KT, name=None, humans=0, wind=(0.0, 0.0, 0.0),
                    gust_std=0.0, departures=0.0):
    """M autonomous aircraft on the spawn ring at distinct random bearings
    (or distinct compass directions), at pattern-entry altitude, heading for
    the airport, all landing on the runway in use via the reference path of
    their entry direction; then `humans` human aircraft (ids M .. M + K - 1,
    flown by the reactive pilot model in self-play) drawn the same way after
    them, so the autonomous aircraft of a seed are the same with and without
    them. The runway in use is the airport's for the steady `wind` [m/s, map]
    (the one most nearly into it), `runway` (the calm-wind runway) in calm
    air; the wind changes nothing else, so a seed's aircraft are the same in
    any wind.

    `departures` (a share in [0, 1]): round(departures * agents) of the
    autonomous aircraft, the highest ids, depart instead: from the runway in
    use towards a random compass exit, ready to roll at a random time in
    DEPARTURE_READY_S. Their draws come from a stream of their own, so the
    arriving aircraft of a seed are the same with and without departures."""
    calm = airport.runway_index(runway)
    if calm < 0:
        raise ValueError("unknown runway %r (airport has %s)" % (runway, [r.name for r in airport.runways]))
    wind = (tuple(float(v) for v in wind) + (0.0, 0.0, 0.0))[:3]
    if not all(math.isfinite(v) for v in wind) or not (math.isfinite(gust_std) and gust_std >= 0.0):
        raise ValueError("wind must be finite and gust_std >= 0, not %r, %r" % (wind, gust_std))
    runway = airport.runways[airport.runway_in_use(wind[0], wind[1], calm)].name
    if agents < 1:
        raise ValueError("need at least one aircraft")
    if humans < 0:
        raise ValueError("humans must be >= 0, got %d" % humans)
    if not (math.isfinite(departures) and 0.0 <= departures <= 1.0):
        raise ValueError("departures is a share of the aircraft in [0, 1], not %r" % departures)
    rng = np.random.default_rng(seed)
    total = agents + humans
    if compass:
        if total > len(airport.entry_directions):
            raise ValueError("only %d compass directions for %d aircraft" % (len(airport.entry_directions), total))
        picks = list(rng.choice(len(airport.entry_directions), size=agents, replace=False))
        if humans:
            rest = [i for i in range(len(airport.entry_directions)) if i not in picks]
            picks += list(rng.choice(rest, size=humans, replace=False))
        bearings = [airport.entry_directions[i].bearing for i in picks]
    else:
        gap = math.radians(min_separation_deg)
        if total * gap > 2 * math.pi:
            raise ValueError("%d aircraft cannot be %g deg apart on the ring" % (total, min_separation_deg))
        bearings = []
        while len(bearings) < total:
            b = float(rng.uniform(-math.pi, math.pi))
            if all(abs(math.remainder(b - o, 2 * math.pi)) >= gap for o in bearings):
                bearings.append(b)
    z = airport.pattern_altitude_msl() + (entry_altitude_agl if entry_altitude_agl is not None else 150.0)
    aircraft = []
    for i, b in enumerate(bearings):
        p = airport.spawn_point(b)
        inbound = math.atan2(airport.reference_point[1] - p[1], airport.reference_point[0] - p[0])
        aircraft.append(AircraftSpec(i, AUTONOMOUS if i < agents else HUMAN, (float(p[0]), float(p[1]), z), inbound,
                                     airspeed, runway, sector_name(airport, b)))
    n_departing = int(round(departures * agents))
    if n_departing:
        drawn = np.random.default_rng([seed, 7])
        rwy = airport.runways[airport.runway_index(runway)]
        for spec in aircraft[agents - n_departing:agents]:
            exit_ = airport.entry_directions[int(drawn.integers(len(airport.entry_directions)))].name
            ready = float(drawn.uniform(*DEPARTURE_READY_S))
            spec.position = (float(rwy.threshold[0]), float(rwy.threshold[1]), float(airport.field_elevation))
            spec.heading, spec.entry = float(rwy.landing_heading), ""
            spec.task, spec.exit, spec.ready_s = DEPARTURE, exit_, round(ready, 1)
    return Scenario(name or "random_%d" % seed, aircraft, wind, float(gust_std))


def _resolve(path_text):
    """`$(find sorts)` and environment variables in a scenario's file paths."""
    from sorts.paths import share_dir

    if "$(find sorts)" in path_text:
        path_text = path_text.replace("$(find sorts)", share_dir())
    return os.path.expandvars(path_text)


def load_scenario(path):
    """A scenario YAML: {name, wind: [x, y, z] (m/s, map), gust_kt, aircraft: [{id, role, position,
    heading_deg, airspeed_kt, runway, entry, script_file, script_aircraft_id,
    pilot_seed, task, exit, ready_s}]} (pilot_seed: which pilot the pilot model flies a human
    aircraft with; default: one per run seed, the same in every episode;
    task: arrival (default) or departure: an autonomous aircraft that rolls
    from `runway`'s threshold once it is ready (ready_s, default 0) and the
    runway is clear, and leaves towards `exit` (N, NE, ... NW); its
    position and heading are not used).
    Autonomous aircraft ids must be 0 .. M-1 (the planners' ids);
    `$(find sorts)` in a script_file means the package folder."""
    with open(path) as f:
        try:
            doc = yaml.safe_load(f)
        except yaml.YAMLError as e:
            raise ValueError("%s: not valid YAML: %s" % (path, e)) from None
    if not isinstance(doc, dict) or not isinstance(doc.get("aircraft"), list) or not doc["aircraft"]:
        raise ValueError("%s: expected a map with a non-empty 'aircraft' list" % path)
    out = []
    for k, a in enumerate(doc["aircraft"]):
        where = "%s: aircraft[%d]" % (path, k)
        try:
            role = ROLES[a.get("role", "autonomous")]
            out.append(AircraftSpec(int(a["id"]), role, tuple(float(v) for v in a.get("position", (0, 0, 0))),
                                    math.radians(float(a.get("heading_deg", 0.0))),
                                    float(a.get("airspeed_kt", 80.0)) * KT, str(a.get("runway", "26")),
                                    str(a.get("entry", "E")), _resolve(str(a.get("script_file", ""))),
                                    int(a.get("script_aircraft_id", a["id"])),
                                    None if a.get("pilot_seed") is None else int(a["pilot_seed"]),
                                    str(a.get("task", ARRIVAL)), str(a.get("exit", "")),
                                    float(a.get("ready_s", 0.0))))
        except KeyError as e:
            raise ValueError("%s: missing or unknown %s" % (where, e)) from None
        except (TypeError, ValueError) as e:
            raise ValueError("%s: %s" % (where, e)) from None
        if role in (AUTONOMOUS, HUMAN) and len(out[-1].position) != 3:
            raise ValueError("%s: position must be [x, y, z]" % where)
        spec = out[-1]
        if spec.task not in TASKS:
            raise ValueError("%s: task must be one of %s, not %r" % (where, "/".join(TASKS), spec.task))
        if spec.departing:
            if role != AUTONOMOUS:
                raise ValueError("%s: only autonomous aircraft depart (the pilot model and scripts arrive)" % where)
            if spec.exit not in goals.DIRECTIONS:
                raise ValueError("%s: a departure needs an exit, one of %s, not %r"
                                 % (where, "/".join(goals.DIRECTIONS), spec.exit))
            if not (math.isfinite(spec.ready_s) and spec.ready_s >= 0.0):
                raise ValueError("%s: ready_s must be >= 0, not %r" % (where, spec.ready_s))
        elif spec.exit or "ready_s" in a:
            raise ValueError("%s: exit and ready_s are for departures (task: departure)" % where)
    ids = [a.id for a in out]
    if len(set(ids)) != len(ids):
        raise ValueError("%s: duplicate aircraft ids %s" % (path, ids))
    try:
        wind = tuple(float(v) for v in doc.get("wind", (0.0, 0.0, 0.0)))
        gust_std = float(doc.get("gust_kt", 0.0)) * KT
    except (TypeError, ValueError):
        raise ValueError("%s: wind must be [x, y(, z)] in m/s and gust_kt a number" % path) from None
    if not 2 <= len(wind) <= 3 or not all(math.isfinite(v) for v in wind + (gust_std,)) or gust_std < 0.0:
        raise ValueError("%s: wind must be finite [x, y(, z)] in m/s and gust_kt >= 0" % path)
    return Scenario(str(doc.get("name", path)), out, (wind + (0.0, 0.0, 0.0))[:3], gust_std)


def _course(state):
    """Ground track of a picture's state: its velocity's direction (a crab
    into a crosswind tracks the runway), the heading when it has none."""
    v = state.get("velocity")
    if v is not None and math.hypot(v[0], v[1]) > 1.0:
        return math.atan2(v[1], v[0])
    return float(state["heading"])


class EpisodeJudge:
    """Decides outcomes picture by picture and keeps the tracks."""

    def __init__(self, airport, scenario, separation=500.0, max_time=1200.0, separation_ends_flight=True):
        self.airport = airport
        # Self-play ends an aircraft's flight at a loss of separation (the
        # paper's protocol); the user study lets both fly on, so that the
        # seconds of lost separation (time_below_d_s) can be measured.
        self.separation_ends_flight = separation_ends_flight
        self.separation_losses = []  # (t, id, other id, distance [m]) where a loss began (flights going on)
        self.scenario = scenario
        self.separation = separation
        self.max_time = max_time
        self.specs = {a.id: a for a in scenario.aircraft}
        self.runway = {a.id: airport.runway_index(a.runway) for a in scenario.judged()}
        for ident, r in self.runway.items():
            if r < 0:
                raise ValueError("aircraft %d: unknown runway %r" % (ident, self.specs[ident].runway))
        self.approach = {ident: landing.ApproachProgress() for ident in self.runway}
        # Departures: their exit's index, and where each was at the last picture (the ring crossing).
        self.exit = {}
        for a in scenario.judged():
            if a.departing:
                self.exit[a.id] = next((k for k, e in enumerate(airport.entry_directions) if e.name == a.exit), -1)
                if self.exit[a.id] < 0:
                    raise ValueError("aircraft %d: unknown exit %r" % (a.id, a.exit))
        self.last_position = {}
        self.previous = {}         # id -> (t, x, y) at the last picture
        self.outcome = {}          # id -> (outcome, time, detail)
        self.tracks = {}           # id -> list of (t, x, y, z) while it flies (to its landing)
        self.rollouts = {}         # id -> list of (t, x, y, z) on the runway after landing
        self.landed_at = {}        # id -> sim time it landed
        self.steps = {a.id: 0 for a in scenario.autonomous()}
        self.start_time = None
        self._losing = set()       # pairs below separation at the last picture (flights going on)

    def active(self, ident):
        return ident not in self.outcome

    def _closest_since_last_picture(self, a, b):
        """Horizontal distance of a and b now, or their closest approach since
        the last picture when both were in it."""
        now = np.subtract(a["position"][:2], b["position"][:2])
        pa, pb = self.previous.get(a["id"]), self.previous.get(b["id"])
        if pa is None or pb is None or pa[0] != pb[0]:
            return float(np.hypot(*now))
        return float(metrics.segment_closest(np.subtract(pa[1:], pb[1:]), now))

    def update(self, t, states, decision=False):
        """Feed one picture (t [s], dicts with id, position, heading and, when
        known, velocity (ground, [m/s]), vertical_rate [m/s] and on_runway).
        Returns the outcomes decided at this picture: [(id, outcome, detail)]."""
        if self.start_time is None:
            self.start_time = t
        present = [s for s in states if self.active(s["id"]) and not s.get("on_runway")]
        on_runway = [s for s in states if s.get("on_runway")]
        for s in present:
            self.tracks.setdefault(s["id"], []).append((t, *(float(v) for v in s["position"])))
            if decision and s["id"] in self.steps:
                self.steps[s["id"]] += 1
        for s in on_runway:
            self.rollouts.setdefault(s["id"], []).append((t, *(float(v) for v in s["position"])))
        decided = []

        def decide(ident, outcome, detail):
            if ident in self.runway and self.active(ident):
                self.outcome[ident] = (outcome, t, detail)
                decided.append((ident, outcome, detail))

        landed, outside, departed = set(), set(), {}
        for s in present:
            ident = s["id"]
            if ident not in self.runway:
                continue
            x, y, z = (float(v) for v in s["position"])
            if not all(math.isfinite(v) for v in (x, y, z, s["heading"])):
                decide(ident, "off_track", "non-finite state")
                continue
            if ident in self.exit:
                before, self.last_position[ident] = self.last_position.get(ident), (x, y, z)
                code = departure.NONE if before is None else departure.crossing(self.airport, self.exit[ident],
                                                                                before, (x, y, z))
                if code != departure.NONE:
                    departed[ident] = code
                elif self.airport.outside_boundary(x, y, z):
                    outside.add(ident)
            elif landing.advance_approach(self.airport, self.runway[ident], self.approach[ident], x, y, z,
                                          _course(s), float(s.get("vertical_rate", 0.0))):
                landed.add(ident)
            elif self.airport.outside_boundary(x, y, z):
                outside.add(ident)
        # Loss of separation between any two aircraft in the episode (those
        # on the runway included), before landings (landing does not excuse
        # it), at this picture and since the last one (both flying straight
        # between them).
        # (An aircraft decided off-track above for a non-finite state is out.)
        live = [s for s in present if self.active(s["id"]) or s["id"] not in self.runway] + on_runway
        losing = set()
        for i in range(len(live)):
            for j in range(i + 1, len(live)):
                a, b = live[i], live[j]
                d = self._closest_since_last_picture(a, b)
                if d >= self.separation:
                    continue
                if self.separation_ends_flight:
                    for me, other in ((a, b), (b, a)):
                        decide(me["id"], "loss_of_separation", "%.0f m from aircraft %d" % (d, other["id"]))
                    continue
                pair = (min(a["id"], b["id"]), max(a["id"], b["id"]))
                if pair not in self._losing:
                    self.separation_losses.append((t, pair[0], pair[1], d))
                losing.add(pair)
        self.previous = {s["id"]: (t, s["position"][0], s["position"][1]) for s in live}
        self._losing = losing
        occupants = [(s["id"], float(s["position"][0]), float(s["position"][1])) for s in on_runway]
        for ident in sorted(landed):
            r = self.runway[ident]
            blocking = [o for o in occupants if o[0] != ident and self.airport.on_runway(r, o[1], o[2])]
            if blocking:
                other = blocking[0][0]
                since = t - self.landed_at[other] if other in self.landed_at else None
                decide(ident, "runway_conflict", "landed on runway %s while aircraft %d was on it%s" % (
                    self.specs[ident].runway, other, "" if since is None else " (it landed %.0f s before)" % since))
                continue
            decide(ident, "success", "landed on runway %s after a %.2f km established final" % (
                self.specs[ident].runway, self.approach[ident].established_since / 1000.0))
            if self.outcome[ident][0] == "success":
                self.landed_at[ident] = t
                # The runway is occupied from now on, for anyone landing in this same picture too.
                x, y = (float(v) for v in next(s for s in present if s["id"] == ident)["position"][:2])
                occupants.append((ident, x, y))
        for ident, code in sorted(departed.items()):
            where = self.last_position[ident]
            decide(ident, "success" if code == departure.EXIT else "wrong_exit",
                   departure.describe(self.airport, self.exit[ident], code, where))
        for ident in sorted(outside):
            decide(ident, "off_track", "left the %.0f km boundary" % (self.airport.boundary_radius / 1000))
        if t - self.start_time >= self.max_time:
            for ident in self.runway:
                decide(ident, "timeout", "%.0f s without %s" % (
                    t - self.start_time, "leaving" if ident in self.exit else "landing"))
        return decided

    def fail(self, t, ident, outcome, detail):
        """Decide an outcome the pictures do not show (e.g. planner_failed:
        the node flying the aircraft died). Returns [(id, outcome, detail)],
        empty when the aircraft was already decided or is not judged."""
        if ident not in self.runway or not self.active(ident):
            return []
        self.outcome[ident] = (outcome, t, detail)
        return [(ident, outcome, detail)]

    def done(self):
        return all(not self.active(i) for i in self.runway)

    def separation_figures(self):
        """metrics.separation_figures over every aircraft's track and roll-out
        (a landed aircraft is still traffic)."""
        whole = {i: np.array(self.tracks.get(i, []) + self.rollouts.get(i, []))
                 for i in set(self.tracks) | set(self.rollouts)}
        return metrics.separation_figures({i: (v[:, 0], v[:, 1:4]) for i, v in whole.items() if len(v)},
                                          self.separation)

    def rows(self, references=None, latencies=None, fallbacks=None):
        """One result row per autonomous aircraft (see metrics.aggregate).
        references: {id: (M, 3) reference path}; latencies: {id: [ms, ...]}."""
        tracks = {i: (np.array(v)[:, 0], np.array(v)[:, 1:4]) for i, v in self.tracks.items() if v}
        sep = self.separation_figures()
        out = []
        for ident in sorted(a.id for a in self.scenario.autonomous()):
            outcome, t_end, detail = self.outcome.get(ident, ("timeout", None, "episode stopped"))
            row = {"aircraft": ident, "runway": self.specs[ident].runway, "entry": self.specs[ident].entry,
                   "task": self.specs[ident].task, "exit": self.specs[ident].exit,
                   "outcome": outcome, "detail": detail,
                   "time_s": (t_end - self.start_time) if t_end is not None and self.start_time is not None else None,
                   "steps": self.steps.get(ident, 0),
                   "closest_approach_m": sep.get(ident, {}).get("closest_approach_m"),
                   "time_below_d_s": sep.get(ident, {}).get("time_below_d_s", 0.0),
                   "reference_error_km": None, "reference_error_aligned_km": None}
            if outcome == "success" and references and ident in references and ident in tracks:
                row["reference_error_km"], row["reference_error_aligned_km"] = metrics.reference_error_km(
                    tracks[ident][1], references[ident])
            lat = (latencies or {}).get(ident) or []
            row["decision_ms_median"] = float(np.median(lat)) if lat else None
            row["decision_ms_p95"] = float(np.percentile(lat, 95)) if lat else None
            row["intent_fallbacks"] = (fallbacks or {}).get(ident)
            out.append(row)
        return out

    def human_rows(self):
        """One row per human aircraft: outcome, detail, time to it [s], the
        horizontal distance it flew to it [m] and its closest approach [m]."""
        sep = self.separation_figures()
        out = []
        for spec in self.scenario.humans():
            outcome, t_end, detail = self.outcome.get(spec.id, ("timeout", None, "episode stopped"))
            track = np.array(self.tracks.get(spec.id, []))
            distance = float(np.sum(np.hypot(*np.diff(track[:, 1:3], axis=0).T))) if len(track) > 1 else 0.0
            out.append({"aircraft": spec.id, "runway": spec.runway, "entry": spec.entry, "outcome": outcome,
                        "detail": detail,
                        "time_s": round(t_end - self.start_time, 3) if t_end is not None and self.start_time is not None
                        else None,
                        "distance_m": round(distance, 1), "closest_approach_m": sep.get(spec.id, {}).get("closest_approach_m")})
        return out
