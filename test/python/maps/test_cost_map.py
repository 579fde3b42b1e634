"""The cost map: builder, the binary format, Python vs C++ lookup, and the CLI."""
import math
import subprocess
import sys

import numpy as np
import pytest

import synthetic_traffic
from sorts.maps import cost_map
from sorts.traffic import trajair


@pytest.fixture(scope="module")
def traffic(kbtp):
    tracks, truth = synthetic_traffic.traffic(kbtp, per_group=2)
    return tracks


@pytest.fixture(scope="module")
def built(kbtp, traffic, tmp_path_factory):
    cm, builder = cost_map.build_from_tracks(kbtp, traffic)
    path = tmp_path_factory.mktemp("costmap") / "cost_map.bin"
    cost_map.write(cm, str(path))
    return cm, builder, path


def test_builder_counts_and_normalises(kbtp, traffic, built):
    cm, builder, _ = built
    n_wind, n_heading, n_alt, ny, nx = cm.values.shape
    assert (nx, ny) == (240, 240) and n_heading == 8 and n_wind == 2
    assert n_alt == len(cost_map.BAND_EDGES_AGL_M) - 1
    assert cm.origin_x == pytest.approx(kbtp.reference_point[0] - 12000.0)
    assert builder.samples == builder.counts.sum() > 0.9 * sum(len(t) for t in traffic)
    assert cm.values.max() == 255 and cm.clip_count >= 1.0
    # All synthetic tracks fly with wind_x = +3 m/s: the wind_x < 0 slice is empty.
    assert cm.values[0].max() == 0 and cm.values[1].max() == 255


def test_traffic_pattern_shows_in_the_map(kbtp, built):
    cm = built[0]
    r08 = kbtp.runway_index("08")
    legs = kbtp.pattern_legs(r08)
    mid = (np.asarray(legs.crosswind_end) + np.asarray(legs.base_start)) / 2.0
    tpa = kbtp.pattern_altitude_msl()
    # 08's downwind (north of the runway) is flown towards -x: heading pi.
    on = cost_map.lookup(cm, mid[0], mid[1], tpa, math.pi, 3.0)
    wrong_way = cost_map.lookup(cm, mid[0], mid[1], tpa, 0.0, 3.0)
    far = cost_map.lookup(cm, mid[0], mid[1] + 3000.0, tpa, math.pi, 3.0)
    assert on > 0.0 and wrong_way == 0.0 and far == 0.0


def test_python_and_cpp_lookups_agree(kbtp, built):
    cm, _, path = built
    cpp = cost_map.load(str(path))
    rng = np.random.default_rng(5)
    n = 20000
    # Random points over and beyond the grid and the bands, any heading, both wind signs.
    x = rng.uniform(-14000, 15000, n)
    y = rng.uniform(-14000, 14000, n)
    z = rng.uniform(kbtp.field_elevation - 400, kbtp.field_elevation + 1800, n)
    h = rng.uniform(-10, 10, n)
    w = rng.normal(0, 3, n)
    # And points on the traffic itself, so that non-zero cells are compared too.
    tr = synthetic_traffic.traffic(kbtp, per_group=1, seed=9)[0]
    on = np.concatenate([t.xyz for t in tr])
    x, y, z = np.concatenate([x, on[:, 0]]), np.concatenate([y, on[:, 1]]), np.concatenate([z, on[:, 2]])
    h = np.concatenate([h, rng.uniform(-math.pi, math.pi, len(on))])
    w = np.concatenate([w, np.full(len(on), 3.0)])
    py = cost_map.lookup(cm, x, y, z, h, w)
    many = cpp.lookup_many(x, y, z, h, w)
    np.testing.assert_array_equal(many, py)
    assert (py > 0).sum() > 100
    for i in range(0, len(x), 997):
        assert cpp.lookup(x[i], y[i], z[i], h[i], w[i]) == py[i]
        assert cpp.cell_index(x[i], y[i], z[i], h[i], w[i]) == cost_map.cell_indices(cm, x[i], y[i], z[i], h[i], w[i])
    # The file read back with numpy is the map that was written.
    back = cost_map.read(str(path))
    np.testing.assert_array_equal(back.values, cm.values)
    np.testing.assert_array_equal(back.band_edges_agl, cpp.band_edges_agl)
    assert (cpp.nx, cpp.ny, cpp.num_altitude_bands) == (cm.values.shape[4], cm.values.shape[3], cm.values.shape[2])


def test_outside_and_nan_look_up_as_zero(kbtp, built):
    cm, _, path = built
    cpp = cost_map.load(str(path))
    nan = float("nan")
    fe = kbtp.field_elevation
    for args in ((nan, 0, fe + 300, 0, 1), (0, nan, fe + 300, 0, 1), (0, 0, nan, 0, 1), (0, 0, fe + 300, nan, 1),
                 (0, 0, fe + 300, 0, nan), (0, 0, fe + 300, float("inf"), 1), (50000, 0, fe + 300, 0, 1),
                 (0, 0, fe + 5000, 0, 1), (0, 0, fe - 1000, 0, 1)):
        assert cpp.lookup(*args) == 0.0
        assert cost_map.lookup(cm, *args) == 0.0


def test_bad_files_are_named(tmp_path, built):
    _, _, path = built
    data = path.read_bytes()
    bad = tmp_path / "bad.bin"
    bad.write_bytes(data[:-1])
    # A truncated (compressed) payload: both readers name the file and the offset.
    with pytest.raises(RuntimeError, match=r"bad\.bin: byte \d+: compressed values do not inflate"):
        cost_map.load(str(bad))
    with pytest.raises(ValueError, match=r"bad\.bin: byte \d+: corrupt compressed values"):
        cost_map.read(str(bad))
    bad.write_bytes(b"NOTACOSTMAP" + data[11:])
    with pytest.raises(RuntimeError, match=r"bad\.bin: byte 0: not a cost-map file"):
        cost_map.load(str(bad))


def test_builder_rejects_bad_band_edges(kbtp):
    with pytest.raises(ValueError, match="strictly increasing"):
        cost_map.CostMapBuilder(kbtp, band_edges_agl=(0.0, 100.0, 100.0))


def test_cli_build_and_show(kbtp, tmp_path):
    rng = np.random.default_rng(0)
    r26 = kbtp.runway_index("26")
    tracks = [synthetic_traffic.fly(synthetic_traffic.arrival_waypoints(kbtp, r26, k), k, rng)
              for k in range(len(kbtp.entry_directions))]
    folder = synthetic_traffic.write_scenes(tracks, tmp_path / "scenes")
    out = tmp_path / "cm.bin"
    run = subprocess.run([sys.executable, "-m", "sorts.cli", "costmap", "build", "--tracks", str(folder),
                          "--out", str(out), "--cell-size", "200", "--band-edges=-200,200,400,2000"],
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    cpp = cost_map.load(str(out))
    assert (cpp.nx, cpp.num_altitude_bands, cpp.cell_size) == (120, 3, 200.0)
    run = subprocess.run([sys.executable, "-m", "sorts.cli", "costmap", "show", "--map", str(out),
                          "--out", str(tmp_path / "png")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    pngs = sorted(p.name for p in (tmp_path / "png").iterdir())
    assert len(pngs) == 3 * 8 and "band2_heading7.png" in pngs
    assert (tmp_path / "png" / "band0_heading0.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
