"""One aircraft: a pilot's route as a sequence of legs, flown by a kinematic
point mass inside the motion-primitive envelope.

A route is a list of ``Leg``: fly a straight ground track from the end of the
previous leg to ``target`` at ``speed``, reaching ``altitude`` by the end (or
following a glide path to the touchdown point), or fly a 360-degree orbit.
``fly`` integrates the aircraft: airspeed along the air heading plus the wind
gives the ground velocity, and the pilot crabs into the wind so that the ground
track follows the route. Turns are coordinated (yaw rate = g tan(bank) / V)
with the pilot's bank limit, airspeed changes are acceleration-limited and
vertical rates are limited to the pilot's climb / descent rate, all within
60-120 kt, 30 degrees of bank and 1000 ft/min.

Everything here is noise-free truth; ``sorts.traffic.adsb_noise`` turns it into what a
receiver would record.
"""

import dataclasses
import math

import numpy as np

G = 9.81
KT = 0.514444                      # m/s per knot
FPM = 0.00508                      # m/s per ft/min

# The envelope of the motion-primitive library (config/primitives.yaml).
MIN_AIRSPEED = 60.0 * KT
MAX_AIRSPEED = 120.0 * KT
MAX_BANK = math.radians(30.0)
MAX_VERTICAL_RATE = 1000.0 * FPM


@dataclasses.dataclass
class PilotParams:
    """What differs from pilot to pilot (distances in m, speeds in m/s)."""
    cruise_speed: float            # en route, before the pattern
    pattern_speed: float           # downwind and crosswind
    approach_speed: float          # base and final
    climb_speed: float             # departure and go-around climb
    max_bank: float                # [rad], at most MAX_BANK
    turn_gain: float               # [1/s] how briskly heading errors are taken out
    descent_rate: float            # [m/s] en route and pattern descents
    climb_rate: float              # [m/s]
    accel: float                   # [m/s^2] airspeed change limit
    downwind_offset: float         # distance of the downwind leg from the centreline
    base_extension: float          # base leg distance past the threshold
    pattern_altitude_offset: float # [m] added to the published pattern altitude
    glide_angle: float             # [rad] final-approach path angle
    entry_leg: float               # length of the 45-degree entry leg
    end_before_threshold: float    # where the track ends (ADS-B lost near the ground), m before it


def sample_pilot(rng, airport):
    """A random pilot, centred on the airport's published pattern geometry
    (AC 90-66C: downwind 1/2 to 1 nmi, base about 45 degrees past the
    threshold), with the spread the real KBTP tracks show (downwind legs from
    0.7 to 3 km out, bases 0.4 to 3.6 km past the threshold, wider patterns
    with later bases)."""
    pat = airport.pattern
    cruise = rng.uniform(95.0, 118.0) * KT
    pattern = rng.uniform(78.0, 95.0) * KT
    approach = rng.uniform(63.0, 75.0) * KT
    offset = float(np.clip(pat.downwind_offset * rng.lognormal(0.0, 0.38), 600.0, 3200.0))
    # Turning base "about 45 degrees past the threshold" ties the base distance
    # to the downwind offset. The 13 real KBTP arrivals that fly a downwind
    # (../shared/reference) have log(base / offset) of mean -0.01 and sd 0.43:
    # on average the 45-degree rule, but 2 of 13 turn base within 15 s of
    # passing abeam the threshold (426 and 563 m past it) and some fly 1.8x.
    ratio = pat.base_extension / pat.downwind_offset
    base = float(np.clip(offset * ratio * rng.lognormal(0.0, 0.43), 350.0, 4800.0))
    # Mostly the track ends near the threshold; sometimes coverage is lost on final.
    end = rng.uniform(0.0, 150.0) if rng.random() < 0.8 else rng.uniform(150.0, 1200.0)
    return PilotParams(
        cruise_speed=cruise, pattern_speed=min(pattern, cruise), approach_speed=approach,
        climb_speed=rng.uniform(70.0, 85.0) * KT,
        max_bank=math.radians(rng.uniform(20.0, 30.0)), turn_gain=rng.uniform(0.25, 0.5),
        descent_rate=rng.uniform(400.0, 900.0) * FPM, climb_rate=rng.uniform(500.0, 1000.0) * FPM,
        accel=rng.uniform(0.4, 1.0), downwind_offset=offset, base_extension=base,
        pattern_altitude_offset=rng.normal(0.0, 25.0), glide_angle=math.radians(rng.uniform(2.75, 3.75)),
        entry_leg=rng.uniform(1200.0, 3000.0), end_before_threshold=end)


@dataclasses.dataclass
class Leg:
    """One piece of a route.

    name: the pattern phase it belongs to (a label: en route, entry, downwind,
    base, final, upwind, crosswind, departure, go-around, orbit).
    target: end point (x, y) in map [m]; None for an orbit, which is flown
    where the previous leg ended. orbit: +1 left, -1 right 360.
    glide: follow the glide path to ``touchdown`` instead of ``altitude``.
    """
    name: str
    target: tuple
    altitude: float
    speed: float
    glide: bool = False
    orbit: int = 0


