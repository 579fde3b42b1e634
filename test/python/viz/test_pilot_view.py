"""The pilot's view: HUD text in pilots' units, range rings around the own
aircraft, traffic labels with range and relative altitude, and deletions."""
import math

import pytest
import rospy
from geometry_msgs.msg import Point

from sorts.msg import AircraftState, Traffic
from sorts.viz.pilot_view import PilotView, compass_heading_deg, hud_text, traffic_text

FIELD = 380.0


def state(ident, x, y, z, heading=0.0, airspeed=80 * 0.514444, vertical_rate=0.0):
    return AircraftState(id=ident, role=AircraftState.ROLE_HUMAN, position=Point(x, y, z), heading=heading,
                         airspeed=airspeed, vertical_rate=vertical_rate)


def picture(t, aircraft):
    p = Traffic(aircraft=aircraft)
    p.header.stamp = rospy.Time.from_sec(t)
    p.header.frame_id = "map"
    return p


def test_compass_headings():
    assert compass_heading_deg(math.pi / 2) == 360      # north
    assert compass_heading_deg(0.0) == 90               # east (+x)
    assert compass_heading_deg(math.pi) == 270          # west: landing on 26
    assert compass_heading_deg(-math.pi / 2) == 180     # south
    assert compass_heading_deg(math.radians(-40.0)) == 130


def test_hud_in_pilots_units():
    # 1000 ft AGL over a 380 m field, 80 kt, heading west, descending 500 ft/min.
    s = state(0, 0.0, 0.0, FIELD + 304.8, heading=math.pi, vertical_rate=-500 * 0.00508)
    text = hud_text(s, FIELD)
    assert " 80 KT" in text and "HDG 270" in text
    assert "%5.0f FT MSL" % ((FIELD + 304.8) / 0.3048) in text and "1000 AGL" in text
    assert "VS  -500 FPM" in text


def test_traffic_label_range_and_relative_altitude():
    own = state(0, 0.0, 0.0, 700.0)
    above = state(3, 1852.0 * 1.5, 0.0, 700.0 + 300 * 0.3048, vertical_rate=3.0)
    below = state(4, 0.0, -926.0, 700.0 - 1200 * 0.3048, vertical_rate=-3.0)
    assert traffic_text(own, above) == "3  1.5 NM  +03 ^"
    assert traffic_text(own, below) == "4  0.5 NM  -12 v"
    assert traffic_text(own, state(5, 100.0, 0.0, 700.0)) == "5  0.1 NM  +00"


def test_markers_follow_the_own_aircraft_and_label_the_others():
    view = PilotView(0, FIELD, rings_nm=(1.0, 2.0))
    out = view.update(picture(1.0, [state(0, 100.0, 200.0, 700.0), state(7, 3000.0, 200.0, 800.0)]))
    by_ns = {}
    for m in out.markers:
        by_ns.setdefault(m.ns, []).append(m)
    assert len(by_ns["hud"]) == 1 and by_ns["hud"][0].pose.position.x == 100.0
    assert by_ns["hud"][0].pose.position.z > 700.0  # above the aircraft
    rings = by_ns["range_rings"]
    assert len(rings) == 2
    for ring, nm in zip(rings, (1.0, 2.0)):
        assert ring.pose.position.x == 100.0 and ring.pose.position.y == 200.0
        radii = [math.hypot(p.x, p.y) for p in ring.points]
        assert min(radii) == pytest.approx(nm * 1852.0) and max(radii) == pytest.approx(nm * 1852.0)
    assert [m.id for m in by_ns["traffic_label"]] == [7]
    # Aircraft 7 leaves: its label is deleted; the own aircraft leaves: all is.
    out = view.update(picture(2.0, [state(0, 150.0, 200.0, 700.0)]))
    deleted = [(m.ns, m.id) for m in out.markers if m.action == m.DELETE]
    assert deleted == [("traffic_label", 7)]
    out = view.update(picture(3.0, [state(9, 0.0, 0.0, 700.0)]))
    assert out.markers and all(m.action == m.DELETE for m in out.markers)
    assert {m.ns for m in out.markers} == {"hud", "range_rings"}
