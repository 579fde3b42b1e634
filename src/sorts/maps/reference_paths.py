"""Reference paths (the paper's tau_R), built from traffic data.

For every (entry direction, runway) an arrival path and for every (runway,
exit direction) a departure path: the tracks of one group (labelled by
``sorts.traffic.track_labels``) are resampled at uniform arc length and trimmed to
the part the planner flies (arrivals from the last inbound crossing of the
spawn ring to the last sample in the runway's goal region; departures up to
the first outbound crossing of the spawn ring), the group's **medoid** (the
track with the least mean distance to the others, point by point at equal
shares of their way) is picked,
smoothed, resampled and written to a CSV file that the C++ core loads
(``sorts._core.ReferencePathSet``; format in the README):

    # comment lines
    kind,runway,direction,index,x_m,y_m,z_m
    arrival,08,N,0,-34.0,8753.0,731.5
    ...

All distances are 3D Euclidean, in metres, z MSL.
"""

import collections
import logging
import math

import numpy as np

from sorts import _core
from sorts.traffic import track_labels, trajair

log = logging.getLogger("sorts.maps.reference_paths")

HEADER = "kind,runway,direction,index,x_m,y_m,z_m"
STEP_M = 50.0                 # arc-length spacing of the stored paths
SMOOTH_SIGMA_M = 100.0        # Gaussian smoothing along the path
MAX_TRACKS_PER_GROUP = 200    # reservoir kept per group while reading a folder
MEDOID_POINTS = 100           # points per track in the medoid distances (2 % of the way apart)

KINDS = (track_labels.ARRIVAL, track_labels.DEPARTURE)


def arc_length(xyz):
    """Cumulative 3D arc length [m] of a polyline (N, 3), starting at 0."""
    xyz = np.asarray(xyz, dtype=float)
    if len(xyz) == 0:
        return np.zeros(0)
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(xyz, axis=0), axis=1))])


def resample(xyz, step=STEP_M):
    """The polyline resampled at uniform arc length ``step`` (end point kept,
    so the last spacing may be shorter). Repeated points are dropped first."""
    xyz = np.asarray(xyz, dtype=float)
    keep = np.concatenate([[True], np.linalg.norm(np.diff(xyz, axis=0), axis=1) > 1e-9])
    xyz = xyz[keep]
    s = arc_length(xyz)
    if len(xyz) < 2 or s[-1] <= 0.0:
        return xyz[:1].copy()
    targets = np.arange(0.0, s[-1], step)
    if s[-1] - targets[-1] > 1e-6:
        targets = np.append(targets, s[-1])
    return _at_arc_lengths(xyz, s, targets)


def _at_arc_lengths(xyz, s, targets):
    """The polyline's points at arc lengths `targets` (s: its cumulative arc length)."""
    return np.column_stack([np.interp(targets, s, xyz[:, k]) for k in range(3)])


def smooth(xyz, sigma_samples):
    """Gaussian smoothing along a uniformly sampled polyline. The ends are
    padded by point reflection (2 p_0 - p_k), which keeps both end points and
    straight legs exactly where they are."""
    xyz = np.asarray(xyz, dtype=float)
    if sigma_samples <= 0 or len(xyz) < 3:
        return xyz.copy()
    half = int(math.ceil(3.0 * sigma_samples))
    half = min(half, len(xyz) - 1)
    k = np.arange(-half, half + 1)
    w = np.exp(-0.5 * (k / sigma_samples) ** 2)
    w /= w.sum()
    head = 2.0 * xyz[0] - xyz[half:0:-1]
    tail = 2.0 * xyz[-1] - xyz[-2:-half - 2:-1]
    padded = np.concatenate([head, xyz, tail])
    return np.column_stack([np.convolve(padded[:, j], w, mode="valid") for j in range(3)])


def closest_distances(points, path):
    """Distance [m] of each point (P, 3) to the polyline ``path`` (M, 3):
    exact point-to-segment, as the C++ ``closest_point``."""
    points = np.atleast_2d(np.asarray(points, dtype=float))
    path = np.asarray(path, dtype=float)
    a, b = path[:-1], path[1:]
    ab = b - a
    len2 = np.einsum("ij,ij->i", ab, ab)
    rel = points[:, None, :] - a[None, :, :]
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(len2 > 0, np.einsum("pij,ij->pi", rel, ab) / np.where(len2 > 0, len2, 1.0), 0.0)
    u = np.clip(u, 0.0, 1.0)
    d = rel - u[:, :, None] * ab[None, :, :]
    return np.sqrt(np.einsum("pij,pij->pi", d, d).min(axis=1))


