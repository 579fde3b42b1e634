"""What a pilot flying one aircraft sees in rviz besides the airport and the
traffic: a HUD text over the aircraft (airspeed kt, altitude ft MSL and AGL,
heading, vertical speed), range rings around it, and for every other
aircraft a traffic label with its range and relative altitude (as a TCAS or
ADS-B traffic display writes it: "+03" is 300 ft above). ``PilotView.update``
is a pure function of a traffic picture, testable without a ROS master;
rviz/pilot.rviz follows the aircraft with a third-person camera."""

import math

from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from sorts.sim.flight_dynamics import FPM, KT

FT = 0.3048   # [m]
NM = 1852.0   # [m]
HUD_COLOR = ColorRGBA(0.3, 1.0, 0.3, 1.0)      # the green of head-up displays
RING_COLOR = ColorRGBA(0.3, 1.0, 0.3, 0.5)
TRAFFIC_COLOR = ColorRGBA(1.0, 1.0, 1.0, 1.0)


def compass_heading_deg(heading):
    """Map heading (rad, counter-clockwise from +x) to a compass heading in
    degrees, 1..360, as pilots read it, taking the map frame's +x (along
    runway 08) as 090 and +y as 360: the airport frame is aligned with the
    runway, so this is the runway-relative heading, not true or magnetic."""
    deg = (90.0 - math.degrees(heading)) % 360.0
    deg = round(deg) % 360
    return 360 if deg == 0 else deg


def hud_text(state, field_elevation):
    """The HUD's lines for one sorts/AircraftState."""
    agl = (state.position.z - field_elevation) / FT
    return "%3.0f KT   HDG %03d\n%5.0f FT MSL  %4.0f AGL\nVS %+5.0f FPM" % (
        state.airspeed / KT, compass_heading_deg(state.heading), state.position.z / FT, agl,
        state.vertical_rate / FPM)


def traffic_text(own, other):
    """A traffic label: id, range [nm], relative altitude in hundreds of
    feet with its sign, and an arrow when it climbs or descends (500 ft/min)."""
    rng = math.hypot(other.position.x - own.position.x, other.position.y - own.position.y) / NM
    rel = (other.position.z - own.position.z) / FT / 100.0
    trend = " ^" if other.vertical_rate > 500 * FPM / 2 else " v" if other.vertical_rate < -500 * FPM / 2 else ""
    return "%d  %.1f NM  %+03d%s" % (other.id, rng, int(round(rel)), trend)


class PilotView:
    def __init__(self, aircraft_id, field_elevation, rings_nm=(1.0, 2.0, 5.0)):
        self.aircraft_id = int(aircraft_id)
        self.field_elevation = float(field_elevation)
        self.rings_nm = tuple(float(r) for r in rings_nm)
        self.traffic_ids = set()

    def _marker(self, frame, stamp, ns, ident, kind, color):
        m = Marker()
        m.header.frame_id = frame
        m.header.stamp = stamp
        m.ns, m.id, m.type, m.action = ns, ident, kind, Marker.ADD
        m.color = color
        m.pose.orientation.w = 1.0
        return m

    def update(self, traffic):
        """MarkerArray for one picture: nothing (and DELETEs) while the
        aircraft is not in it."""
        out = MarkerArray()
        frame, stamp = traffic.header.frame_id or "map", traffic.header.stamp
        own = next((a for a in traffic.aircraft if a.id == self.aircraft_id), None)
        others = [a for a in traffic.aircraft if a.id != self.aircraft_id] if own is not None else []
        if own is None:
            for ns, ids in (("hud", [0]), ("range_rings", range(len(self.rings_nm))), ("traffic_label", self.traffic_ids)):
                for i in ids:
                    m = self._marker(frame, stamp, ns, i, Marker.TEXT_VIEW_FACING, HUD_COLOR)
                    m.action = Marker.DELETE
                    out.markers.append(m)
            self.traffic_ids = set()
            return out
        hud = self._marker(frame, stamp, "hud", 0, Marker.TEXT_VIEW_FACING, HUD_COLOR)
        hud.pose.position = Point(own.position.x, own.position.y, own.position.z + 150.0)
        hud.scale.z = 35.0
        hud.text = hud_text(own, self.field_elevation)
        out.markers.append(hud)
        for i, r in enumerate(self.rings_nm):
            ring = self._marker(frame, stamp, "range_rings", i, Marker.LINE_STRIP, RING_COLOR)
            ring.pose.position = own.position
            ring.scale.x = 12.0
            n = 72
            ring.points = [Point(r * NM * math.cos(2 * math.pi * k / n), r * NM * math.sin(2 * math.pi * k / n), 0.0)
                           for k in range(n + 1)]
            out.markers.append(ring)
        seen = set()
        for other in others:
            seen.add(other.id)
            label = self._marker(frame, stamp, "traffic_label", other.id, Marker.TEXT_VIEW_FACING, TRAFFIC_COLOR)
            label.pose.position = Point(other.position.x, other.position.y, other.position.z + 120.0)
            label.scale.z = 60.0
            label.text = traffic_text(own, other)
            out.markers.append(label)
        for gone in self.traffic_ids - seen:
            m = self._marker(frame, stamp, "traffic_label", gone, Marker.TEXT_VIEW_FACING, TRAFFIC_COLOR)
            m.action = Marker.DELETE
            out.markers.append(m)
        self.traffic_ids = seen
        return out


def main():
    """The pilot_view node: /traffic -> /pilot_view_markers for ~aircraft_id."""
    import rospy
    from sorts.msg import Traffic

    rospy.init_node("pilot_view")
    ident = rospy.get_param("~aircraft_id", None)
    if isinstance(ident, bool) or not isinstance(ident, int) or ident < 0:
        rospy.logfatal("pilot_view: set ~aircraft_id to the aircraft whose pilot's view to draw (an integer >= 0), "
                       "not %r" % (ident,))
        raise SystemExit(2)
    field = rospy.get_param("/airport/field_elevation_m", None)
    if field is None:
        rospy.logfatal("pilot_view: no /airport/field_elevation_m (start airport.launch or flight_sim.launch)")
        raise SystemExit(2)
    view = PilotView(ident, field, rospy.get_param("~range_rings_nm", [1.0, 2.0, 5.0]))
    pub = rospy.Publisher("/pilot_view_markers", MarkerArray, queue_size=10, latch=True)
    rospy.Subscriber("/traffic", Traffic, lambda msg: pub.publish(view.update(msg)), queue_size=10)
    rospy.spin()
