"""The airport model seen from Python, from the file and from rosparams."""
import math

import pytest
import yaml

from sorts.maps import airport
from sorts.viz.airport_markers import airport_markers
from sorts.paths import config_path


def test_file_and_rosparam_forms_agree(kbtp):
    with open(config_path("airport.yaml")) as f:
        as_rosparams = yaml.safe_load(f)["airport"]  # what `rosparam load` puts under /airport
    other = airport.from_dict(as_rosparams, "rosparam /airport")
    assert other.field_elevation == kbtp.field_elevation
    assert [r.name for r in other.runways] == [r.name for r in kbtp.runways]
    assert other.in_goal(0, -800.0, 10.0, kbtp.field_elevation + 60.0, 0.02)


def test_goal_and_boundary(kbtp):
    r26 = kbtp.runway_index("26")
    assert kbtp.in_goal(r26, 2200.0, 0.0, kbtp.field_elevation + 90.0, math.pi)
    assert not kbtp.in_goal(r26, 2200.0, 0.0, kbtp.field_elevation + 90.0, 0.0)
    assert kbtp.outside_boundary(13000.0, 0.0, 700.0)
    assert not kbtp.outside_boundary(*kbtp.spawn_point(0.5), 700.0)


def test_bad_rosparams_name_the_key(kbtp):
    with open(config_path("airport.yaml")) as f:
        values = yaml.safe_load(f)["airport"]
    values["runways"][1]["traffic"] = "sideways"
    with pytest.raises(RuntimeError, match=r"runways\[1\]\.traffic"):
        airport.from_dict(values, "rosparam /airport")
    del values["goal"]
    with pytest.raises(RuntimeError, match="airport.goal is missing"):
        airport.from_dict(values, "rosparam /airport")


def test_markers_cover_the_model(kbtp):
    markers = airport_markers(kbtp).markers
    by_ns = {}
    for m in markers:
        by_ns.setdefault(m.ns, []).append(m)
    assert len(by_ns["runway"]) == 2 and len(by_ns["goal"]) == 2
    assert {m.text for m in by_ns["runway_number"]} == {"08", "26"}
    assert len(by_ns["entry_direction"]) == 8
    assert all(m.header.frame_id == "map" for m in markers)


def test_runway_use_from_python(kbtp):
    # config/airport.yaml's runway_use, and the strip shared by 08 and 26.
    assert kbtp.runway_use.occupancy == 40.0 and kbtp.runway_use.exit_speed == 8.0
    r08, r26 = kbtp.runway_index("08"), kbtp.runway_index("26")
    assert kbtp.same_strip(r08, r26)
    assert kbtp.on_runway(r26, 700.0, 20.0) and kbtp.on_runway(r08, 700.0, 20.0)
    assert not kbtp.on_runway(r26, 700.0, 200.0) and not kbtp.on_runway(r26, 2500.0, 0.0)
    with pytest.raises(IndexError):
        kbtp.on_runway(5, 0.0, 0.0)