def mean_closest_distance(path, trajectory):
    """Mean closest-point distance of a (3, N) trajectory to a (M, 3) path:
    the Python twin of ``ReferencePath.mean_closest_distance``."""
    trajectory = np.asarray(trajectory, dtype=float)
    if trajectory.shape[1] == 0:
        return 0.0
    return float(closest_distances(trajectory.T, path).mean())


def aligned_points(xyz, n=MEDOID_POINTS):
    """n points of a polyline at equal shares of its 3D arc length (ends
    kept): the i-th point of two tracks is where each has flown i / (n - 1)
    of its way."""
    xyz = np.asarray(xyz, dtype=float)
    s = arc_length(xyz)
    return _at_arc_lengths(xyz, s, np.linspace(0.0, s[-1], n))


def medoid(tracks, points=MEDOID_POINTS):
    """Index of the track with the least mean distance to the others, where
    the distance of two tracks is the mean distance between their points at
    equal shares of their way (``aligned_points``).

    Why in step and not closest point: a track that flies an extra circuit,
    a 360 or a go-around passes close to every variant of the others, so by
    closest-point distance it looks central (such tracks were the medoids of
    4 of the 16 arrival groups, up to twice the group's median length, and
    the planner followed them round their loops). In step, its points fall
    behind the others' from the loop on, and the typical way is picked."""
    n = len(tracks)
    if n <= 2:
        return 0
    a = np.stack([aligned_points(t, points) for t in tracks])  # (n, points, 3)
    cost = np.array([np.linalg.norm(a - a[i], axis=2).mean(axis=1).sum() for i in range(n)])
    return int(np.argmin(cost))


def _headings(xyz):
    """Ground-track heading of each vertex of a polyline (forward differences,
    the last vertex takes the last segment's)."""
    d = np.diff(xyz[:, :2], axis=0)
    h = np.arctan2(d[:, 1], d[:, 0])
    return np.append(h, h[-1]) if len(h) else np.zeros(len(xyz))


def in_goal_mask(airport, runway, xyz):
    """Which vertices lie in the runway's goal region, aligned (``airport.in_goal``
    with the polyline's own ground-track heading)."""
    h = _headings(xyz)
    return np.array([airport.in_goal(runway, p[0], p[1], p[2], hh) for p, hh in zip(xyz, h)], dtype=bool)


def _radius(airport, xyz):
    return np.hypot(*(np.asarray(xyz)[:, :2] - np.asarray(airport.reference_point)).T)


def trim_arrival(airport, runway, xyz):
    """The part of an arrival the planner flies: from its last inbound crossing
    of the spawn ring (when it starts outside) to its last vertex in the
    runway's goal region (when it has one). Returns the trimmed polyline."""
    r = _radius(airport, xyz)
    start = 0
    outside = np.nonzero(r > airport.spawn_ring_radius)[0]
    if len(outside) and outside[-1] + 1 < len(xyz):
        start = outside[-1]  # last vertex outside; the next is inside the ring
    goal = np.nonzero(in_goal_mask(airport, runway, xyz))[0]
    end = goal[-1] if len(goal) and goal[-1] > start else len(xyz) - 1
    return xyz[start:end + 1]


def trim_departure(airport, xyz):
    """A departure up to (and including) its first vertex beyond the spawn ring."""
    outside = np.nonzero(_radius(airport, xyz) > airport.spawn_ring_radius)[0]
    return xyz[:outside[0] + 1] if len(outside) else xyz


def _prepare(airport, label, track, step):
    """A labelled track resampled and trimmed, or None when too short."""
    xyz = resample(track.xyz, step)
    if len(xyz) < 2:
        return None
    if label.kind == track_labels.ARRIVAL:
        xyz = trim_arrival(airport, airport.runway_index(label.runway), xyz)
    else:
        xyz = trim_departure(airport, xyz)
    return xyz if len(xyz) >= 2 else None


class TrackGroups:
    """Labelled tracks grouped by (kind, runway, direction), at most
    ``max_per_group`` kept per group by reservoir sampling, so a large
    folder streams through in bounded memory."""

    def __init__(self, airport, step=STEP_M, max_per_group=MAX_TRACKS_PER_GROUP, seed=0):
        self.airport, self.step, self.max_per_group = airport, step, max_per_group
        self.rng = np.random.default_rng(seed)
        self.groups = collections.defaultdict(list)
        self.seen = collections.Counter()
        self.labels = collections.Counter()   # (kind, runway, direction) -> tracks, for the report

    def add(self, track):
        """Label a track and keep it when it belongs to a reference-path group."""
        label = track_labels.label_track(self.airport, track)
        self.labels[label.key()] += 1
        if label.kind not in KINDS or label.direction is None:
            return label
        xyz = _prepare(self.airport, label, track, self.step)
        if xyz is None:
            return label
        key = label.key()
        self.seen[key] += 1
        group = self.groups[key]
        if len(group) < self.max_per_group:
            group.append(xyz)
        else:
            j = self.rng.integers(self.seen[key])
            if j < self.max_per_group:
                group[j] = xyz
        return label


