"""Routes through the traffic pattern (FAA AIM 4-3-3, AC 90-66C), per pilot.

Arrivals start on the spawn ring and join a left-traffic pattern in one of
the ways pilots do at a non-towered field:

- ``entry_45``: 45-degree entry to the downwind leg abeam midfield (the
  recommended entry, from the pattern side);
- ``direct_downwind``: join the downwind leg directly, anywhere from abeam
  the upwind end to past midfield;
- ``midfield_crossing``: from the non-pattern side, cross over the runway
  (midfield or beyond the departure end) at pattern altitude and turn onto
  downwind;
- ``teardrop``: AC 90-66C's alternative: cross midfield 500 ft above pattern
  altitude, continue well clear on the pattern side, descend, turn back and
  enter on the 45;
- ``crosswind_entry``: from beyond the departure end, join the crosswind leg;
- ``base_entry``: join the base leg (extended base);
- ``straight_in``: from the direction of the final approach.

then fly downwind, base and final to the runway, with an optional 360 or an
extended downwind for spacing and an optional go-around. Departures climb on
upwind and leave straight out, by a 45-degree or crosswind turn to the
pattern side, by a direct turn, or by a downwind departure, towards their
destination bearing, until they cross the spawn ring.

Geometry is built in the runway's own frame: ``u`` along the landing
direction from the threshold (negative on the approach side), ``v`` towards
the pattern side. All airport numbers come from ``sorts.maps.airport``.
"""

import dataclasses
import math

import numpy as np

from sorts.traffic.pilot_model import MAX_AIRSPEED, Leg, Route

ARRIVAL_ROUTES = ("entry_45", "direct_downwind", "midfield_crossing", "teardrop",
                  "crosswind_entry", "base_entry", "straight_in")
DEPARTURE_ROUTES = ("straight_out", "exit_45", "crosswind_departure", "direct_turn",
                    "downwind_departure")
TEARDROP_EXTRA_ALTITUDE = 152.4     # 500 ft above pattern altitude (AC 90-66C)
TOUCHDOWN_BEYOND_THRESHOLD = 300.0  # glide-path aim point [m past the threshold]
THRESHOLD_CROSSING_HEIGHT = 15.0    # [m] above the field at the aim point's glide path origin


class RunwayFrame:
    """(u, v) coordinates of one runway: u along the landing direction from
    the threshold, v towards the pattern side; to and from the map frame."""

    def __init__(self, airport, runway_index):
        rwy = airport.runways[runway_index]
        self.index = runway_index
        self.name = rwy.name
        self.length = rwy.length
        self.heading = rwy.landing_heading
        self.origin = np.asarray(rwy.threshold, dtype=float)
        self.d = np.asarray(rwy.direction(), dtype=float)
        self.n = np.asarray(rwy.pattern_normal(), dtype=float)

    def to_map(self, u, v):
        p = self.origin + u * self.d + v * self.n
        return (float(p[0]), float(p[1]))

    def from_map(self, x, y):
        rel = np.array([x, y]) - self.origin
        return float(rel @ self.d), float(rel @ self.n)

    def sector(self, x, y):
        """Angle [deg] of a point seen from midfield: 0 beyond the departure
        end (upwind), +90 abeam on the pattern side, +-180 on the final
        approach course, -90 abeam on the non-pattern side."""
        u, v = self.from_map(x, y)
        return math.degrees(math.atan2(v, u - 0.5 * self.length))


@dataclasses.dataclass
class Plan:
    """A route and what it means: labels for the manifest, knobs for spacing."""
    route: Route
    kind: str                      # arrival | departure
    runway: str
    route_type: str
    maneuvers: list
    direction: str                 # entry (arrivals) or exit (departures) compass direction
    bearing: float                 # [rad] of the spawn / destination point


def compass_name(airport, bearing):
    """The nearest of the airport's entry directions to a bearing [rad]."""
    best = min(airport.entry_directions,
               key=lambda e: abs(math.remainder(bearing - e.bearing, 2.0 * math.pi)))
    return best.name


