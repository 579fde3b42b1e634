"""Scenes of TrajAir-format traffic at the airport: several aircraft, a wind,
pilots who keep their distance.

A scene has one steady wind (drawn per scene, written in every row) and a
few aircraft, arrivals and departures, that appear at staggered times. All
use the headwind runway. Aircraft are planned in the order they appear; each
one is flown against the traffic already planned and, as a pilot would,
adapts when it would come closer than the separation rule allows: an arrival
that would close on traffic in the pattern extends its downwind or flies a
360 on downwind, otherwise it (or a departure) waits a little before entering
(or taking off); one that still cannot fit is left out. A small, configurable
fraction of scenes ("close" scenes) skips this, for the pilots who accept
closer spacing. Finally each track goes through the ADS-B model.

Every scene draws from its own random generator, seeded by (master seed,
scene index), so a scene is the same whatever number of scenes is generated.
"""

import dataclasses
import math

import numpy as np

from sorts.traffic import adsb_noise, pattern_routes, pilot_model, trajair
from sorts.traffic.separation import SeparationRule, first_conflict

# Phases where a pilot sequences behind traffic by stretching the pattern.
PATTERN_PHASES = {"entry", "crossing", "teardrop", "crosswind", "downwind", "orbit", "base", "final"}
SPLITS = ("train", "val", "test")
# Arrival routes with a downwind leg to stretch (the others can only wait).
DOWNWIND_ROUTES = {"entry_45", "direct_downwind", "midfield_crossing", "teardrop", "crosswind_entry"}


