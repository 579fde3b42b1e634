"""Reference paths: the builder on hand-made and (when present) real tracks,
the CSV format, and the C++ loader and distances seen from Python."""
import glob
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import synthetic_traffic
from sorts import _core
from sorts.maps import reference_paths as rp
from sorts.traffic import track_labels, trajair
from sorts.paths import reference_dir


@pytest.fixture(scope="module")
def synthetic_folder(kbtp, tmp_path_factory):
    tracks, _ = synthetic_traffic.traffic(kbtp, per_group=3)
    return synthetic_traffic.write_scenes(tracks, tmp_path_factory.mktemp("synthetic"))


@pytest.fixture(scope="module")
def reference_folder(tmp_path_factory):
    ref = reference_dir()
    files = sorted(glob.glob(os.path.join(ref, "trajair_paths", "*.csv"))) if ref else []
    if not files:
        pytest.skip("shared reference tracks not found (../shared/reference/trajair_paths or $SORTS_REFERENCE_DIR)")
    folder = tmp_path_factory.mktemp("reference_scenes")
    for i, path in enumerate(files):
        tr = trajair.read_csv_track(path, aircraft_id=i)
        trajair.write_scene(trajair.Scene("ref%02d" % i, {i: tr}), str(folder / ("ref%02d.txt" % i)))
    return folder