def arrival_route_weights(sector_deg):
    """How often pilots choose each entry from a sector (see ``RunwayFrame.sector``).

    Calibrated against the real KBTP tracks: from the pattern side most enter on
    the 45 or directly on downwind, some on base; from the other side most cross
    over the field; from the final-approach direction most fly straight in; from
    beyond the departure end they join crosswind or cross over.
    """
    a = abs(sector_deg)
    w = dict.fromkeys(ARRIVAL_ROUTES, 0.0)
    if a >= 150.0:                                    # on the final approach course
        w.update(straight_in=0.55, base_entry=0.15 if sector_deg > 0 else 0.05,
                 midfield_crossing=0.15, entry_45=0.1 if sector_deg > 0 else 0.0, direct_downwind=0.1)
    elif a <= 25.0:                                   # beyond the departure end
        w.update(crosswind_entry=0.4, midfield_crossing=0.3, direct_downwind=0.2, entry_45=0.1)
    elif sector_deg > 0:                              # pattern side
        w.update(entry_45=0.35, direct_downwind=0.35, base_entry=0.1 + 0.2 * (a > 90.0),
                 straight_in=0.15 * (a > 120.0), crosswind_entry=0.1 * (a < 60.0))
    else:                                             # non-pattern side
        w.update(midfield_crossing=0.55, teardrop=0.25, straight_in=0.15 * (a > 120.0),
                 crosswind_entry=0.15 * (a < 60.0), base_entry=0.05 * (a > 120.0))
    total = sum(w.values())
    return {k: v / total for k, v in w.items() if v > 0.0}


