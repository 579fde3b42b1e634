"""The stabilised-approach landing from Python (sorts.maps.landing, the C++
core's definition): the real arrivals land, cut-ins do not, as in gtest."""
import glob
import math
import os

import numpy as np
import pytest

from sorts import _core
from sorts.maps import landing
from sorts.paths import reference_dir
from sorts.traffic import trajair


def glide(along):
    return along * math.tan(math.radians(3.0))


def through(kbtp, legs, speed=45.0):
    """A 1 Hz track (N, 3) through (along, cross, height) points of runway 26's final-approach frame."""
    rwy = kbtp.runways[kbtp.runway_index("26")]
    d = np.asarray(rwy.direction())
    left = np.array([-d[1], d[0]])
    pts = [np.r_[np.asarray(rwy.threshold) - a * d + c * left, kbtp.field_elevation + h] for a, c, h in legs]
    out = [pts[0]]
    carry = 0.0
    for p, q in zip(pts, pts[1:]):
        length = np.linalg.norm((q - p)[:2])
        s = speed - carry
        while s <= length:
            out.append(p + (q - p) * (s / length))
            s += speed
        carry = length - (s - speed)
    return np.array(out)


def test_a_straight_in_on_the_glide_path_lands_at_the_threshold(kbtp):
    r26 = kbtp.runway_index("26")
    track = through(kbtp, [(4000.0, 0.0, glide(4000.0)), (0.0, 0.0, 0.0), (-500.0, 0.0, 0.0)])
    k, progress, _ = landing.track_landing(kbtp, r26, track)
    assert k is not None
    along = lambda i: landing.final_coordinates(kbtp, r26, *track[i], math.pi).along
    assert along(k) <= 0.0 < along(k - 1)
    assert progress.established_since > 3800.0
    assert landing.track_landing(kbtp, kbtp.runway_index("08"), track)[0] is None


@pytest.mark.parametrize("what, legs", [
    ("30 deg intercept 400 m out", [(1900.0, 1500.0 * math.tan(math.radians(30.0)), glide(1900.0)),
                                    (400.0, 0.0, glide(400.0)), (-300.0, 0.0, 0.0)]),
    ("turn onto final over the threshold", [(0.0, 2000.0, 150.0), (0.0, 0.0, 20.0), (-300.0, 0.0, 0.0)]),
    ("pass 250 m above the field", [(5000.0, 0.0, 250.0), (-300.0, 0.0, 250.0)]),
    ("final of 300 m", [(300.0, 1500.0, glide(300.0) + 30.0), (300.0, 0.0, glide(300.0)), (-300.0, 0.0, 0.0)]),
    ("go-around", [(3000.0, 0.0, glide(3000.0)), (1000.0, 0.0, glide(1000.0)), (-300.0, 0.0, glide(1000.0) + 100.0)]),
])
def test_cut_ins_do_not_land(kbtp, what, legs):
    assert landing.track_landing(kbtp, kbtp.runway_index("26"), through(kbtp, legs))[0] is None, what


def test_one_sample_at_a_time_is_the_same_as_the_whole_track(kbtp):
    # advance_approach, as the judge feeds pictures, against first_landing over the track.
    r26 = kbtp.runway_index("26")
    track = through(kbtp, [(600.0, 1500.0, glide(600.0) + 30.0), (600.0, 0.0, glide(600.0)), (-300.0, 0.0, 0.0)])
    k, _, judged = landing.track_landing(kbtp, r26, track)
    course, climb = _core.track_course_and_climb(judged)
    p = landing.ApproachProgress()
    landed = [i for i in range(len(track)) if landing.advance_approach(kbtp, r26, p, *track[i], course[i], climb[i])]
    assert k is not None and landed[0] == k


def test_bad_input_is_refused_clearly(kbtp):
    with pytest.raises(ValueError, match="shape"):
        landing.track_landing(kbtp, 0, np.zeros((5, 2)))
    with pytest.raises(IndexError):
        landing.final_coordinates(kbtp, 9, 0.0, 0.0, 400.0, 0.0)
    assert landing.track_landing(kbtp, 0, np.full((20, 3), np.nan))[0] is None


def test_every_real_arrival_lands(kbtp):
    ref = reference_dir()
    files = sorted(glob.glob(os.path.join(ref, "trajair_paths", "arrival_*.csv"))) if ref else []
    if not files:
        pytest.skip("shared reference tracks not found (../shared/reference/trajair_paths or $SORTS_REFERENCE_DIR)")
    assert len(files) == 16
    runs = []
    for path in files:
        runway = kbtp.runway_index(os.path.basename(path)[-6:-4])
        k, progress, _ = landing.track_landing(kbtp, runway, trajair.read_csv_track(path).xyz, recorded=True)
        assert k is not None, path
        runs.append(progress.established_since)
    # Real finals: all at least the 1/4 statute mile, most much longer.
    assert min(runs) >= kbtp.landing.min_established
    assert np.median(runs) > 1000.0