@dataclasses.dataclass
class GeneratorConfig:
    aircraft_per_scene: tuple = (2, 5)
    arrival_fraction: float = 0.6
    close_fraction: float = 0.05          # scenes where pilots accept closer spacing
    go_around_fraction: float = 0.04
    spawn_spacing_s: float = 150.0        # mean time between aircraft appearing
    wind_max_mps: float = 12.0
    separation: SeparationRule = dataclasses.field(default_factory=SeparationRule)
    separation_margin_m: tuple = (60.0, 20.0)   # planned with this margin (horizontal, vertical)
    max_attempts: int = 10
    split_fractions: tuple = (0.8, 0.1, 0.1)
    noise: adsb_noise.NoiseConfig = dataclasses.field(default_factory=adsb_noise.NoiseConfig)

    def validate(self):
        lo, hi = self.aircraft_per_scene
        if not 1 <= lo <= hi <= 50:
            raise ValueError("aircraft per scene must be MIN-MAX with 1 <= MIN <= MAX <= 50, got %d-%d" % (lo, hi))
        for name in ("arrival_fraction", "close_fraction", "go_around_fraction"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise ValueError("%s must be in [0, 1], got %g" % (name.replace("_", " "), value))
        if len(self.split_fractions) != 3 or min(self.split_fractions) < 0 or sum(self.split_fractions) <= 0:
            raise ValueError("split fractions must be three non-negative numbers, got %s" % (self.split_fractions,))
        self.noise.validate()

    def as_dict(self):
        return dataclasses.asdict(self)


@dataclasses.dataclass
class Aircraft:
    """One generated aircraft: its labels, truth and ADS-B track."""
    aircraft_id: int
    plan: pattern_routes.Plan
    pilot: pilot_model.PilotParams
    flight: pilot_model.Flight
    track: trajair.Track

    def labels(self):
        p = self.plan
        return {"id": self.aircraft_id, "kind": p.kind, "runway": p.runway, "direction": p.direction,
                "bearing_deg": round(math.degrees(p.bearing), 2), "route": p.route_type,
                "maneuvers": list(p.maneuvers), "start_frame": int(self.track.t[0]),
                "end_frame": int(self.track.t[-1]), "samples": len(self.track)}


@dataclasses.dataclass
class GeneratedScene:
    name: str
    index: int
    split: str
    wind: tuple
    runway: str
    close: bool
    aircraft: list
    dropped: int                   # aircraft that could not be fitted in

    def scene(self):
        return trajair.Scene(self.name, {a.aircraft_id: a.track for a in self.aircraft})

    def labels(self):
        return {"name": self.name, "index": self.index, "split": self.split,
                "wind": [self.wind[0], self.wind[1]], "runway": self.runway,
                "close": self.close, "dropped_aircraft": self.dropped,
                "aircraft": [a.labels() for a in self.aircraft]}


def scene_rng(master_seed, index, *stream):
    """The generator of one scene (or of one stream within it)."""
    return np.random.default_rng([int(master_seed), int(index), *stream])


def sample_wind(rng, max_speed):
    """A steady wind vector (components in the map frame, m/s; the direction
    the air moves towards), from any direction."""
    speed = min(max_speed, 4.0 * rng.weibull(2.0))
    towards = rng.uniform(-math.pi, math.pi)
    # Rounded to mm/s so that the files and the manifest hold the same numbers.
    return (round(speed * math.cos(towards), 3), round(speed * math.sin(towards), 3))


def headwind_runway(airport, wind):
    """Index of the runway landing into the wind (the most headwind,
    ``Runway.headwind``; wind_x < 0, air moving west: land 08 heading east).
    No calm-wind rule, unlike self-play's ``Airport.runway_in_use``: the
    generator's pilots land into any wind, however light, as the committed
    artefacts were generated."""
    return max(range(len(airport.runways)), key=lambda i: airport.runways[i].headwind(float(wind[0]), float(wind[1])))


def choose_split(rng, fractions):
    f = np.asarray(fractions, dtype=float)
    return SPLITS[int(rng.choice(3, p=f / f.sum()))]


class _ScenePlanner:
    """Plans the aircraft of one scene in the order they appear."""

    def __init__(self, airport, config, seed, index, rng, runway_index, wind, close):
        self.airport, self.cfg, self.seed, self.index = airport, config, seed, index
        self.rng, self.runway_index, self.wind, self.close = rng, runway_index, wind, close
        self.frame = pattern_routes.RunwayFrame(airport, runway_index)
        self.rule = config.separation.widened(*config.separation_margin_m)
        self.accepted = []             # (t, xyz) of planned flights

    def plan(self, k, kind, spawn_time, bearing):
        """Fly aircraft k, adapting to the traffic; (Plan, pilot, Flight) or None."""
        pilot = pilot_model.sample_pilot(scene_rng(self.seed, self.index, k, 0), self.airport)
        route_type = None
        if kind == "arrival":
            weights = pattern_routes.arrival_route_weights(self.frame.sector(*self.airport.spawn_point(bearing)))
            names = sorted(weights)
            route_type = names[int(self.rng.choice(len(names), p=[weights[n] for n in names]))]
        knobs = {"route_type": route_type, "delay": 0.0, "extension": 0.0, "orbit": False,
                 "go_around": kind == "arrival" and self.rng.random() < self.cfg.go_around_fraction}
        for _ in range(self.cfg.max_attempts):
            plan = self._build(k, kind, bearing, pilot, route_type, knobs)
            flight = pilot_model.fly(plan.route, pilot, self.wind, self.airport.field_elevation,
                                     t0=int(round(spawn_time + knobs["delay"])))
            if not flight.completed:
                return None
            conflict = None if self.close else self._first_conflict(flight)
            if conflict is None:
                self.accepted.append((flight.t, flight.xyz))
                return plan, pilot, flight
            self._adapt(kind, flight.phase_at(conflict), knobs)
        return None

    def _build(self, k, kind, bearing, pilot, route_type, knobs):
        """The route for the current knobs; its random choices are the same every attempt."""
        rng = scene_rng(self.seed, self.index, k, 1)
        maneuvers = []
        if kind == "arrival":
            spawn = tuple(float(c) for c in self.airport.spawn_point(bearing))
            builder = pattern_routes.ArrivalBuilder(self.airport, self.frame, pilot, rng)
            # Start no higher than the pilot can lose before reaching the pattern.
            reach = (self.airport.spawn_ring_radius - 3000.0) / pilot.cruise_speed * pilot.descent_rate
            start_alt = self.airport.pattern_altitude_msl() + min(rng.uniform(30.0, 500.0), 0.8 * reach)
            route = builder.build(spawn, route_type, start_alt, extension=knobs["extension"],
                                  orbit=knobs["orbit"], go_around=knobs["go_around"])
            # Labels say what the route really holds.
            maneuvers += ["extend_downwind"] * (knobs["extension"] > 0 and route_type in DOWNWIND_ROUTES)
            maneuvers += ["orbit_360"] * any(leg.orbit for leg in route.legs)
            maneuvers += ["go_around"] * any(leg.name == "go_around" for leg in route.legs)
        else:
            route, route_type = pattern_routes.build_departure(self.airport, self.frame, pilot, rng, bearing)
        if knobs["delay"] > 0:
            maneuvers.append("delayed")
        return pattern_routes.Plan(route=route, kind=kind, runway=self.frame.name, route_type=route_type,
                                   maneuvers=maneuvers, direction=pattern_routes.compass_name(self.airport, bearing),
                                   bearing=bearing)

    def _first_conflict(self, flight):
        times = [first_conflict(flight.t, flight.xyz, t, xyz, self.rule) for t, xyz in self.accepted]
        times = [c for c in times if c is not None]
        return min(times) if times else None

    def _adapt(self, kind, phase, knobs):
        """What the pilot does about traffic ahead: in the pattern, stretch it
        (extend downwind or a 360 on downwind); otherwise wait."""
        rng = self.rng
        in_pattern = kind == "arrival" and phase in PATTERN_PHASES and knobs["route_type"] in DOWNWIND_ROUTES
        if in_pattern and knobs["extension"] < 3000.0 and rng.random() < 0.6:
            if not knobs["orbit"] and rng.random() < 0.35:
                knobs["orbit"] = True
            else:
                knobs["extension"] += rng.uniform(500.0, 1200.0)
        else:
            knobs["delay"] += rng.uniform(20.0, 60.0)


def generate_scene(airport, config, master_seed, index):
    """Generate scene ``index`` of the data set seeded by ``master_seed``."""
    rng = scene_rng(master_seed, index)
    split = choose_split(rng, config.split_fractions)
    wind = sample_wind(rng, config.wind_max_mps)
    runway_index = headwind_runway(airport, wind)
    close = bool(rng.random() < config.close_fraction)
    n = int(rng.integers(config.aircraft_per_scene[0], config.aircraft_per_scene[1] + 1))
    kinds = ["arrival" if rng.random() < config.arrival_fraction else "departure" for _ in range(n)]
    spawn = np.sort(rng.uniform(0.0, config.spawn_spacing_s * n, size=n))
    spawn -= spawn[0]
    bearings = rng.uniform(-math.pi, math.pi, size=n)
    planner = _ScenePlanner(airport, config, master_seed, index, rng, runway_index, wind, close)
    aircraft, dropped = [], 0
    for k in range(n):
        result = planner.plan(k, kinds[k], float(spawn[k]), float(bearings[k]))
        if result is None:
            dropped += 1
            continue
        plan, pilot, flight = result
        t, xyz = adsb_noise.observe(flight.t, flight.xyz, scene_rng(master_seed, index, k, 2), config.noise)
        wind_rows = np.tile(np.asarray(wind, dtype=float), (len(t), 1))
        ident = len(aircraft) + 1
        aircraft.append(Aircraft(ident, plan, pilot, flight, trajair.Track(ident, t, xyz, wind_rows)))
    return GeneratedScene(name="scene_%06d" % index, index=index, split=split, wind=wind,
                          runway=airport.runways[runway_index].name, close=close, aircraft=aircraft,
                          dropped=dropped)
