"""The committed default artefacts (config/reference_paths.csv and
config/cost_map.bin, rebuilt by `make artefacts`) load in C++ and Python,
agree, and describe left-traffic patterns at KBTP."""
import math

import numpy as np
import pytest

from sorts.maps import cost_map, reference_paths as rp
from sorts.paths import config_path
from test_reference_paths import _check_paths


@pytest.fixture(scope="module")
def default_paths(kbtp):
    return rp.load(config_path("reference_paths.csv"), kbtp)


def test_default_reference_paths_fly_the_pattern(kbtp, default_paths):
    _check_paths(kbtp, default_paths, ring_tolerance=2 * rp.STEP_M)


def test_default_arrival_paths_fly_no_loop(kbtp, default_paths):
    # A reference that turns through a full circle holds a loop (a 360, an
    # extra circuit, a go-around), and the planner's p_r leads the ego round
    # it: the closest-point medoid picked such tracks for 4 of 16 groups.
    for r, rwy in enumerate(kbtp.runways):
        for k, entry in enumerate(kbtp.entry_directions):
            xyz = np.asarray(rp.lookup(default_paths, kbtp, "arrival", rwy.name, entry.name).points).T
            d = np.diff(xyz[:, :2], axis=0)
            heading = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
            assert math.degrees(heading.max() - heading.min()) < 360.0, (rwy.name, entry.name)


def test_default_reference_paths_agree_between_cpp_and_python(kbtp, default_paths):
    # The documented CSV read with plain Python, against what the C++ loader holds.
    rows = {}
    with open(config_path("reference_paths.csv")) as f:
        lines = [line for line in f if line.strip() and not line.startswith("#")]
    assert lines[0].strip() == "kind,runway,direction,index,x_m,y_m,z_m"
    for line in lines[1:]:
        kind, runway, direction, index, x, y, z = line.strip().split(",")
        rows.setdefault((kind, runway, direction), []).append((int(index), float(x), float(y), float(z)))
    assert len(rows) == 32
    for (kind, runway, direction), vertices in rows.items():
        assert [v[0] for v in vertices] == list(range(len(vertices)))
        path = rp.lookup(default_paths, kbtp, kind, runway, direction)
        np.testing.assert_array_equal(np.asarray(path.points).T, np.array([v[1:] for v in vertices]))


def test_default_cost_map_agrees_and_shows_the_pattern(kbtp):
    cpp = cost_map.load(config_path("cost_map.bin"))
    cm = cost_map.read(config_path("cost_map.bin"))
    rng = np.random.default_rng(3)
    n = 5000
    pts = [rng.uniform(-12000, 13500, n), rng.uniform(-12000, 12000, n),
           kbtp.field_elevation + rng.uniform(-300, 1700, n), rng.uniform(-4, 4, n), rng.choice([-1.0, 1.0], n)]
    python = cost_map.lookup(cm, *pts)
    cxx = np.array([cpp.lookup(*(float(p[i]) for p in pts)) for i in range(n)])
    np.testing.assert_array_equal(python, cxx)
    # Runway 08 (wind_x < 0) downwind: north of the field, pattern altitude, heading west.
    legs = kbtp.pattern_legs(kbtp.runway_index("08"))
    downwind = cpp.lookup(legs.downwind_entry[0], legs.downwind_entry[1], kbtp.pattern_altitude_msl(), math.pi, -1.0)
    wrong_way = cpp.lookup(legs.downwind_entry[0], legs.downwind_entry[1], kbtp.pattern_altitude_msl(), 0.0, -1.0)
    assert downwind > 0.5 > wrong_way
