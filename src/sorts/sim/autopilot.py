"""ROSplane-style successive-loop autopilot: holds airspeed / bank / vertical
rate set-points, or tracks a motion primitive's 20 s future.

Primitive tracking runs three loops over the primitive's placed samples (from
the C++ core, so the reference is the planner's own prediction):

* course: a carrot a few seconds ahead on the reference gives the commanded
  ground course; bank = the primitive's bank (feed-forward) + k_course x course
  error. Using the *ground* course (from the ground velocity) makes the
  aircraft crab into a crosswind and stay on the reference's ground path.
* speed: the primitive's airspeed + k_along x along-track error, so the
  aircraft is where the primitive says *when* it says (headwinds, crabbing).
* height: the primitive's vertical rate + k_height x height error.

Past the primitive's end it keeps flying the primitive's set-points, which is
what a late planner's aircraft should do.
"""

import dataclasses

import numpy as np


@dataclasses.dataclass(frozen=True)
class AutopilotGains:
    lookahead: float = 1.5          # [s] carrot ahead of the closest point, at ground speed
    course: float = 1.0             # [rad bank / rad course error]
    along: float = 0.25             # [(m/s) / m] speed correction per metre behind schedule
    max_speed_correction: float = 12.0  # [m/s]
    height: float = 0.4             # [(m/s) / m]
    max_bank: float = np.radians(42.0)


@dataclasses.dataclass
class PrimitiveReference:
    """A primitive placed at the pose where its command was received."""
    start_time: float      # [s] sim time the primitive starts
    times: np.ndarray      # (S,) sample times from 0 [s]
    path: np.ndarray       # (3, S) map-frame samples [m]
    airspeed: float        # the primitive's set-points
    bank: float
    vertical_rate: float
    track_ground_path: bool = True  # False: fly the set-points only and drift with the wind

    def __post_init__(self):
        steps = np.linalg.norm(np.diff(self.path[:2], axis=1), axis=0)
        self.arc = np.concatenate([[0.0], np.cumsum(steps)])  # horizontal arc length at each sample [m]

    @classmethod
    def from_library(cls, library, primitive_id, position, heading, start_time, track_ground_path=True):
        spec = library.spec(primitive_id)
        path = library.place(primitive_id, float(position[0]), float(position[1]), float(position[2]),
                             float(heading))
        return cls(start_time, library.sample_times(), np.asarray(path), spec.airspeed, spec.bank,
                   spec.vertical_rate, track_ground_path)

    @property
    def duration(self):
        return float(self.times[-1])

    def arc_at_time(self, t):
        return float(np.interp(np.clip(t, 0.0, self.duration), self.times, self.arc))

    def point_at_arc(self, s):
        """Horizontal point at arc length s; beyond the end, on the final tangent."""
        if s > self.arc[-1]:
            tangent = self.path[:2, -1] - self.path[:2, -2]
            tangent /= max(np.linalg.norm(tangent), 1e-9)
            return self.path[:2, -1] + tangent * (s - self.arc[-1])
        return np.array([np.interp(s, self.arc, self.path[0]), np.interp(s, self.arc, self.path[1])])

    def height_at_arc(self, s):
        return float(np.interp(s, self.arc, self.path[2]))

    def project(self, xy):
        """Arc length of the point closest to xy on the path, extended past
        its end along the final tangent (an aircraft running early goes on)."""
        a, b = self.path[:2, :-1], self.path[:2, 1:]
        seg = b - a
        length2 = np.maximum(np.sum(seg * seg, axis=0), 1e-12)
        u = np.sum((xy[:, None] - a) * seg, axis=0) / length2
        u[:-1] = np.clip(u[:-1], 0.0, 1.0)
        u[-1] = max(u[-1], 0.0)  # the last segment continues as the tangent ray
        d2 = np.sum((a + seg * u - xy[:, None]) ** 2, axis=0)
        i = int(np.argmin(d2))
        return float(self.arc[i] + u[i] * np.sqrt(length2[i]))

    def cross_track_error(self, xy):
        """Horizontal distance from xy to the (extended) path [m]."""
        return float(np.linalg.norm(self.point_at_arc(self.project(xy)) - xy))


def _wrap(a):
    return (a + np.pi) % (2.0 * np.pi) - np.pi


def track(reference, position, ground_velocity, now, gains=AutopilotGains()):
    """(airspeed, bank, vertical rate) commands that keep one aircraft on a
    primitive reference at sim time ``now``."""
    t = now - reference.start_time
    if not reference.track_ground_path or t >= reference.duration:
        return reference.airspeed, reference.bank, reference.vertical_rate

    # Geometry: a carrot ahead of the closest point keeps the aircraft on the
    # ground path whatever its speed; timing is the speed loop's job.
    s_here = reference.project(position[:2])
    ground_speed = max(float(np.hypot(ground_velocity[0], ground_velocity[1])), 10.0)
    carrot = reference.point_at_arc(s_here + ground_speed * gains.lookahead)
    to_carrot = carrot - position[:2]
    course_cmd = np.arctan2(to_carrot[1], to_carrot[0])
    course = np.arctan2(ground_velocity[1], ground_velocity[0])
    # Feed-forward: the bank that flies the path's curvature at the current
    # *ground* speed (a tailwind needs more bank for the same ground circle).
    curvature = np.tan(reference.bank) * 9.81 / max(reference.airspeed ** 2 - reference.vertical_rate ** 2, 1.0)
    bank_ff = np.arctan(ground_speed ** 2 * curvature / 9.81)
    bank = bank_ff + gains.course * _wrap(course_cmd - course)
    bank = float(np.clip(bank, -gains.max_bank, gains.max_bank))

    along_error = reference.arc_at_time(t) - s_here
    speed = reference.airspeed + float(np.clip(gains.along * along_error, -gains.max_speed_correction,
                                               gains.max_speed_correction))
    height_error = reference.height_at_arc(reference.arc_at_time(t)) - float(position[2])
    vertical_rate = reference.vertical_rate + gains.height * height_error
    return speed, bank, vertical_rate
