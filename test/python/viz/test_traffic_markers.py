"""Traffic markers: one set per aircraft, trails that grow, deletes when an aircraft leaves."""
import rospy

from sorts.msg import AircraftState, Traffic
from sorts.viz.traffic_markers import TrafficMarkers


def picture(t, ids):
    msg = Traffic()
    msg.header.stamp, msg.header.frame_id = rospy.Time.from_sec(t), "map"
    for i in ids:
        a = AircraftState(id=i, role=AircraftState.ROLE_AUTONOMOUS, airspeed=40.0, heading=0.0)
        a.position.x, a.position.z = 40.0 * t + 1000.0 * i, 700.0
        msg.aircraft.append(a)
    return msg


def test_markers_per_aircraft_trails_and_deletes():
    markers = TrafficMarkers(separation=500.0)
    first = markers.update(picture(0.0, [1, 2]))
    assert sorted({(m.ns, m.id) for m in first.markers}) == sorted(
        (ns, i) for ns in ("aircraft", "separation", "label") for i in (1, 2))
    ring = [m for m in first.markers if m.ns == "separation"][0]
    assert max(abs(p.x) for p in ring.points) == 250.0  # radius d/2
    markers.update(picture(1.0, [1, 2]))
    third = markers.update(picture(2.0, [1]))
    trail = [m for m in third.markers if m.ns == "trail" and m.id == 1][0]
    assert [p.x for p in trail.points] == [1000.0, 1040.0, 1080.0]
    deleted = {(m.ns, m.id) for m in third.markers if m.action == m.DELETE}
    assert deleted == {(ns, 2) for ns in ("aircraft", "separation", "label", "trail")}