@dataclasses.dataclass
class Route:
    legs: list
    start: tuple                   # (x, y, z) [m]
    start_heading: float           # [rad]
    start_speed: float             # [m/s]
    touchdown: tuple = None        # (x, y, z) glide-path aim point (arrivals)
    end_radius: float = None       # departures: stop beyond this distance from end_centre
    end_centre: tuple = None


@dataclasses.dataclass
class Flight:
    """Truth of one flight sampled at 1 Hz from ``t0`` (integer seconds)."""
    t: np.ndarray                  # (N,) s
    xyz: np.ndarray                # (N, 3) m
    airspeed: np.ndarray           # (N,) m/s, along the flight path
    heading: np.ndarray            # (N,) air heading [rad]
    bank: np.ndarray               # (N,) rad, positive left
    vertical_rate: np.ndarray      # (N,) m/s
    phase: list                    # (N,) leg name
    completed: bool                # reached the end of its route in time

    def phase_at(self, time):
        i = int(round(time - self.t[0]))
        return self.phase[min(max(i, 0), len(self.phase) - 1)]


_MAX_INTERCEPT = math.radians(60.0)


def _wrap(a):
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class _Follower:
    """The pilot's lateral and vertical guidance along a route."""

    def __init__(self, route, pilot, field_elevation):
        self.route, self.pilot, self.field = route, pilot, field_elevation
        self.legs = route.legs
        starts, point = [], route.start[:2]
        for leg in self.legs:
            starts.append(point)
            if leg.target is not None:
                point = leg.target
        self.starts = starts
        # Path length to go after each leg (for the glide path).
        lengths = [0.0 if leg.target is None else math.dist(s, leg.target)
                   for leg, s in zip(self.legs, starts)]
        self.after = [sum(lengths[i + 1:]) for i in range(len(lengths))]
        self.index = 0
        self.orbit_turned = 0.0

    def next_turn(self, i):
        """Heading change at the end of leg i (0 when it is the last)."""
        j = i + 1
        while j < len(self.legs) and self.legs[j].target is None:
            j += 1
        if j >= len(self.legs) or self.legs[i].target is None:
            return 0.0
        a, b, c = self.starts[i], self.legs[i].target, self.legs[j].target
        h1 = math.atan2(b[1] - a[1], b[0] - a[0])
        h2 = math.atan2(c[1] - b[1], c[0] - b[0])
        return _wrap(h2 - h1)


class RouteGuidance:
    """A pilot's guidance along a route, one step at a time: which leg it is
    on (switching legs as the aircraft gets there, with fly-by turns), and
    the yaw rate and vertical rate that fly it. ``fly`` integrates a whole
    route with it; ``sorts.pilot`` flies it online in the simulator."""

    def __init__(self, route, pilot, field_elevation):
        self.route, self.pilot = route, pilot
        self._f = _Follower(route, pilot, field_elevation)
        self.course, self.to_go = None, 0.0

    @property
    def index(self):
        return self._f.index

    @property
    def legs(self):
        return self._f.legs

    @property
    def leg(self):
        """The leg being flown (the last one once the route is done)."""
        return self._f.legs[min(self._f.index, len(self._f.legs) - 1)]

    def update(self, x, y, v):
        """Move on to the next leg where the aircraft is past this one's
        turn point; True when the route is done."""
        f = self._f
        self.course, self.to_go = None, 0.0
        while not _done(f, self.route, x, y) and not f.legs[f.index].orbit:
            self.course, self.to_go = _course(f, x, y, v, self.pilot)
            if self.course is not None:
                break                          # else: switched leg, guide on the new one
        return _done(f, self.route, x, y)

    def turn_rate(self, psi, v, wind, dt):
        """Yaw rate [rad/s] that flies the current leg (after ``update``)."""
        return _turn_rate(self._f, self.leg, self.course, psi, v, float(wind[0]), float(wind[1]), self.pilot, dt)

    def vertical_rate(self, x, y, z, v):
        """Vertical rate [m/s] that flies the current leg (after ``update``)."""
        return _vertical_rate(self._f, self.leg, x, y, z, v, self.to_go, self.pilot)


