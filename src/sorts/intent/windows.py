"""Windows of traffic for training and evaluation.

A window is one aircraft at one instant "now": its last ``history`` samples
(1 Hz, map frame), the histories of its ``k`` nearest other aircraft at that
instant, its goal code, the wind, and its next ``horizon`` samples (the
target). Tracks are first put on a whole-second grid (linear interpolation
over ADS-B drop-outs and gaps, as a receiver's track would be smoothed), and
a window whose history reaches before the track's start is padded by
repeating the oldest sample (``frames.fit_history`` does the same to short
service requests), provided at least ``min_history`` real samples exist.
"""

import dataclasses
import os

import numpy as np

from sorts.traffic import trajair
from sorts.intent import goals as goal_codes

MAX_GAP_S = 12.0          # longer gaps than any the generator makes: such a track is split there


@dataclasses.dataclass
class Windows:
    ego: np.ndarray          # (N, T, 3) float32
    others: np.ndarray       # (N, k, T, 3)
    other_mask: np.ndarray   # (N, k) bool
    goal: np.ndarray         # (N,) int64
    wind: np.ndarray         # (N, 2)
    future: np.ndarray       # (N, H, 3)

    def __len__(self):
        return len(self.goal)

    @staticmethod
    def concatenate(parts, history, horizon, k):
        parts = [p for p in parts if len(p)]
        if not parts:
            return Windows(np.zeros((0, history, 3), np.float32), np.zeros((0, k, history, 3), np.float32),
                           np.zeros((0, k), bool), np.zeros(0, np.int64), np.zeros((0, 2), np.float32),
                           np.zeros((0, horizon, 3), np.float32))
        return Windows(*(np.concatenate([getattr(p, f.name) for p in parts])
                         for f in dataclasses.fields(Windows)))


@dataclasses.dataclass
class GridTrack:
    t0: int                  # first whole second
    xyz: np.ndarray          # (n, 3), one row per second from t0
    wind: np.ndarray         # (n, 2)
    goal: int

    @property
    def t1(self):
        return self.t0 + len(self.xyz) - 1


def to_grid(track, goal):
    """Whole-second pieces of a Track (split at gaps over MAX_GAP_S)."""
    t = np.asarray(track.t, float)
    if len(t) < 2:
        return []
    cuts = np.flatnonzero(np.diff(t) > MAX_GAP_S) + 1
    pieces = []
    for idx in np.split(np.arange(len(t)), cuts):
        if len(idx) < 2:
            continue
        ts = t[idx]
        grid = np.arange(np.ceil(ts[0]), np.floor(ts[-1]) + 1)
        if len(grid) < 2:
            continue
        xyz = np.stack([np.interp(grid, ts, track.xyz[idx, a]) for a in range(3)], axis=1)
        wind = np.stack([np.interp(grid, ts, track.wind[idx, a]) for a in range(2)], axis=1)
        pieces.append(GridTrack(int(grid[0]), xyz, wind, int(goal)))
    return pieces


def _histories(track, frames, history):
    """(n, history, 3) samples of track at frames-history+1 .. frames, clamped to its span."""
    offsets = np.arange(-history + 1, 1)
    idx = np.clip(frames[:, None] + offsets[None, :] - track.t0, 0, len(track.xyz) - 1)
    return track.xyz[idx]


def cut_windows(grid_tracks, history, horizon, k, stride, min_history=4, offset=0):
    """Windows of every track of one scene (a list of GridTrack), one every
    ``stride`` seconds starting ``offset`` into each track."""
    parts = []
    for i, tr in enumerate(grid_tracks):
        first = tr.t0 + min_history - 1 + offset
        last = tr.t1 - horizon
        if last < first:
            continue
        frames = np.arange(first, last + 1, stride)
        ego = _histories(tr, frames, history)
        fut_idx = frames[:, None] + np.arange(1, horizon + 1)[None, :] - tr.t0
        future = tr.xyz[fut_idx]
        n = len(frames)
        cand, cand_valid, cand_dist = [], [], []
        for j, other in enumerate(grid_tracks):
            if j == i:
                continue
            valid = (frames >= other.t0) & (frames <= other.t1)
            if not valid.any():
                continue
            h = _histories(other, frames, history)
            cand.append(h)
            cand_valid.append(valid)
            cand_dist.append(np.where(valid, np.linalg.norm(h[:, -1, :2] - ego[:, -1, :2], axis=1), np.inf))
        others = np.zeros((n, k, history, 3))
        mask = np.zeros((n, k), bool)
        if cand and k:
            cand = np.stack(cand, axis=1)                       # (n, m, T, 3)
            dist = np.stack(cand_dist, axis=1)                  # (n, m)
            order = np.argsort(dist, axis=1)[:, :k]
            take = np.take_along_axis(dist, order, axis=1)
            sel = np.take_along_axis(cand, order[:, :, None, None], axis=1)
            m = sel.shape[1]
            others[:, :m] = sel
            mask[:, :m] = np.isfinite(take)
        wind = tr.wind[frames - tr.t0]
        parts.append(Windows(ego.astype(np.float32), others.astype(np.float32), mask,
                             np.full(n, tr.goal, np.int64), wind.astype(np.float32), future.astype(np.float32)))
    return Windows.concatenate(parts, history, horizon, k)