def build_paths(airport, groups, step=STEP_M, sigma_m=SMOOTH_SIGMA_M):
    """{(kind, runway, direction): (M, 3) path} from ``TrackGroups.groups``."""
    paths = {}
    for key in sorted(groups):
        tracks = groups[key]
        best = tracks[medoid(tracks)]
        path = resample(smooth(best, sigma_m / step), step)
        if key[0] == track_labels.ARRIVAL:
            # Smoothing moves the end a little: end again at the last aligned goal vertex.
            path = trim_arrival(airport, airport.runway_index(key[1]), path)
        if len(path) >= 2:
            paths[key] = path
    return paths


def build_from_tracks(airport, tracks, **kwargs):
    """Reference paths from an iterable of ``trajair.Track``."""
    groups = TrackGroups(airport)
    for tr in tracks:
        groups.add(tr)
    return build_paths(airport, groups.groups, **kwargs), groups


def build_from_folder(airport, folder, report=None, **kwargs):
    """Reference paths from a TrajAir folder (``trajair.iter_folder``, lenient)."""
    groups = TrackGroups(airport)
    for scene in trajair.iter_folder(folder, strict=False, report=report):
        for tr in scene.tracks.values():
            groups.add(tr)
    return build_paths(airport, groups.groups, **kwargs), groups


def _order(airport):
    """Sort key for path keys: kind, runway index, direction index."""
    return lambda key: (KINDS.index(key[0]), airport.runway_index(key[1]), airport.entry_index(key[2]))


def write_csv(paths, path, airport, source=""):
    """Write paths in the reference-path CSV format (see the module docstring)."""
    with open(path, "w") as out:
        out.write("# SoRTS reference paths (tau_R), built by `sorts refpaths build`%s.\n"
                  % ((" from " + source) if source else ""))
        out.write("# One row per vertex; rows of one path are contiguous, index 0, 1, 2, ...\n")
        out.write("# kind: arrival (entry direction -> runway) or departure (runway -> exit direction);\n")
        out.write("# x_m, y_m, z_m: map frame [m] (origin runway 08 threshold, x along the runway, z MSL).\n")
        out.write(HEADER + "\n")
        for key in sorted(paths, key=_order(airport)):
            kind, runway, direction = key
            for i, p in enumerate(paths[key]):
                out.write("%s,%s,%s,%d,%.3f,%.3f,%.3f\n" % (kind, runway, direction, i, p[0], p[1], p[2]))


def load(path, airport):
    """The C++ ``ReferencePathSet`` of a file (raises RuntimeError naming file:line)."""
    return _core.ReferencePathSet.load(path, airport)


def lookup(paths, airport, kind, runway, direction):
    """The C++ ``ReferencePath`` for names, e.g. ("arrival", "08", "N"), or None."""
    return paths.find(getattr(_core.PathKind, kind), airport.runway_index(runway), airport.entry_index(direction))


def downwind_mask(airport, runway, xyz, min_offset=500.0, max_offset=3000.0, tolerance_deg=20.0):
    """Which vertices fly a downwind: opposite to the landing direction within
    ``tolerance_deg``, between ``min_offset`` and ``max_offset`` from the
    extended centreline (either side) and abeam the runway (give or take 1 km:
    a downwind is flown abeam the runway; manoeuvring farther out is not a
    downwind). Returns (mask, signed lateral offsets, positive on the runway's
    pattern side)."""
    rwy = airport.runways[runway]
    d, n = np.asarray(rwy.direction()), np.asarray(rwy.pattern_normal())
    rel = np.asarray(xyz)[:, :2] - np.asarray(rwy.threshold)
    along, lateral = rel @ d, rel @ n
    h = _headings(np.asarray(xyz))
    opposite = np.abs(track_labels.wrap(h - rwy.landing_heading - np.pi)) <= math.radians(tolerance_deg)
    mask = opposite & (np.abs(lateral) >= min_offset) & (np.abs(lateral) <= max_offset) \
        & (along >= -1000.0) & (along <= rwy.length + 1000.0)
    return mask, lateral


def downwind_offsets(airport, runway, xyz, **kwargs):
    """Signed lateral offsets [m] of the vertices that fly a downwind (see downwind_mask)."""
    mask, lateral = downwind_mask(airport, runway, xyz, **kwargs)
    return lateral[mask]


def as_dict(paths, airport):
    """{(kind, runway, direction): (M, 3) points} of a loaded ``ReferencePathSet``."""
    out = {}
    for p in paths.paths:
        key = (p.kind.name, airport.runways[p.runway].name, airport.entry_directions[p.direction].name)
        out[key] = np.asarray(p.points).T.copy()
    return out