class ArrivalBuilder:
    """Builds one arrival's route from its pilot, spawn point and runway."""

    def __init__(self, airport, frame, pilot, rng):
        self.airport, self.f, self.p, self.rng = airport, frame, pilot, rng
        self.pattern_alt = airport.pattern_altitude_msl() + pilot.pattern_altitude_offset
        self.field = airport.field_elevation

    def leg(self, name, u, v, altitude, speed, glide=False):
        return Leg(name, self.f.to_map(u, v), altitude, speed, glide)

    def pattern_legs(self, join_u=None, extension=0.0, orbit=False):
        """Downwind from ``join_u`` (default: the upwind end), base and final.

        extension: extra downwind length for spacing; orbit: fly a 360 on
        downwind soon after joining (turning away from the runway, to the
        right, as pilots do to make room for the aircraft ahead)."""
        p = self.p
        join = self.f.length if join_u is None else join_u
        offset = p.downwind_offset
        # The base turn is never ahead of where the pilot joined downwind.
        base = max(p.base_extension, 600.0 - join) + extension
        abeam = min(0.0, join - 200.0)              # descent starts abeam the threshold
        legs = []
        if orbit and join - 300.0 > abeam + 100.0:
            legs.append(self.leg("downwind", join - 300.0, offset, self.pattern_alt, p.pattern_speed))
            legs.append(Leg("orbit", None, self.pattern_alt, p.pattern_speed, orbit=-1))
        if abeam > -base + 100.0:
            legs.append(self.leg("downwind", abeam, offset, self.pattern_alt, p.pattern_speed))
        legs.append(self.leg("downwind", -base, offset, self.pattern_alt, p.approach_speed, glide=True))
        legs.append(self.leg("base", -base, 0.0, self.pattern_alt, p.approach_speed, glide=True))
        legs.append(self.final_leg(base))
        return legs

    def final_leg(self, final_length):
        """Final to where the track ends; the final is long enough to line up
        (AC 90-66C: at least 1/4 mile) even when coverage ends early."""
        p = self.p
        end = min(p.end_before_threshold, max(final_length - 900.0, -100.0))
        return self.leg("final", -end, 0.0, self.pattern_alt, p.approach_speed, glide=True)

    def go_around_legs(self):
        """Go around from short final: climb along the runway, then a closed
        pattern back to final (AIM 4-3-3: fly the upwind, then crosswind)."""
        p, L = self.p, self.f.length
        upwind = L + self.rng.uniform(300.0, 1200.0)
        return [self.leg("go_around", upwind, 0.0, self.pattern_alt, p.climb_speed),
                self.leg("crosswind", upwind, p.downwind_offset, self.pattern_alt, p.pattern_speed)]

    def entry_legs(self, route_type, spawn_uv):
        """Legs from the spawn point to the downwind leg (or the final)."""
        p, rng, L = self.p, self.rng, self.f.length
        alt, cruise, pat = self.pattern_alt, p.cruise_speed, p.pattern_speed
        offset = p.downwind_offset
        if route_type == "entry_45":
            join = rng.uniform(0.25, 0.75) * L
            e = p.entry_leg / math.sqrt(2.0)
            return [self.leg("en_route", join + e, offset + e, alt, cruise),
                    self.leg("entry", join, offset, alt, pat)], join
        if route_type == "direct_downwind":
            join = rng.uniform(0.2 * L, L + 3000.0)
            lateral = rng.uniform(800.0, 2000.0)
            slant = rng.uniform(-0.3, 1.0) * lateral
            return [self.leg("en_route", join + slant, offset + lateral, alt, cruise),
                    self.leg("entry", join, offset, alt, pat)], join
        if route_type == "midfield_crossing":
            cross_u = rng.uniform(-0.3 * L, L + 3000.0)
            out = rng.uniform(0.0, 2000.0)
            join = cross_u - rng.uniform(0.2, 0.8) * offset
            return [self.leg("en_route", cross_u + rng.uniform(-0.5, 0.5) * out, -out, alt, cruise),
                    self.leg("crossing", cross_u, 0.0, alt, pat),
                    self.leg("entry", join, offset, alt, pat)], join
        if route_type == "teardrop":
            cross_u = rng.uniform(0.2, 0.8) * L
            high = alt + TEARDROP_EXTRA_ALTITUDE
            clear = offset + rng.uniform(1500.0, 3500.0)
            join = rng.uniform(0.25, 0.75) * L
            e = p.entry_leg / math.sqrt(2.0)
            return [self.leg("en_route", cross_u, -1500.0, high, cruise),
                    self.leg("crossing", cross_u, 0.0, high, pat),
                    self.leg("teardrop", cross_u - rng.uniform(0.0, 1500.0), clear, alt, pat),
                    self.leg("entry", join + e, offset + e, alt, pat),
                    self.leg("entry", join, offset, alt, pat)], join
        if route_type == "crosswind_entry":
            upwind = L + rng.uniform(0.0, 1500.0)
            return [self.leg("en_route", upwind + rng.uniform(500.0, 2000.0), rng.uniform(-300.0, 300.0),
                             alt, cruise),
                    self.leg("crosswind", upwind, offset, alt, pat)], upwind
        if route_type == "base_entry":
            far = rng.uniform(500.0, 4000.0)
            return [self.leg("en_route", -p.base_extension, offset + far, alt, cruise)], None
        if route_type == "straight_in":
            return [], None
        raise ValueError("unknown arrival route %r" % route_type)

    def inbound_legs(self, spawn_xy, first_target):
        """Many pilots head for the field first and only set up for their entry
        a few kilometres out, which bends the inbound track (as in the real
        tracks); the others fly direct to their entry point."""
        if self.rng.random() >= 0.5:
            return []
        centre = np.asarray(self.airport.reference_point, dtype=float)
        out = np.asarray(spawn_xy, dtype=float) - centre
        turn_radius = self.rng.uniform(3000.0, 6500.0)
        if np.linalg.norm(np.asarray(first_target) - centre) > turn_radius - 500.0:
            return []
        point = centre + turn_radius * out / np.linalg.norm(out)
        return [Leg("en_route", (float(point[0]), float(point[1])), self.pattern_alt, self.p.cruise_speed)]

    def build(self, spawn_xy, route_type, start_alt, extension=0.0, orbit=False, go_around=False):
        """The full route; the aircraft starts at ``spawn_xy`` heading for its first leg."""
        p = self.p
        spawn_uv = self.f.from_map(*spawn_xy)
        legs, join = self.entry_legs(route_type, spawn_uv)
        if route_type == "straight_in":
            # The final approach fix: far enough out to descend on the glide path.
            fix = min(2500.0 + self.rng.uniform(0.0, 4000.0), max(-spawn_uv[0] - 500.0, 2500.0))
            legs = [self.leg("en_route", -fix, 0.0, self.pattern_alt, p.cruise_speed),
                    self.final_leg(fix)]
        elif route_type == "base_entry":
            legs += self.pattern_legs(join, extension)[-2:]
        else:
            legs += self.pattern_legs(join, extension, orbit)
        if go_around:
            final = legs[-1]
            legs[-1] = dataclasses.replace(final, target=self.f.to_map(-self.rng.uniform(150.0, 600.0), 0.0))
            legs += self.go_around_legs() + self.pattern_legs(self.f.length, extension)
        legs = self.inbound_legs(spawn_xy, legs[0].target) + legs
        first = legs[0].target
        heading = math.atan2(first[1] - spawn_xy[1], first[0] - spawn_xy[0])
        td = self.f.to_map(TOUCHDOWN_BEYOND_THRESHOLD, 0.0)
        return Route(legs=legs, start=(spawn_xy[0], spawn_xy[1], start_alt), start_heading=heading,
                     start_speed=p.cruise_speed,
                     touchdown=(td[0], td[1], self.field + THRESHOLD_CROSSING_HEIGHT))


