"""Hand-made traffic for the map tests: pattern-shaped tracks built from the
airport model's own pattern legs (always available, unlike the shared
reference tracks), flown at 1 Hz with a little noise."""
import math

import numpy as np

from sorts.traffic import trajair

SPEED_MPS = 45.0


def fly(waypoints, ident, rng, speed=SPEED_MPS, noise_m=5.0, wind=(3.0, -1.0), t0=0.0):
    """A Track through 3D waypoints at constant speed, one sample a second."""
    w = np.asarray(waypoints, dtype=float)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(w, axis=0), axis=1))])
    ts = np.arange(0.0, s[-1], speed)
    xyz = np.column_stack([np.interp(ts, s, w[:, k]) for k in range(3)])
    xyz += rng.normal(0.0, noise_m, xyz.shape) * np.array([1.0, 1.0, 0.5])
    n = len(xyz)
    return trajair.Track(ident, t0 + np.arange(n, dtype=float), xyz, np.tile(np.asarray(wind, float), (n, 1)))


def _ring(airport, bearing, radius):
    return np.asarray(airport.reference_point) + radius * np.array([math.cos(bearing), math.sin(bearing)])


def arrival_waypoints(airport, runway, direction, offset=0.0):
    """Spawn ring (just outside it) -> 45-degree entry -> downwind -> base ->
    final -> threshold -> a short roll-out; ``offset`` [m] shifts the pattern
    sideways (wider pattern) to make a group of different tracks."""
    legs = airport.pattern_legs(runway)
    rwy = airport.runways[runway]
    n = np.asarray(rwy.pattern_normal())
    d = np.asarray(rwy.direction())
    field, tpa = airport.field_elevation, airport.pattern_altitude_msl()
    start = _ring(airport, airport.entry_directions[direction].bearing, airport.spawn_ring_radius + 800.0)
    pts = [
        (start, tpa + 300.0),
        (np.asarray(legs.entry_start) + offset * n, tpa),
        (np.asarray(legs.downwind_entry) + offset * n, tpa),
        (np.asarray(legs.base_start) + offset * n - offset * d, tpa - 50.0),
        (np.asarray(legs.final_start) - offset * d, field + 180.0),
        (np.asarray(legs.threshold), field + 15.0),
        (np.asarray(legs.threshold) + 400.0 * d, field),
    ]
    return [(p[0], p[1], z) for p, z in pts]


def departure_waypoints(airport, runway, direction, offset=0.0):
    """Take-off roll from the threshold, climb-out along the runway, then
    straight out to beyond the spawn ring in the exit direction."""
    rwy = airport.runways[runway]
    d = np.asarray(rwy.direction())
    field = airport.field_elevation
    thr = np.asarray(rwy.threshold)
    out = _ring(airport, airport.entry_directions[direction].bearing + offset / airport.spawn_ring_radius,
                airport.spawn_ring_radius + 1500.0)
    pts = [(thr + 300.0 * d, field), (thr + rwy.length * d, field + 60.0),
           (thr + (rwy.length + 1800.0) * d, field + 300.0), (out, field + 900.0)]
    return [(p[0], p[1], z) for p, z in pts]


def traffic(airport, per_group=3, seed=0, spread=150.0):
    """Tracks for every (kind, runway, direction): ``per_group`` of each, their
    patterns ``spread`` m apart, plus one overflight. Returns (tracks, truth)
    with truth[i] = (kind, runway name, direction name) or ("other", None, None)."""
    rng = np.random.default_rng(seed)
    tracks, truth = [], []
    ident = 0
    for kind, make in (("arrival", arrival_waypoints), ("departure", departure_waypoints)):
        for r, rwy in enumerate(airport.runways):
            for k, entry in enumerate(airport.entry_directions):
                for j in range(per_group):
                    offset = spread * (j - (per_group - 1) / 2.0)
                    tracks.append(fly(make(airport, r, k, offset), ident, rng))
                    truth.append((kind, rwy.name, entry.name))
                    ident += 1
    over = [(-11000.0, 3000.0, 1800.0), (11000.0, 2500.0, 1800.0)]
    tracks.append(fly(over, ident, rng))
    truth.append(("other", None, None))
    return tracks, truth


def write_scenes(tracks, folder, per_scene=8):
    """Write tracks as TrajAir scene files, a few aircraft per file."""
    folder.mkdir(parents=True, exist_ok=True)
    for i in range(0, len(tracks), per_scene):
        chunk = tracks[i:i + per_scene]
        trajair.write_scene(trajair.Scene("scene%03d" % i, {tr.aircraft_id: tr for tr in chunk}),
                            str(folder / ("scene%03d.txt" % i)))
    return folder
