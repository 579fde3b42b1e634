"""rviz markers for the traffic picture: each aircraft as a small aircraft
shape oriented by its attitude, its separation ring, an id label, and its
trail. ``TrafficMarkers.update`` is a pure function of the pictures it has
seen, so it is testable without a ROS master."""

import collections
import math

from geometry_msgs.msg import Point, Quaternion
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from sorts.msg import AircraftState
from sorts.sim.flight_sim_node import attitude

ROLE_COLORS = {
    AircraftState.ROLE_AUTONOMOUS: ColorRGBA(0.2, 0.6, 1.0, 1.0),
    AircraftState.ROLE_SCRIPTED: ColorRGBA(1.0, 0.55, 0.1, 1.0),
    AircraftState.ROLE_HUMAN: ColorRGBA(0.9, 0.2, 0.9, 1.0),
}
ROLE_NAMES = {AircraftState.ROLE_AUTONOMOUS: "auto", AircraftState.ROLE_SCRIPTED: "scripted",
              AircraftState.ROLE_HUMAN: "human"}

# A plan-view aircraft (body frame, x forward, y left), triangles of unit size:
# fuselage, wings, tailplane. Scaled by `size` (the wingspan in metres).
_SHAPE = [
    [(0.55, 0.0), (-0.45, 0.06), (-0.45, -0.06)],                 # fuselage
    [(0.12, 0.0), (-0.08, 0.5), (-0.08, -0.5)],                   # wings
    [(-0.3, 0.0), (-0.45, 0.2), (-0.45, -0.2)],                   # tailplane
]


def _ring(radius, n=48):
    return [Point(radius * math.cos(2 * math.pi * k / n), radius * math.sin(2 * math.pi * k / n), 0.0)
            for k in range(n + 1)]


class TrafficMarkers:
    def __init__(self, separation=500.0, trail_seconds=120.0, size=600.0, label_size=350.0):
        self.separation = separation
        self.trail_seconds = trail_seconds
        self.size = size
        self.label_size = label_size
        self.trails = collections.defaultdict(collections.deque)
        self.shown = set()

    def update(self, traffic):
        """MarkerArray for one sorts/Traffic picture (and DELETEs for aircraft that left)."""
        out = MarkerArray()
        now = traffic.header.stamp.to_sec()
        frame = traffic.header.frame_id or "map"
        present = set()
        for ac in traffic.aircraft:
            present.add(ac.id)
            color = ROLE_COLORS.get(ac.role, ColorRGBA(0.8, 0.8, 0.8, 1.0))
            pose_q = Quaternion(*attitude(dict(bank=ac.bank, vertical_rate=ac.vertical_rate,
                                               airspeed=ac.airspeed, heading=ac.heading)))
            trail = self.trails[ac.id]
            trail.append((now, Point(ac.position.x, ac.position.y, ac.position.z)))
            while trail and now - trail[0][0] > self.trail_seconds:
                trail.popleft()

            body = self._marker(frame, traffic.header.stamp, "aircraft", ac.id, Marker.TRIANGLE_LIST, color)
            body.pose.position = ac.position
            body.pose.orientation = pose_q
            body.scale.x = body.scale.y = body.scale.z = 1.0
            body.points = [Point(x * self.size, y * self.size, 0.0) for tri in _SHAPE for x, y in tri]
            out.markers.append(body)

            ring = self._marker(frame, traffic.header.stamp, "separation", ac.id, Marker.LINE_STRIP,
                                ColorRGBA(color.r, color.g, color.b, 0.6))
            ring.pose.position = ac.position
            ring.scale.x = 15.0
            # Radius d/2: two rings that overlap mean a loss of separation.
            ring.points = _ring(self.separation / 2.0)
            out.markers.append(ring)

            label = self._marker(frame, traffic.header.stamp, "label", ac.id, Marker.TEXT_VIEW_FACING,
                                 ColorRGBA(1.0, 1.0, 1.0, 1.0))
            label.pose.position = Point(ac.position.x, ac.position.y + 0.5 * self.separation, ac.position.z + 100.0)
            label.scale.z = self.label_size
            label.text = "%d %s %s" % (ac.id, ROLE_NAMES.get(ac.role, "?"),
                                       "landed, on the runway" if ac.on_runway else "%.0f ft" % (ac.position.z / 0.3048))
            out.markers.append(label)

            path = self._marker(frame, traffic.header.stamp, "trail", ac.id, Marker.LINE_STRIP,
                                ColorRGBA(color.r, color.g, color.b, 0.8))
            path.scale.x = 20.0
            path.points = [p for _, p in trail]
            if len(path.points) >= 2:
                out.markers.append(path)
        for gone in self.shown - present:
            for ns in ("aircraft", "separation", "label", "trail"):
                m = self._marker(frame, traffic.header.stamp, ns, gone, Marker.LINE_STRIP, ColorRGBA())
                m.action = Marker.DELETE
                out.markers.append(m)
            self.trails.pop(gone, None)
        self.shown = present
        return out

    @staticmethod
    def _marker(frame, stamp, ns, ident, kind, color):
        m = Marker()
        m.header.frame_id, m.header.stamp = frame, stamp
        m.ns, m.id, m.type, m.action = ns, ident, kind, Marker.ADD
        m.pose.orientation.w = 1.0
        m.color = color
        return m
