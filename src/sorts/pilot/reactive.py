"""The reactive pilot model: an automated stand-in for a human pilot that
flies the traffic pattern and reacts to the traffic it sees.

It flies an arrival the way the traffic generator's pilots do
(``sorts.traffic.pattern_routes``: the entry its sector makes natural - a
45-degree entry to midfield downwind, a direct downwind, a crossing over the
field, a teardrop, a crosswind or base entry, or a straight-in -, downwind,
base and final on a glide path to the runway; its speeds and pattern size
drawn like theirs), with the generator's guidance
(``sorts.traffic.pilot_model.RouteGuidance``), but online: once per traffic
picture it answers with airspeed / bank / vertical-rate set-points.

What it sees of the traffic is ``profile.reaction_time_s`` old (the picture
of that time), and it acts on it as AC 90-66C, AIM 4-3-3 and FAR 91.113
ask (numbers in the profile, config/pilot_profiles.yaml):

* **Sequencing.** The aircraft ahead is the one nearer to touchdown along
  the airport's standard circuit (``StandardCircuit``; every aircraft near
  the field is assumed to be landing). Behind traffic going its way it flies
  no faster than that traffic. On downwind it extends the downwind until it
  is ``preferred_spacing_m`` behind (up to ``max_extension_m``) and flies one
  360 away from the runway (to the right in left traffic) when it is closer
  than ``orbit_spacing_m``; so it does on a long final (a straight-in, more
  than 2 km out).
* **Going around.** Within ``short_final_m`` with the runway occupied,
  within 2 km closer than ``go_around_spacing_m`` behind an aircraft on
  final, or when the approach ends without a landing (not stabilised): it
  sidesteps away from the pattern, climbs to pattern altitude parallel to
  the runway, turns crosswind past its end and flies the pattern again.
* **Right of way.** Traffic predicted (straight on, from the picture it saw)
  to come closer than ``conflict_distance_m`` within ``lookahead_s`` and
  150 m vertically is given way to when it has the right of way (converging
  from the right; head-on, both turn right; in the pattern while this one
  enters ahead of it), by the smallest turn that clears it, held until the
  other is behind and diverging (at least 15 s). Closer than 0.6 of that
  within 30 s it turns away whoever has the right of way. Traffic ahead
  going its way is followed, not given way to.

``compliance`` is the share of spacing and right-of-way encounters it acts
on (one seeded draw per other aircraft and kind of manoeuvre); going around for an occupied runway and
turning from an imminent collision are always done. Everything is
deterministic for a seed: the same picture sequence gives the same
commands.
"""

import collections
import dataclasses
import math

import numpy as np

from sorts.traffic import pattern_routes, pilot_model
from sorts.traffic.pilot_model import G, Leg, Route, RouteGuidance

IMMINENT_SHARE, IMMINENT_S = 0.6, 30.0   # closer than this share of conflict_distance_m this soon: turn away anyway
SHORT_FINAL_ZONE_M = 2000.0         # within this of the threshold spacing on final is a go-around, beyond it a 360
GIVE_WAY_MIN_S = 15.0              # a give-way course is held at least this long
TRAIL_M = 3000.0                    # traffic ahead the same way this close is followed at its speed
SIDESTEP_M = 600.0                  # a go-around's offset from the centreline: beyond the 500 m separation
VERTICAL_BAND_M = 150.0             # traffic farther above or below is no conflict
EXTENSION_STEP_M = 300.0            # a downwind extension, one step at a time
MIN_BASE_EXTENSION_M = 1000.0      # 1/4 statute mile of stabilised final (AC 90-66C) + the turn onto it
ENTERING_PHASES = {"en_route", "entry", "crossing", "teardrop"}
SEQUENCE_RADIUS_M = 8000.0          # traffic this close to the field is in the landing sequence
SEQUENCE_ABOVE_PATTERN_M = 600.0    # ... unless this far above pattern altitude (overflying)


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _unit(course):
    return np.array([math.cos(course), math.sin(course)])


def _closest(r, w, horizon):
    """(closest distance, time to it in [0, horizon]) of a relative position
    r moving at relative velocity w."""
    ww = float(w @ w)
    t = 0.0 if ww < 1e-6 else float(np.clip(-(r @ w) / ww, 0.0, horizon))
    return float(np.linalg.norm(r + w * t)), t