def _build(kbtp, folder, tmp_path, name):
    """Run the CLI builder; return the loaded C++ set and the file."""
    out = tmp_path / name
    run = subprocess.run([sys.executable, "-m", "sorts.cli", "refpaths", "build", "--tracks", str(folder),
                          "--out", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    assert "wrote 32 reference paths" in run.stdout
    return rp.load(str(out), kbtp), out


def _check_paths(kbtp, paths, ring_tolerance):
    """Every path: arrivals start near the spawn ring in their sector, end in
    the goal region aligned, and fly their downwind on the pattern side;
    departures start near the runway and end out in their sector."""
    assert len(paths) == 2 * len(kbtp.runways) * len(kbtp.entry_directions)
    ref = np.asarray(kbtp.reference_point)
    for kind in ("arrival", "departure"):
        for r, rwy in enumerate(kbtp.runways):
            for k, entry in enumerate(kbtp.entry_directions):
                path = paths.find(getattr(_core.PathKind, kind), r, k)
                assert path is not None, (kind, rwy.name, entry.name)
                xyz = np.asarray(path.points).T
                radius = np.hypot(*(xyz[:, :2] - ref).T)
                step = np.linalg.norm(np.diff(xyz, axis=0), axis=1)
                assert step.max() <= rp.STEP_M + 0.01  # mm rounding in the file
                if kind == "arrival":
                    assert abs(radius[0] - kbtp.spawn_ring_radius) <= ring_tolerance, (rwy.name, entry.name)
                    assert track_labels.sector_of(kbtp, *xyz[0, :2]) == k
                    end_heading = math.atan2(*(xyz[-1, :2] - xyz[-2, :2])[::-1])
                    assert kbtp.in_goal(r, *xyz[-1], end_heading), (rwy.name, entry.name)
                    assert (rp.downwind_offsets(kbtp, r, xyz) > 0).all(), (rwy.name, entry.name)
                else:
                    along = (xyz[0, :2] - np.asarray(rwy.threshold)) @ np.asarray(rwy.direction())
                    assert -500.0 <= along <= rwy.length + 500.0
                    assert xyz[0, 2] - kbtp.field_elevation < 300.0
                    assert radius[-1] >= 0.75 * kbtp.spawn_ring_radius
                    assert track_labels.sector_of(kbtp, *xyz[-1, :2]) == k


def test_builder_on_synthetic_pattern_traffic(kbtp, synthetic_folder, tmp_path):
    paths, _ = _build(kbtp, synthetic_folder, tmp_path, "paths.csv")
    _check_paths(kbtp, paths, ring_tolerance=2 * rp.STEP_M)
    # The synthetic arrivals fly the model's pattern: the 08 arrival from the
    # north passes within a few tens of metres of its downwind midpoint.
    legs = kbtp.pattern_legs(kbtp.runway_index("08"))
    arrival = rp.lookup(paths, kbtp, "arrival", "08", "N")
    assert arrival.distance(*legs.downwind_entry, kbtp.pattern_altitude_msl()) < 60.0


def test_builder_on_the_reference_tracks(kbtp, reference_folder, tmp_path):
    paths, _ = _build(kbtp, reference_folder, tmp_path, "paths.csv")
    # The real arrivals begin about 9 km out, inside the 10 km ring.
    _check_paths(kbtp, paths, ring_tolerance=2000.0)


def test_medoid_is_the_central_track():
    base = np.column_stack([np.linspace(0, 5000, 101), np.zeros(101), np.full(101, 700.0)])
    group = [base + [0, dy, 0] for dy in (0.0, 40.0, 80.0, 2500.0)]
    assert rp.medoid(group) == 1
    many = [base + [0, dy, 0] for dy in np.linspace(-500, 500, 61)]
    assert rp.medoid(many) == 30


def _with_a_360(track, at, radius=400.0):
    """The track with a full left circle of `radius` flown at vertex `at`."""
    a = np.linspace(0.0, 2.0 * np.pi, 64)[1:-1]
    p = track[at]
    circle = np.column_stack([p[0] + radius * np.sin(a), p[1] + radius * (1.0 - np.cos(a)), np.full(len(a), p[2])])
    return np.concatenate([track[:at + 1], circle, track[at + 1:]])


def test_medoid_is_not_a_track_that_flies_a_loop():
    # Pilots on one way, 30 m apart; the two in the middle fly a 360 on the
    # way (as generated pilots do when they make room). Point by point they
    # fall behind the others from the circle on, so a plain track is the
    # medoid, the one nearest the middle of the plain ones, and not the
    # middle track itself.
    base = np.column_stack([np.linspace(0, 8000, 161), np.zeros(161), np.full(161, 700.0)])
    group = [base + [0, dy, 0] for dy in (-90.0, -60.0, -30.0, 0.0, 30.0, 60.0, 90.0)]
    group[3] = _with_a_360(group[3], 60)
    group[4] = _with_a_360(group[4], 80)
    assert rp.medoid(group) == 2


def test_medoid_is_not_a_track_that_flies_an_extra_circuit():
    # Three pilots turn onto the last leg early (the short way), three late
    # (the long way); a seventh flies the long way, then the short way's
    # last leg out and back (a go-around). By closest-point distance, the
    # builder's measure before, it lies near every other track and is the
    # medoid; point by point it falls behind them, and the middle short way is.
    def way(points, dy=0.0):
        return rp.resample(np.array([[x, y + dy, 700.0] for x, y in points]), 50.0)
    short = [(0, 0), (3000, 0), (3000, 3000)]
    long_way = [(0, 0), (5000, 0), (5000, 3000), (3000, 3000)]
    group = [way(short, dy) for dy in (-40.0, 0.0, 40.0)] + [way(long_way, dy) for dy in (-40.0, 0.0, 40.0)]
    group.append(way(long_way + [(3000, 0), (3000, 3000)]))
    closest = [np.mean([0.5 * (rp.closest_distances(a, b).mean() + rp.closest_distances(b, a).mean())
                        for j, b in enumerate(group) if j != i]) for i, a in enumerate(group)]
    assert int(np.argmin(closest)) == 6   # the case's premise
    assert rp.medoid(group) == 1


def test_resample_and_smooth_keep_the_ends():
    xyz = np.array([[0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [100.0, 130.0, 0.0]])
    out = rp.resample(xyz, 50.0)
    np.testing.assert_allclose(out[0], xyz[0])
    np.testing.assert_allclose(out[-1], xyz[-1])
    np.testing.assert_allclose(np.linalg.norm(np.diff(out, axis=0), axis=1)[:-1], 50.0)
    s = rp.smooth(out, 2.0)
    np.testing.assert_allclose(s[[0, -1]], out[[0, -1]], atol=1e-9)
    line = rp.resample(np.array([[0.0, 0, 0], [1000.0, 0, 0]]), 50.0)
    np.testing.assert_allclose(rp.smooth(line, 2.0), line, atol=1e-9)  # straight legs stay put


def test_python_and_cpp_distances_agree(kbtp, synthetic_folder, tmp_path):
    paths, _ = _build(kbtp, synthetic_folder, tmp_path, "paths.csv")
    rng = np.random.default_rng(3)
    for path in paths.paths:
        xyz = np.asarray(path.points).T
        pts = xyz[rng.integers(len(xyz), size=20)] + rng.normal(0, 300.0, (20, 3))
        py = rp.closest_distances(pts, xyz)
        cpp = np.array([path.distance(*p) for p in pts])
        np.testing.assert_allclose(cpp, py, rtol=1e-9, atol=1e-6)
        traj = pts.T.copy()
        assert path.mean_closest_distance(traj) == pytest.approx(rp.mean_closest_distance(xyz, traj), rel=1e-9)
        np.testing.assert_allclose(path.arc_length, rp.arc_length(xyz), rtol=1e-12, atol=1e-9)


def test_a_primitive_flown_along_the_path_scores_low(kbtp, library, synthetic_folder, tmp_path):
    paths, _ = _build(kbtp, synthetic_folder, tmp_path, "paths.csv")
    path = rp.lookup(paths, kbtp, "arrival", "26", "W")
    xyz = np.asarray(path.points).T
    heading = math.atan2(*(xyz[11, :2] - xyz[10, :2])[::-1])
    fan, _ = library.place_all(*xyz[10], heading)
    closest = np.array([path.mean_closest_distance(t) for t in fan])
    aligned = np.array([path.mean_aligned_distance(t) for t in fan])
    assert closest.min() < 30.0 and aligned.min() < 60.0
    assert (aligned >= closest - 1e-9).all()  # walking in step is never closer than the closest point
    # Flying the opposite way is close point by point but far in step.
    back, _ = library.place_all(*xyz[10], heading + math.pi)
    assert min(path.mean_aligned_distance(t) for t in back) > 300.0


def test_written_file_is_the_documented_format(kbtp, tmp_path):
    paths = {("arrival", "08", "N"): np.array([[0.0, 1000.0, 700.0], [0.0, 0.0, 400.0]]),
             ("departure", "26", "W"): np.array([[0.0, 0.0, 380.0], [-500.0, 0.0, 450.0], [-900.0, 0.0, 500.0]])}
    out = tmp_path / "p.csv"
    rp.write_csv(paths, str(out), kbtp)
    rows = [line for line in out.read_text().splitlines() if not line.startswith("#")]
    assert rows[0] == rp.HEADER
    assert rows[1] == "arrival,08,N,0,0.000,1000.000,700.000"
    assert rows[-1] == "departure,26,W,2,-900.000,0.000,500.000"
    loaded = rp.load(str(out), kbtp)
    assert len(loaded) == 2
    back = rp.as_dict(loaded, kbtp)
    for key in paths:
        np.testing.assert_allclose(back[key], paths[key])
    assert rp.lookup(loaded, kbtp, "arrival", "26", "N") is None


def test_malformed_file_names_file_and_line(kbtp, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# c\n%s\narrival,08,N,0,1,2,3\narrival,08,N,1,1,two,3\n" % rp.HEADER)
    with pytest.raises(RuntimeError, match=r"bad\.csv:4: y_m 'two' is not a number"):
        rp.load(str(bad), kbtp)
    run = subprocess.run([sys.executable, "-m", "sorts.cli", "refpaths", "show", "--paths", str(bad),
                          "--out", str(tmp_path / "p.png")], capture_output=True, text=True)
    assert run.returncode == 1 and "bad.csv:4" in run.stderr


def test_build_without_usable_tracks_fails_cleanly(kbtp, tmp_path):
    rng = np.random.default_rng(0)
    folder = synthetic_traffic.write_scenes(
        [synthetic_traffic.fly([(-8000.0, 0.0, 900.0), (8000.0, 0.0, 900.0)], 1, rng)], tmp_path / "over")
    run = subprocess.run([sys.executable, "-m", "sorts.cli", "refpaths", "build", "--tracks", str(folder),
                          "--out", str(tmp_path / "p.csv")], capture_output=True, text=True)
    assert run.returncode == 1 and "no arrival or departure tracks" in run.stderr
    assert not (tmp_path / "p.csv").exists()
