"""rviz markers for the airport model: runways and their numbers, traffic
pattern legs, landing goal regions, the spawn ring, the off-track boundary
and the entry directions. Pure function of the model, so it is testable
without a ROS master."""

import math

from geometry_msgs.msg import Point, Quaternion, Vector3
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

RUNWAY_WIDTH_M = 30.0
LABEL_HEIGHT_M = 400.0

COLORS = {
    "runway": ColorRGBA(0.85, 0.85, 0.85, 1.0),
    "label": ColorRGBA(1.0, 1.0, 1.0, 1.0),
    "pattern": ColorRGBA(1.0, 0.85, 0.1, 0.9),
    "goal": ColorRGBA(0.1, 0.9, 0.2, 0.45),
    "ring": ColorRGBA(0.2, 0.8, 1.0, 0.8),
    "boundary": ColorRGBA(1.0, 0.25, 0.2, 0.8),
}


def _yaw_quaternion(yaw):
    return Quaternion(0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


def _marker(frame_id, ns, marker_id, kind, color):
    m = Marker()
    m.header.frame_id = frame_id
    m.ns, m.id, m.type, m.action = ns, marker_id, kind, Marker.ADD
    m.pose.orientation.w = 1.0
    m.color = color
    return m


def _circle(center, radius, z, n=180):
    return [Point(center[0] + radius * math.cos(2 * math.pi * k / n),
                  center[1] + radius * math.sin(2 * math.pi * k / n), z) for k in range(n + 1)]


def airport_markers(airport):
    """MarkerArray of the airport model, in its frame (``map``)."""
    frame = airport.frame_id
    field = airport.field_elevation
    pattern_z = airport.pattern_altitude_msl()
    out = MarkerArray()

    for i, rwy in enumerate(airport.runways):
        d = rwy.direction()
        mid = rwy.threshold + 0.5 * rwy.length * d
        strip = _marker(frame, "runway", i, Marker.CUBE, COLORS["runway"])
        strip.pose.position = Point(mid[0], mid[1], field)
        strip.pose.orientation = _yaw_quaternion(rwy.landing_heading)
        strip.scale = Vector3(rwy.length, RUNWAY_WIDTH_M, 2.0)
        out.markers.append(strip)

        # The runway number stands just before its threshold, as painted.
        label = _marker(frame, "runway_number", i, Marker.TEXT_VIEW_FACING, COLORS["label"])
        at = rwy.threshold - 250.0 * d
        label.pose.position = Point(at[0], at[1], field + 50.0)
        label.scale.z = LABEL_HEIGHT_M
        label.text = rwy.name
        out.markers.append(label)

        legs = airport.pattern_legs(i)
        path = _marker(frame, "pattern", i, Marker.LINE_STRIP, COLORS["pattern"])
        path.scale.x = 25.0
        corners = [legs.entry_start, legs.downwind_entry, legs.base_start, legs.final_start, legs.threshold]
        heights = [pattern_z, pattern_z, pattern_z, field + 150.0, field]
        path.points = [Point(c[0], c[1], h) for c, h in zip(corners, heights)]
        out.markers.append(path)
        upwind = _marker(frame, "pattern", 100 + i, Marker.LINE_STRIP, COLORS["pattern"])
        upwind.scale.x = 25.0
        dep = rwy.departure_end()
        upwind.points = [Point(dep[0], dep[1], field + 150.0),
                         Point(legs.crosswind_end[0], legs.crosswind_end[1], pattern_z),
                         Point(legs.downwind_entry[0], legs.downwind_entry[1], pattern_z)]
        out.markers.append(upwind)

        g = airport.goal
        box = _marker(frame, "goal", i, Marker.CUBE, COLORS["goal"])
        centre_along = 0.5 * (g.along_min + g.along_max)
        c = rwy.threshold - centre_along * d
        box.pose.position = Point(c[0], c[1], field + 0.5 * (g.agl_min + g.agl_max))
        box.pose.orientation = _yaw_quaternion(rwy.landing_heading)
        box.scale = Vector3(g.along_max - g.along_min, 2.0 * g.cross_max, g.agl_max - g.agl_min)
        out.markers.append(box)

    ring = _marker(frame, "spawn_ring", 0, Marker.LINE_STRIP, COLORS["ring"])
    ring.scale.x = 40.0
    ring.points = _circle(airport.reference_point, airport.spawn_ring_radius, pattern_z)
    out.markers.append(ring)
    boundary = _marker(frame, "boundary", 0, Marker.LINE_STRIP, COLORS["boundary"])
    boundary.scale.x = 40.0
    boundary.points = _circle(airport.reference_point, airport.boundary_radius, pattern_z)
    out.markers.append(boundary)

    for i, entry in enumerate(airport.entry_directions):
        p = airport.spawn_point(entry.bearing)
        label = _marker(frame, "entry_direction", i, Marker.TEXT_VIEW_FACING, COLORS["ring"])
        label.pose.position = Point(p[0], p[1], pattern_z + 100.0)
        label.scale.z = 2.0 * LABEL_HEIGHT_M
        label.text = entry.name
        out.markers.append(label)
    return out
