"""Track labelling: arrival / departure / other, runway and compass sector."""
import glob
import math
import os

import numpy as np
import pytest

import synthetic_traffic
from sorts.traffic import track_labels, trajair
from sorts.paths import reference_dir


def _truth_of(name):
    """(kind, runway, direction) from a reference file name."""
    parts = os.path.splitext(name)[0].split("_")
    if parts[0] == "arrival":          # arrival_from_<DIR>_to_<RWY>
        return ("arrival", parts[4], parts[2])
    return ("departure", parts[1], parts[3])  # departure_<RWY>_to_<DIR>


@pytest.fixture(scope="module")
def reference_tracks():
    ref = reference_dir()
    files = sorted(glob.glob(os.path.join(ref, "trajair_paths", "*.csv"))) if ref else []
    if not files:
        pytest.skip("shared reference tracks not found (../shared/reference/trajair_paths or $SORTS_REFERENCE_DIR)")
    return files


def test_all_reference_tracks_are_labelled_right(kbtp, reference_tracks):
    assert len(reference_tracks) == 32
    wrong = []
    for path in reference_tracks:
        label = track_labels.label_track(kbtp, trajair.read_csv_track(path))
        if label.key() != _truth_of(os.path.basename(path)):
            wrong.append((os.path.basename(path), label.key()))
    assert not wrong


def test_synthetic_pattern_tracks_are_labelled_right(kbtp):
    tracks, truth = synthetic_traffic.traffic(kbtp, per_group=1)
    labels = [track_labels.label_track(kbtp, tr).key() for tr in tracks]
    assert labels == truth


def test_time_reversed_arrival_is_a_departure_the_other_way(kbtp):
    # An arrival to 08 flown backwards takes off towards -x: runway 26, out to the north.
    tr = synthetic_traffic.fly(synthetic_traffic.arrival_waypoints(kbtp, kbtp.runway_index("08"),
                                                                  kbtp.entry_index("N")), 1,
                               np.random.default_rng(1), noise_m=0.0)
    back = trajair.Track(1, tr.t, tr.xyz[::-1].copy(), tr.wind)
    # Its roll-out reversed starts 400 m past the 08 threshold heading west, i.e. on runway 26.
    assert track_labels.label_track(kbtp, back).key() == ("departure", "26", "N")


def test_a_long_taxi_after_landing_keeps_it_an_arrival(kbtp):
    r26 = kbtp.runway_index("26")
    tr = synthetic_traffic.fly(synthetic_traffic.arrival_waypoints(kbtp, r26, kbtp.entry_index("SW")), 1,
                               np.random.default_rng(4), noise_m=2.0)
    # Five minutes at 5 m/s off the runway to the north, on the ground.
    end = tr.xyz[-1]
    taxi = end + np.outer(np.arange(1, 301) * 5.0, [0.3, 1.0, 0.0]) / np.hypot(0.3, 1.0)
    taxi[:, 2] = kbtp.field_elevation
    n = len(taxi)
    longer = trajair.Track(1, np.concatenate([tr.t, tr.t[-1] + 1 + np.arange(n)]), np.vstack([tr.xyz, taxi]),
                           np.vstack([tr.wind, np.tile(tr.wind[-1], (n, 1))]))
    assert track_labels.label_track(kbtp, longer).key() == ("arrival", "26", "SW")


def test_tracks_that_do_neither_are_other(kbtp):
    rng = np.random.default_rng(2)
    level = synthetic_traffic.fly([(-8000.0, 0.0, 900.0), (8000.0, 0.0, 900.0)], 1, rng)
    assert track_labels.label_track(kbtp, level).key() == ("other", None, None)
    # Low over the runway, but flying across it: neither lands nor departs along it.
    across = synthetic_traffic.fly([(700.0, -6000.0, 450.0), (700.0, 6000.0, 450.0)], 2, rng)
    assert track_labels.label_track(kbtp, across).kind == "other"
    one = trajair.Track(3, np.zeros(1), np.zeros((1, 3)), np.zeros((1, 2)))
    assert track_labels.label_track(kbtp, one).kind == "other"


def test_sectors_follow_the_entry_directions(kbtp):
    ref = np.asarray(kbtp.reference_point)
    for k, entry in enumerate(kbtp.entry_directions):
        for delta in (-20.0, 0.0, 20.0):
            b = entry.bearing + math.radians(delta)
            p = ref + 7000.0 * np.array([math.cos(b), math.sin(b)])
            assert track_labels.sector_of(kbtp, *p) == k


def test_ground_track_headings(kbtp):
    t = np.arange(5.0)
    xyz = np.column_stack([np.zeros(5), -50.0 * t, np.full(5, 700.0)])  # southbound
    h = track_labels.ground_track_headings(xyz, t)
    np.testing.assert_allclose(h, -math.pi / 2)
    still = np.zeros((3, 3))
    assert np.isnan(track_labels.ground_track_headings(still)).all()