def fly(route, pilot, wind, field_elevation, t0=0, dt=0.5, max_time=5400.0):
    """Fly ``route`` from ``t0`` in a steady ``wind`` (wx, wy) [m/s]; a Flight at 1 Hz.

    The route ends when the last leg's target is reached (arrivals: the point
    where the track ends on final) or, for departures, when the aircraft is
    ``route.end_radius`` from ``route.end_centre``. ``completed`` is False when
    ``max_time`` ran out first.
    """
    guidance = RouteGuidance(route, pilot, field_elevation)
    wx, wy = float(wind[0]), float(wind[1])
    x, y, z = route.start
    psi, v = route.start_heading, route.start_speed
    rate, vz, bank = 0.0, 0.0, 0.0
    steps_per_sample = int(round(1.0 / dt))
    rec = {k: [] for k in ("x", "y", "z", "v", "psi", "bank", "vz", "phase")}
    completed, step, limit = False, 0, int(max_time / dt)
    while step <= limit:
        done = guidance.update(x, y, v)
        leg = guidance.leg
        if step % steps_per_sample == 0:
            for k, val in (("x", x), ("y", y), ("z", z), ("v", v), ("psi", psi),
                           ("bank", bank), ("vz", vz), ("phase", leg.name)):
                rec[k].append(val)
            if done:
                completed = True
                break
        # Past the end, fly straight on to the next whole second.
        rate = 0.0 if done else guidance.turn_rate(psi, v, (wx, wy), dt)
        bank = math.atan(rate * v / G)
        psi = _wrap(psi + rate * dt)
        # Airspeed and vertical rate.
        v += max(-pilot.accel * dt, min(pilot.accel * dt, leg.speed - v))
        vz = vz if done else guidance.vertical_rate(x, y, z, v)
        vh = math.sqrt(max(v * v - vz * vz, 1.0))
        x += (vh * math.cos(psi) + wx) * dt
        y += (vh * math.sin(psi) + wy) * dt
        z += vz * dt
        step += 1
    n = len(rec["x"])
    return Flight(t=t0 + np.arange(n, dtype=float), xyz=np.column_stack([rec["x"], rec["y"], rec["z"]]),
                  airspeed=np.array(rec["v"]), heading=np.array(rec["psi"]), bank=np.array(rec["bank"]),
                  vertical_rate=np.array(rec["vz"]), phase=rec["phase"], completed=completed)


def _turn_rate(f, leg, course, psi, v, wx, wy, pilot, dt):
    """Yaw rate [rad/s]: a 360 at the pilot's bank limit, or turning the air
    heading towards the one whose crab holds the desired ground course."""
    r_max = G * math.tan(pilot.max_bank) / v
    if leg.orbit:
        f.orbit_turned += r_max * dt
        if f.orbit_turned >= 2.0 * math.pi:
            f.index += 1
            f.orbit_turned = 0.0
        return leg.orbit * r_max
    w_perp = -wx * math.sin(course) + wy * math.cos(course)     # wind across the course, to the left
    psi_cmd = course - math.asin(max(-0.9, min(0.9, w_perp / v)))
    return max(-r_max, min(r_max, pilot.turn_gain * _wrap(psi_cmd - psi)))


def _done(f, route, x, y):
    if route.end_radius is not None:
        cx, cy = route.end_centre
        if math.hypot(x - cx, y - cy) >= route.end_radius:
            return True
    return f.index >= len(f.legs)


def _course(f, x, y, v, pilot):
    """Desired ground course on the current leg and the distance to its end;
    (None, 0) after switching to the next leg (fly-by turn anticipation)."""
    i = f.index
    leg = f.legs[i]
    ax, ay = f.starts[i]
    bx, by = leg.target
    ex, ey = bx - ax, by - ay
    length = math.hypot(ex, ey)
    if length < 1.0:
        f.index += 1
        return None, 0.0
    ex, ey = ex / length, ey / length
    along = (x - ax) * ex + (y - ay) * ey
    cross = ex * (y - ay) - ey * (x - ax)      # positive: left of the track
    to_go = length - along
    last = i == len(f.legs) - 1
    if last:
        lead = 0.0
    else:
        turn = abs(f.next_turn(i))
        radius = v * v / (G * math.tan(pilot.max_bank))
        lead = radius * min(math.tan(0.5 * min(turn, math.radians(150.0))), 1.5)
    if to_go <= lead:
        f.index += 1
        return None, 0.0
    # Cross-track correction: turn towards the track, intercepting it at up to
    # 60 degrees when more than ~400 m off.
    correction = max(-_MAX_INTERCEPT, min(_MAX_INTERCEPT, math.atan(cross / 225.0)))
    return math.atan2(ey, ex) - correction, to_go


def _vertical_rate(f, leg, x, y, z, v, to_go, pilot):
    """Climb or descend towards the leg's altitude, or hold the glide path."""
    if leg.glide and f.route.touchdown is not None:
        tx, ty, tz = f.route.touchdown
        path_to_go = to_go + f.after[f.index] + _beyond(f, tx, ty)
        target = min(tz + math.tan(pilot.glide_angle) * max(path_to_go, 0.0), leg.altitude)
        # Feed forward the glide path's sink rate, correct the error in ~5 s.
        want = (target - z) / 5.0 - (math.tan(pilot.glide_angle) * v if target < leg.altitude else 0.0)
        limit = MAX_VERTICAL_RATE
    else:
        # Pilots reach the new altitude well before the end of the leg.
        time_to_go = max(to_go / max(v, 1.0), 1.0)
        want = (leg.altitude - z) / max(min(0.5 * time_to_go, 60.0), 5.0)
        limit = pilot.climb_rate if leg.altitude > z else pilot.descent_rate
    return max(-limit, min(limit, want))


def _beyond(f, tx, ty):
    """Distance from the last leg's target on to the touchdown point (signed:
    negative when the track ends past it)."""
    lx, ly = f.legs[-1].target
    sx, sy = f.starts[-1]
    ex, ey = lx - sx, ly - sy
    n = math.hypot(ex, ey) or 1.0
    return ((tx - lx) * ex + (ty - ly) * ey) / n