def scene_goals(airport, scene, manifest_aircraft=None):
    """Goal code per aircraft id: from the manifest's labels when given (the
    generator's truth), else from the track's geometry (``track_labels``)."""
    from sorts.traffic import track_labels

    out = {}
    by_id = {a["id"]: a for a in (manifest_aircraft or [])}
    for ident, tr in scene.tracks.items():
        if ident in by_id:
            a = by_id[ident]
            out[ident] = goal_codes.goal_code(a.get("kind"), a.get("runway"), a.get("direction"))
        else:
            lab = track_labels.label_track(airport, tr)
            out[ident] = goal_codes.goal_code(lab.kind, lab.runway, lab.direction)
    return out


def scene_windows(airport, scene, history, horizon, k, stride, manifest_aircraft=None, use_labels=True,
                  offset=0):
    goal_of = scene_goals(airport, scene, manifest_aircraft) if use_labels else {}
    grid = []
    for ident, tr in scene.tracks.items():
        grid.extend(to_grid(tr, goal_of.get(ident, goal_codes.UNKNOWN)))
    return cut_windows(grid, history, horizon, k, stride, offset=offset)


def load_manifest(folder):
    """{relative scene path (split/scene.txt): aircraft labels} of a generated
    data set, or {} when the folder has no manifest (real TrajAir data)."""
    import json

    for candidate in (folder, os.path.dirname(os.path.normpath(folder))):
        path = os.path.join(candidate, "manifest.json")
        if os.path.isfile(path):
            with open(path) as f:
                m = json.load(f)
            base = os.path.relpath(os.path.normpath(folder), candidate)
            return {os.path.normpath(os.path.join(candidate, s["file"])): s.get("aircraft", [])
                    for s in m.get("scenes", [])}, base
    return {}, None


def folder_windows(airport, folder, history, horizon, k, stride, progress=None):
    """All windows of a TrajAir folder (goals from its manifest, else track_labels)."""
    manifest, _ = load_manifest(folder)
    parts = []
    files = trajair.scene_files(folder)
    if not files:
        raise FileNotFoundError("%s: no TrajAir scene files (*.txt)" % folder)
    for path in files:
        if os.path.getsize(path) == 0:
            continue
        scene = trajair.read_scene(path, strict=False)
        if not scene.tracks:
            continue
        labels = manifest.get(os.path.normpath(path))
        parts.append(scene_windows(airport, scene, history, horizon, k, stride, labels))
        if progress:
            progress.update(1)
    return Windows.concatenate(parts, history, horizon, k)


def csv_windows(airport, folder, history, horizon, k, stride):
    """Windows of the CSV reference tracks in a folder (single aircraft, no wind;
    goal from the file name, else from track_labels). Returns (windows, files)."""
    import glob

    from sorts.traffic import track_labels

    files = sorted(glob.glob(os.path.join(folder, "*.csv")))
    if not files:
        raise FileNotFoundError("%s: no CSV tracks (*.csv)" % folder)
    parts = []
    for path in files:
        tr = trajair.read_csv_track(path)
        goal = goal_codes.goal_from_filename(path)
        if goal is None:
            lab = track_labels.label_track(airport, tr)
            goal = goal_codes.goal_code(lab.kind, lab.runway, lab.direction)
        parts.append(cut_windows(to_grid(tr, goal), history, horizon, k, stride))
    return Windows.concatenate(parts, history, horizon, k), files
