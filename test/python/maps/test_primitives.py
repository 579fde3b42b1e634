"""The primitive library seen from Python: the same numbers as the C++ core,
the published text format, and agreement with the paper's library."""
import subprocess
import sys

import numpy as np
import pytest

from sorts.maps import primitives


def test_python_sees_the_core_library(library):
    assert library.size == 252 and library.samples == 20
    body = library.body_trajectories()
    assert body.shape == (252, 3, 20)
    t = library.sample_times()
    # Straight and level at 120 kt covers 120 kt x 20 s.
    i = library.id(3, 4, 3)
    s = library.spec(i)
    assert s.bank == 0.0 and s.vertical_rate == 0.0
    assert body[i, 0, -1] == pytest.approx(s.airspeed * t[-1])


def test_place_all_is_the_placed_library(library):
    fan, end_headings = library.place_all(100.0, -200.0, 700.0, 1.0)
    assert fan.shape == (252, 3, 20)
    for i in (0, 77, 251):
        np.testing.assert_allclose(fan[i], library.place(i, 100.0, -200.0, 700.0, 1.0), atol=1e-9)
        assert end_headings[i] == pytest.approx(library.end_pose(i, 100.0, -200.0, 700.0, 1.0)[3])


def test_names_are_unique_and_readable(library):
    names = [primitives.primitive_name(library.spec(i)) for i in range(library.size)]
    assert len(set(names)) == library.size
    assert primitives.primitive_name(library.spec(library.id(1, 4, 3))) == "straight_level_80kt"
    assert primitives.primitive_name(library.spec(library.id(0, 8, 6))) == "left30_climb1000_60kt"


def test_export_round_trips(library, tmp_path):
    lib_path, index_path = tmp_path / "lib.txt", tmp_path / "index.txt"
    primitives.write_library_text(library, str(lib_path), str(index_path))
    params, traj, names = primitives.read_library_text(str(lib_path), str(index_path))
    assert traj.shape == (252, 3, 20)
    np.testing.assert_array_equal(traj, library.body_trajectories())
    assert primitives.compare(library, str(lib_path), str(index_path))["max_difference_m"] == 0.0


def test_paper_order_is_the_published_files_order(library, tmp_path):
    order = primitives.paper_order(library)
    assert sorted(i for i, _ in order) == list(range(library.size))      # a permutation of ours
    specs = [library.spec(i) for i, _ in order]
    # Straight and level at 60, 80, 100, 120 kt first; then straight climbs and descents.
    assert [round(s.airspeed * 3600 / 1852) for s in specs[:4]] == [60, 80, 100, 120]
    assert all(s.bank == 0 and s.vertical_rate == 0 for s in specs[:4])
    assert order[4][1] == "climb" and order[5][1] == "descent" and specs[5].vertical_rate < 0
    # 28: the first turn, 60 kt, -15 deg, level, named as published.
    assert order[28][1] == "left_turn_shallow" and round(np.degrees(specs[28].bank)) == -15
    assert specs[28].vertical_rate == 0 and round(specs[28].airspeed * 3600 / 1852) == 60
    assert order[156][1] == "left_des_shallow" and specs[156].vertical_rate < 0
    lib_path, index_path = tmp_path / "lib.txt", tmp_path / "index.txt"
    primitives.write_library_text(library, str(lib_path), str(index_path), order="paper")
    assert primitives.compare(library, str(lib_path), str(index_path))["max_difference_m"] == 0.0
    with pytest.raises(ValueError, match="unknown order"):
        primitives.write_library_text(library, str(lib_path), order="alphabetical")


def test_paper_order_lines_up_with_the_published_files(library, reference_primitives, tmp_path):
    lib_path, index_path = tmp_path / "lib.txt", tmp_path / "index.txt"
    primitives.write_library_text(library, str(lib_path), str(index_path), order="paper")
    ref_lib, ref_index = reference_primitives
    mine, theirs = index_path.read_text().split("\n"), open(ref_index).read().split("\n")
    mine, theirs = [m.split() for m in mine if m], [t.split() for t in theirs if t]
    assert len(mine) == len(theirs) == 252
    for m, t in zip(mine, theirs):
        assert m[0] == t[0]
        np.testing.assert_allclose([float(v) for v in m[1:4]], [float(v) for v in t[1:4]], atol=1e-3)
    headers = lambda path: [line for k, line in enumerate(open(path).read().split("\n")) if k % 4 == 0 and line]
    assert headers(lib_path) == headers(ref_lib)          # ids and names, line for line
    _, ours, _ = primitives.read_library_text(str(lib_path), str(index_path))
    _, published, _ = primitives.read_library_text(ref_lib, ref_index)
    assert np.abs(ours - published).max() < 1.0           # sample by sample, in the same order


def test_agrees_with_the_published_library(library, reference_primitives):
    result = primitives.compare(library, *reference_primitives)
    print("largest difference to the published library: %.3f m" % result["max_difference_m"])
    assert result["primitives"] == 252
    assert result["max_difference_m"] < 1.0


def test_cli_export_writes_the_text_format(tmp_path):
    out = tmp_path / "lib.txt"
    run = subprocess.run([sys.executable, "-m", "sorts.cli", "primitives", "export", str(out),
                          "--index", str(tmp_path / "index.txt")], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    lines = out.read_text().splitlines()
    assert len(lines) == 4 * 252
    assert lines[0].split()[0] == "0" and len(lines[1].split()) == 20


def test_malformed_library_file_is_refused(tmp_path):
    (tmp_path / "index.txt").write_text("0 30.0 0.0 0 0 0\n")
    (tmp_path / "lib.txt").write_text("0 straight\n0 1 2\n")
    with pytest.raises(ValueError, match="expected 4 per primitive"):
        primitives.read_library_text(str(tmp_path / "lib.txt"), str(tmp_path / "index.txt"))


def test_bad_primitive_config_names_the_key(tmp_path):
    bad = tmp_path / "p.yaml"
    bad.write_text("primitives:\n  airspeeds_kt: [60, oops]\n")
    with pytest.raises(RuntimeError, match=r"airspeeds_kt\[1\]"):
        primitives.load_library(str(bad))
