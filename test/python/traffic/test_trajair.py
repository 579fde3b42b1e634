"""TrajAir I/O: exact round trips, strict errors that name file and line, and
a lenient folder reader that skips empty files and counts what it dropped."""
import os

import numpy as np
import pytest

from sorts.traffic import trajair
from sorts.paths import reference_dir


def write(path, text):
    path.write_text(text)
    return str(path)


GOOD = ("0 1 0.1234 -0.5 0.7 3.2 -1.1\n"
        "0 2 1.0 2.0 0.8 3.2 -1.1\n"
        "1 1 0.15 -0.49 0.69 3.2 -1.1\n"
        "1 2 1.01 2.0 0.8 3.2 -1.1\n")


def test_reader_returns_si_tracks(tmp_path):
    scene = trajair.read_scene(write(tmp_path / "s.txt", GOOD))
    assert scene.name == "s" and sorted(scene.tracks) == [1, 2]
    tr = scene.tracks[1]
    np.testing.assert_allclose(tr.t, [0.0, 1.0])
    np.testing.assert_allclose(tr.xyz[0], [123.4, -500.0, 700.0])
    np.testing.assert_allclose(tr.wind[1], [3.2, -1.1])


def test_writer_round_trips_exactly(tmp_path):
    rng = np.random.default_rng(7)
    tracks = {}
    for ident in (3, 11):
        n = 50
        tracks[ident] = trajair.Track(ident, np.arange(n, dtype=float) + 100,
                                      rng.uniform(-9000, 9000, (n, 3)) * [1, 1, 0.05] + [0, 0, 700],
                                      rng.normal(0, 4, (n, 2)))
    scene = trajair.Scene("random", tracks)
    trajair.write_scene(scene, str(tmp_path / "a.txt"))
    again = trajair.read_scene(str(tmp_path / "a.txt"))
    for ident, tr in tracks.items():
        # Bit for bit, including the km <-> m conversion.
        assert np.array_equal(again.tracks[ident].xyz, tr.xyz)
        assert np.array_equal(again.tracks[ident].wind, tr.wind)
        assert np.array_equal(again.tracks[ident].t, tr.t)
    trajair.write_scene(again, str(tmp_path / "b.txt"))
    assert (tmp_path / "a.txt").read_text() == (tmp_path / "b.txt").read_text()


def test_writing_a_read_file_reproduces_its_rows(tmp_path):
    scene = trajair.read_scene(write(tmp_path / "s.txt", GOOD))
    trajair.write_scene(scene, str(tmp_path / "out.txt"))
    assert (tmp_path / "out.txt").read_text() == GOOD


@pytest.mark.parametrize("row, reason", [
    ("2 1 0.1 0.1 0.7 0\n", "expected 7 columns"),
    ("2 1 0.1 abc 0.7 0 0\n", "non-numeric"),
    ("2 1 0.1 nan 0.7 0 0\n", "NaN"),
    ("0 1 0.1 0.1 0.7 0 0\n", "time goes backwards"),
    ("2 1 100.0 0.1 0.7 0 0\n", "from the airport"),
    ("2 1.5 0.1 0.1 0.7 0 0\n", "aircraft id"),
    ("1 1 0.2 0.1 0.7 0 0\n", "two rows for frame"),
])
def test_malformed_rows_name_file_and_line(tmp_path, row, reason):
    path = write(tmp_path / "bad.txt", "1 1 0.1 0.1 0.7 0 0\n" + row)
    with pytest.raises(trajair.TrajAirFormatError, match=reason) as err:
        trajair.read_scene(path)
    assert err.value.line == 2 and err.value.path == path
    assert "bad.txt:2:" in str(err.value)


def test_folder_reader_skips_empty_files_and_counts_drops(tmp_path, caplog):
    write(tmp_path / "a.txt", GOOD)
    write(tmp_path / "empty.txt", "")
    write(tmp_path / "mixed.txt", "0 1 0.1 0.1 0.7 0 0\n1 1 nan 0.1 0.7 0 0\n"
                                  "2 1 0.1 0.1\n3 1 200 0 0.7 0 0\n4 1 0.2 0.1 0.7 0 0\n")
    report = trajair.ReadReport()
    scenes = list(trajair.iter_folder(str(tmp_path), report=report))
    assert [s.name for s in scenes] == ["a", "mixed"]
    assert len(scenes[1].tracks[1]) == 2
    assert report.empty_files == 1 and report.files == 3 and report.rows == 6
    assert report.dropped == {"NaN or infinite value": 1, "wrong column count": 1, "position out of range": 1}
    assert "empty.txt: empty file" in caplog.text
    assert "dropped: 1 NaN or infinite value" in report.summary()
    with pytest.raises(trajair.TrajAirFormatError):
        list(trajair.iter_folder(str(tmp_path), strict=True))


def test_folder_reader_streams_files_one_at_a_time(tmp_path):
    for i in range(5):
        write(tmp_path / ("s%d.txt" % i), GOOD)
    it = trajair.iter_folder(str(tmp_path))
    first = next(it)  # a generator: the rest is not read yet
    assert first.name == "s0" and len(list(it)) == 4


def test_empty_folder_is_an_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="no TrajAir scene files"):
        list(trajair.iter_folder(str(tmp_path)))


def test_reference_csv_tracks_load_in_si():
    ref = reference_dir()
    path = ref and os.path.join(ref, "trajair_paths", "arrival_from_E_to_26.csv")
    if not path or not os.path.isfile(path):
        pytest.skip("shared reference tracks not found")
    tr = trajair.read_csv_track(path)
    assert len(tr) > 100
    assert tr.xyz[0, 0] == pytest.approx(8974.265)     # starts ~9 km east
    assert abs(tr.xyz[-1, 0] - 1470.0) < 100.0         # ends at the 26 threshold