@dataclasses.dataclass(frozen=True)
class Traffic:
    """One aircraft as the pilot sees it (map frame, SI)."""
    id: int
    x: float
    y: float
    z: float
    vx: float
    vy: float
    on_runway: bool

    @classmethod
    def from_state(cls, s):
        p, v = s["position"], s.get("velocity")
        v = (0.0, 0.0) if v is None else v
        return cls(int(s["id"]), float(p[0]), float(p[1]), float(p[2]), float(v[0]), float(v[1]),
                   bool(s.get("on_runway", False)))


class StandardCircuit:
    """Distance to touchdown along a runway's standard left-traffic circuit
    (upwind from the threshold, crosswind, downwind, base, final; AC 90-66C,
    the airport's pattern numbers) from the closest point of the circuit,
    plus the distance to it: how a pilot judges who is ahead of whom. An
    aircraft over the runway or climbing out past it is on the upwind, with
    the whole circuit to go."""

    def __init__(self, airport, frame):
        pat = airport.pattern
        L, D, B = frame.length, pat.downwind_offset, pat.base_extension
        self.frame = frame
        self.points = np.array([(0.0, 0.0), (L + 600.0, 0.0), (L + 600.0, D), (-B, D), (-B, 0.0), (0.0, 0.0)])
        seg = np.diff(self.points, axis=0)
        self.lengths = np.hypot(seg[:, 0], seg[:, 1])
        self.after = np.concatenate([np.cumsum(self.lengths[::-1])[::-1][1:], [0.0]])

    def to_go(self, x, y):
        uv = np.array(self.frame.from_map(x, y))
        best = None
        for i in range(len(self.lengths)):
            a, d = self.points[i], self.points[i + 1] - self.points[i]
            s = float(np.clip(np.dot(uv - a, d) / self.lengths[i] ** 2, 0.0, 1.0))
            off = float(np.linalg.norm(a + s * d - uv))
            to_go = off + (1.0 - s) * self.lengths[i] + self.after[i]
            # The closest leg; where two are as close (a corner), the one nearer to touchdown.
            if best is None or off < best[0] - 1e-6 or (abs(off - best[0]) <= 1e-6 and to_go < best[1]):
                best = (off, to_go)
        return best[1]

    def on_final(self, x, y, course):
        """Is an aircraft at (x, y) flying `course` on this runway's final
        (the approach side of the threshold, within 300 m of the centreline
        and 45 deg of the landing heading)?"""
        u, v = self.frame.from_map(x, y)
        return u < 0.0 and abs(v) < 300.0 and abs(_wrap(course - self.frame.heading)) < math.radians(45.0)