def departure_route_type(frame, destination_xy, rng):
    """How a pilot leaves for a destination: straight out when it lies ahead,
    a 45-degree or crosswind turn when it is on the pattern side, a direct
    turn or a downwind departure when it is on the other side or behind."""
    u, v = frame.from_map(*destination_xy)
    rel = math.degrees(math.atan2(v, u - frame.length))
    if abs(rel) <= 35.0:
        return "straight_out"
    if rel > 0:
        return "exit_45" if (abs(rel) < 80.0 and rng.random() < 0.5) else (
            "crosswind_departure" if abs(rel) < 140.0 else "downwind_departure")
    return "direct_turn" if (abs(rel) < 140.0 or rng.random() < 0.5) else "downwind_departure"


def build_departure(airport, frame, pilot, rng, destination_bearing, route_type=None):
    """A departure from the far end of the runway to ``destination_bearing``,
    ending when it crosses the spawn ring."""
    L, p = frame.length, pilot
    ring, centre = airport.spawn_ring_radius, np.asarray(airport.reference_point, dtype=float)
    dest = centre + 1.3 * ring * np.array([math.cos(destination_bearing), math.sin(destination_bearing)])
    dest = (float(dest[0]), float(dest[1]))
    route_type = route_type or departure_route_type(frame, dest, rng)
    pattern_alt = airport.pattern_altitude_msl() + p.pattern_altitude_offset
    cruise_alt = pattern_alt + rng.uniform(100.0, 800.0)
    climb, cruise = p.climb_speed, min(p.cruise_speed, MAX_AIRSPEED)

    def leg(name, u, v, alt, speed):
        return Leg(name, frame.to_map(u, v), alt, speed)

    upwind = L + rng.uniform(300.0, 2500.0)
    legs = [leg("upwind", upwind, 0.0, pattern_alt, climb)]
    if route_type == "exit_45":
        e = rng.uniform(800.0, 2000.0) / math.sqrt(2.0)
        legs.append(leg("exit", upwind + e, e, cruise_alt, climb))
    elif route_type == "crosswind_departure":
        legs.append(leg("crosswind", upwind, rng.uniform(800.0, 2000.0), cruise_alt, climb))
    elif route_type == "downwind_departure":
        legs.append(leg("crosswind", upwind, p.downwind_offset, pattern_alt, climb))
        legs.append(leg("downwind", rng.uniform(-0.5, 0.5) * L, p.downwind_offset, cruise_alt, cruise))
    legs.append(Leg("departure", dest, cruise_alt, cruise))
    start_u = L - rng.uniform(0.0, 120.0)
    start = frame.to_map(start_u, rng.normal(0.0, 8.0))
    start_alt = airport.field_elevation + rng.uniform(0.0, 120.0)
    route = Route(legs=legs, start=(start[0], start[1], start_alt), start_heading=frame.heading,
                  start_speed=climb, end_radius=ring, end_centre=(float(centre[0]), float(centre[1])))
    return route, route_type