class ReactivePilot:
    """One pilot-model aircraft. ``command(t, picture)`` once per picture."""

    def __init__(self, airport, aircraft_id, runway, profile, seed, start, route_type=None, pilot=None):
        """start: the aircraft's state dict (position, heading) where it is
        spawned; route_type: one of pattern_routes.ARRIVAL_ROUTES, or None
        to draw it as the generator's pilots do from the sector it comes from;
        pilot: its pattern geometry and speeds (pilot_model.PilotParams), or
        None to draw them as the generator does."""
        index = airport.runway_index(runway)
        if index < 0:
            raise ValueError("pilot model for aircraft %d: unknown runway %r (airport has %s)" % (
                aircraft_id, runway, [r.name for r in airport.runways]))
        self.airport, self.id, self.profile = airport, int(aircraft_id), profile
        self.frame = pattern_routes.RunwayFrame(airport, index)
        self.circuit = StandardCircuit(airport, self.frame)
        seeds = np.random.SeedSequence([int(seed) & 0x7FFFFFFF, self.id]).spawn(3)
        pilot_rng, route_rng, self.decide_rng = (np.random.default_rng(s) for s in seeds)
        # Like a generator pilot, but the route goes on to the touchdown point
        # (the generator's tracks end where ADS-B coverage did), and the base
        # turn leaves a final it can be stabilised on (the generator draws
        # bases from 350 m past the threshold, as two real tracks turn).
        drawn = pilot_model.sample_pilot(pilot_rng, airport)
        drawn = drawn if pilot is None else pilot
        self.params = dataclasses.replace(drawn, end_before_threshold=-pattern_routes.TOUCHDOWN_BEYOND_THRESHOLD,
                                          base_extension=max(drawn.base_extension, MIN_BASE_EXTENSION_M))
        self.builder = pattern_routes.ArrivalBuilder(airport, self.frame, self.params, route_rng)
        x, y, z = (float(v) for v in start["position"])
        if not all(math.isfinite(v) for v in (x, y, z)):
            raise ValueError("pilot model for aircraft %d: its start %s is not finite" % (aircraft_id, (x, y, z)))
        weights = pattern_routes.arrival_route_weights(self.frame.sector(x, y))
        names = sorted(weights)
        drawn_route = names[int(route_rng.choice(len(names), p=[weights[n] for n in names]))]
        if route_type is not None and route_type not in pattern_routes.ARRIVAL_ROUTES:
            raise ValueError("pilot model for aircraft %d: unknown route %r (one of %s)" % (
                aircraft_id, route_type, ", ".join(pattern_routes.ARRIVAL_ROUTES)))
        self.route_type = route_type or drawn_route
        route = self.builder.build((x, y), self.route_type, z)
        self.touchdown = route.touchdown
        self.guidance = RouteGuidance(route, self.params, airport.field_elevation)
        self.history = collections.deque()       # (t, [Traffic] of the others, its own Traffic) per picture
        self.events = []                         # (t, kind, text) not yet drained
        self.go_arounds = 0
        self.extension = 0.0
        self.orbited = False                     # one 360 per circuit
        self.give_way = None                     # (other id, course before, course, until t) while giving way
        self.complies = {}                       # (other id, kind) -> acts on it?
        self.follow_speed = None                 # [m/s] slowed to the traffic it follows

    # ---- what it sees ---------------------------------------------------------------
    def _seen(self, t):
        """The picture of reaction_time_s ago: (the others, its own state
        then); ([], None) before the first such picture."""
        cutoff = t - self.profile.reaction_time_s + 1e-6
        while len(self.history) > 1 and self.history[1][0] <= cutoff:
            self.history.popleft()
        if self.history and self.history[0][0] <= cutoff:
            return self.history[0][1], self.history[0][2]
        return [], None

    def _acts(self, other, kind):
        key = (other, kind)
        if key not in self.complies:
            self.complies[key] = bool(self.decide_rng.random() < self.profile.compliance)
        return self.complies[key]

    def _event(self, t, kind, text):
        self.events.append((t, kind, text))

    def drain_events(self):
        out, self.events = self.events, []
        return out

    # ---- the answer -----------------------------------------------------------------
    def command(self, t, picture):
        """(airspeed [m/s], bank [rad], vertical rate [m/s]) for the picture at
        sim time t (a list of state dicts: id, position, velocity, heading,
        airspeed, vertical_rate, on_runway), or None when its aircraft is not
        flying (on the runway, or not in the picture)."""
        own = next((s for s in picture if int(s["id"]) == self.id), None)
        if own is None or own.get("on_runway"):
            return None
        self.history.append((t, [Traffic.from_state(s) for s in picture if int(s["id"]) != self.id],
                             Traffic.from_state(own)))
        seen, then = self._seen(t)
        x, y, z = (float(v) for v in own["position"])
        psi, v = float(own["heading"]), max(float(own["airspeed"]), 1.0)
        vz_now = float(own.get("vertical_rate", 0.0))
        vel = own.get("velocity")
        vel = (v * math.cos(psi), v * math.sin(psi)) if vel is None else vel
        vh = math.sqrt(max(v * v - vz_now * vz_now, 1.0))
        wind = (float(vel[0]) - vh * math.cos(psi), float(vel[1]) - vh * math.sin(psi))
        course = math.atan2(float(vel[1]), float(vel[0]))

        done = self.guidance.update(x, y, v)
        self._react(t, x, y, z, course, vel, seen, then, done)
        self.guidance.update(x, y, v)
        leg = self.guidance.leg
        if self.give_way is not None:
            # Hold the give-way ground course, crabbing into the wind.
            want = self.give_way[2]
            w_perp = -wind[0] * math.sin(want) + wind[1] * math.cos(want)
            heading_cmd = want - math.asin(max(-0.9, min(0.9, w_perp / v)))
            r_max = G * math.tan(self.params.max_bank) / v
            rate = max(-r_max, min(r_max, self.params.turn_gain * _wrap(heading_cmd - psi)))
        else:
            rate = self.guidance.turn_rate(psi, v, wind, 1.0)
        bank = math.atan(rate * vh / G)
        speed = leg.speed if self.follow_speed is None else max(min(leg.speed, self.follow_speed),
                                                                 pilot_model.MIN_AIRSPEED)
        return speed, bank, self.guidance.vertical_rate(x, y, z, v)

    # ---- reactions ------------------------------------------------------------------
    def _react(self, t, x, y, z, course, vel, seen, then, done):
        p = self.profile
        phase = self.guidance.leg.name
        u, _ = self.frame.from_map(x, y)
        mine = self.circuit.to_go(x, y)
        occupied = [s for s in seen if s.on_runway and self.airport.on_runway(self.frame.index, s.x, s.y)]
        pattern_alt = self.airport.pattern_altitude_msl()
        ahead = [(self.circuit.to_go(s.x, s.y), s) for s in seen if not s.on_runway
                 and math.dist((s.x, s.y), self.airport.reference_point) < SEQUENCE_RADIUS_M
                 and s.z < pattern_alt + SEQUENCE_ABOVE_PATTERN_M]
        ahead = [(d, s) for d, s in ahead if d < mine]
        nearest = max(ahead, key=lambda a: a[0]) if ahead else None
        gap = mine - nearest[0] if nearest else math.inf

        # Going around.
        on_approach = phase in ("base", "final")
        if on_approach and -u <= p.short_final_m and occupied:
            return self._go_around(t, x, y, z, "the runway is occupied by aircraft %d" % occupied[0].id)
        if phase == "final" and nearest is not None and gap < p.go_around_spacing_m and -u < SHORT_FINAL_ZONE_M \
                and self.circuit.on_final(nearest[1].x, nearest[1].y, math.atan2(nearest[1].vy, nearest[1].vx)):
            return self._go_around(t, x, y, z, "%.0f m behind aircraft %d on final" % (gap, nearest[1].id))
        if done:
            return self._go_around(t, x, y, z, "not stabilised: the approach ended without a landing")

        # Farther out on a long final (a straight-in) too close behind: a 360 to make room.
        if phase == "final" and nearest is not None and -u >= SHORT_FINAL_ZONE_M and gap < p.orbit_spacing_m \
                and not self.orbited and self._acts(nearest[1].id, "orbit"):
            self._orbit(t, x, y, z, "%.0f m behind aircraft %d on a long final" % (gap, nearest[1].id), "a 360 on final")
        # Spacing on downwind.
        if phase == "downwind" and nearest is not None:
            other = nearest[1].id
            if gap < p.orbit_spacing_m and u > 0.0 and not self.orbited and self._acts(other, "orbit"):
                self._orbit(t, x, y, z, "%.0f m behind aircraft %d" % (gap, other))
            elif gap < p.preferred_spacing_m and self._at_base_turn() and self.extension < p.max_extension_m \
                    and self._acts(other, "extend"):
                self._extend(t, x, y, z, "%.0f m behind aircraft %d" % (gap, other))

        # Right of way.
        if then is not None:
            self._right_of_way(t, course, then, seen)
            self.follow_speed = self._follow_speed(course, then, seen)

    def _at_base_turn(self):
        """On the downwind leg that ends at the base turn, near its turn point."""
        g = self.guidance
        nxt = g.index + 1
        if nxt >= len(g.legs) or g.legs[nxt].name != "base":
            return False
        radius = self.params.pattern_speed ** 2 / (G * math.tan(self.params.max_bank))
        return g.to_go < radius + 150.0

    def _reroute(self, x, y, z, legs):
        route = Route(legs=legs, start=(x, y, z), start_heading=0.0, start_speed=0.0, touchdown=self.touchdown)
        self.guidance = RouteGuidance(route, self.params, self.airport.field_elevation)

    def _go_around(self, t, x, y, z, why):
        """Go around: climb away beside the runway, offset to the side away
        from the pattern (SIDESTEP_M: traffic on the runway stays clear and in
        sight, the downwind stays clear), parallel to it past the departure
        end, then crosswind over the runway's extension and the pattern again
        (AIM 4-3-3: fly the upwind, then crosswind)."""
        self.go_arounds += 1
        self.extension, self.orbited, self.give_way = 0.0, False, None
        self._event(t, "go_around", why)
        p, L = self.params, self.frame.length
        alt = self.builder.pattern_alt
        u_now, _ = self.frame.from_map(x, y)
        upwind = L + float(self.builder.rng.uniform(600.0, 1200.0))
        legs = [Leg("go_around", self.frame.to_map(u_now + SIDESTEP_M, -SIDESTEP_M), alt, p.climb_speed),
                Leg("go_around", self.frame.to_map(upwind, -SIDESTEP_M), alt, p.climb_speed),
                Leg("crosswind", self.frame.to_map(upwind, p.downwind_offset), alt, p.pattern_speed)]
        self._reroute(x, y, z, legs + self.builder.pattern_legs(L))

    def _orbit(self, t, x, y, z, why, what="a 360 on downwind"):
        g = self.guidance
        self.orbited = True
        orbit = Leg("orbit", None, g.leg.altitude, self.params.pattern_speed, orbit=-1)
        self._reroute(x, y, z, [orbit] + list(g.legs[g.index:]))
        self._event(t, "orbit", "%s: %s" % (what, why))

    def _extend(self, t, x, y, z, why):
        g = self.guidance
        legs = list(g.legs[g.index:])
        base = next(i for i, leg in enumerate(legs) if leg.name == "base")
        u_base, _ = self.frame.from_map(*legs[base].target)
        _, v_down = self.frame.from_map(*legs[base - 1].target)
        u_new = u_base - EXTENSION_STEP_M
        legs[base - 1] = dataclasses.replace(legs[base - 1], target=self.frame.to_map(u_new, v_down))
        legs[base] = dataclasses.replace(legs[base], target=self.frame.to_map(u_new, 0.0))
        self.extension += EXTENSION_STEP_M
        self._reroute(x, y, z, legs)
        if self.extension == EXTENSION_STEP_M:
            self._event(t, "extend_downwind", why)

    def _right_of_way(self, t, course, then, seen):
        """Conflicts are judged on the picture it saw (its own state then and
        the others' then), and acted on from where it is now."""
        p = self.profile
        x, y, z = then.x, then.y, then.z
        own_v = np.array([then.vx, then.vy])
        speed = max(float(np.linalg.norm(own_v)), 1.0)
        worst = None
        for s in seen:
            if s.on_runway or abs(s.z - z) > VERTICAL_BAND_M:
                continue
            r, other_v = np.array([s.x - x, s.y - y]), np.array([s.vx, s.vy])
            d, t_cpa = _closest(r, other_v - own_v, p.lookahead_s)
            if d >= p.conflict_distance_m:
                continue
            imminent = d < IMMINENT_SHARE * p.conflict_distance_m and t_cpa < IMMINENT_S
            # Entering behind one in the pattern, it follows it (the sequencing spaces them).
            yields = self._entering() and self._in_pattern(s) and \
                self.circuit.to_go(s.x, s.y) > self.circuit.to_go(x, y)
            if (imminent or (self._gives_way(course, r, own_v, s, yields)
                             and self._acts(s.id, "right_of_way"))) \
                    and (worst is None or d < worst[0]):
                worst = (d, s, r, other_v, imminent)
        if self.give_way is not None:
            other, base_course, want, until = self.give_way
            s = next((s for s in seen if s.id == other and not s.on_runway), None)
            if s is None:
                self.give_way = None
            else:
                r, other_v = np.array([s.x - x, s.y - y]), np.array([s.vx, s.vy])
                _, t_cpa = _closest(r, other_v - own_v, p.lookahead_s)
                if t >= until and t_cpa == 0.0 and float(np.linalg.norm(r)) > 0.5 * p.conflict_distance_m:
                    self.give_way = None          # passed: diverging, and clear
                else:
                    d_now, _ = _closest(r, other_v - speed * _unit(want), p.lookahead_s)
                    if d_now < p.conflict_distance_m:   # the other manoeuvred: choose again from the first course
                        want = self._escape(base_course, speed, r, other_v,
                                            d_now < IMMINENT_SHARE * p.conflict_distance_m)
                        self.give_way = (other, base_course, want, until)
        if self.give_way is None and worst is not None:
            d, s, r, other_v, imminent = worst
            self.give_way = (s.id, course, self._escape(course, speed, r, other_v, imminent), t + GIVE_WAY_MIN_S)
            self._event(t, "give_way", "turned for aircraft %d (%s, closest %.0f m predicted)" % (
                s.id, "too close" if imminent else "it has the right of way", d))

    def _follow_speed(self, course, then, seen):
        """Behind traffic going its way, closer than TRAIL_M: fly no faster
        than its ground speed less 1 m/s (a pilot does not overtake in the
        pattern); None when there is none."""
        speeds = []
        for s in seen:
            r = np.array([s.x - then.x, s.y - then.y])
            dist = float(np.linalg.norm(r))
            if s.on_runway or dist > TRAIL_M or abs(s.z - then.z) > VERTICAL_BAND_M:
                continue
            bearing = _wrap(math.atan2(r[1], r[0]) - course)
            crossing = abs(_wrap(math.atan2(s.vy, s.vx) - course))
            if abs(bearing) < math.radians(60.0) and crossing < math.radians(60.0):
                speeds.append(math.hypot(s.vx, s.vy) - 1.0)
        return min(speeds) if speeds else None

    def _escape(self, course, speed, r, other_v, imminent):
        """The ground course to give way on: the smallest turn after which
        the other, flying on, passes at least conflict_distance_m away (else
        the one that keeps it farthest). Head-on, only right turns (FAR
        91.113(e): both alter course to the right) unless a collision is
        imminent; otherwise either way, the right first at equal turns."""
        bearing = _wrap(math.atan2(r[1], r[0]) - course)
        crossing = abs(_wrap(math.atan2(other_v[1], other_v[0]) - course))
        head_on = abs(bearing) < math.radians(20.0) and crossing > math.radians(160.0)
        best = None
        for degrees in (30.0, 60.0, 90.0, 120.0, 150.0):
            for turn in ((-1.0,) if head_on and not imminent else (-1.0, 1.0)):
                c = _wrap(course + turn * math.radians(degrees))
                d, _ = _closest(r, other_v - speed * _unit(c), self.profile.lookahead_s)
                if d >= self.profile.conflict_distance_m:
                    return c
                if best is None or d > best[0]:
                    best = (d, c)
        return best[1]

    def _entering(self):
        return self.guidance.leg.name in ENTERING_PHASES

    def _in_pattern(self, other):
        """Is the other aircraft flying the pattern (downwind, base or final
        of this runway, at about pattern altitude or below)? Judged from where
        it is, as a pilot would."""
        u, v = self.frame.from_map(other.x, other.y)
        pat = self.airport.pattern
        if other.z > self.airport.pattern_altitude_msl() + VERTICAL_BAND_M:
            return False
        on_downwind = -pat.base_extension - 1500.0 < u < self.frame.length + 500.0 and \
            abs(v - pat.downwind_offset) < 0.5 * pat.downwind_offset
        on_base_or_final = -pat.base_extension - 1500.0 < u < 0.0 and -300.0 < v < pat.downwind_offset
        return on_downwind or on_base_or_final

    @staticmethod
    def _gives_way(course, r, own_v, other, yields):
        """FAR 91.113: does this aircraft give way to `other` (relative
        position r)? `yields`: it is entering the pattern ahead of one flying
        it (AC 90-66C: aircraft entering give way to those in the pattern);
        otherwise
        converging: the one on the right has the right of way; head-on: both
        alter right. Ahead of it the same way, it does not overtake but
        follows at its speed (the overtaking rule does not arise) and the
        sequencing spaces them."""
        bearing = _wrap(math.atan2(r[1], r[0]) - course)            # + left, - right
        crossing = abs(_wrap(math.atan2(other.vy, other.vx) - course))
        if abs(bearing) < math.radians(60.0) and crossing < math.radians(60.0):
            return False    # ahead, the same way: it follows, at its speed (_follow_speed), spaced by sequencing
        if yields:
            return True
        if abs(bearing) < math.radians(20.0) and crossing > math.radians(160.0):
            return True                                             # head-on
        if -math.radians(112.5) < bearing < 0.0:
            return True                                             # it is on the right
        return False
