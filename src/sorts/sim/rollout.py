"""A landed aircraft's roll-out: from the threshold crossing along the runway
centreline, at field elevation, decelerating evenly to the turn-off speed
over the runway occupancy time (config/airport.yaml, ``runway_use``), then
off the runway. Kinematic, like a scripted replay: what matters to the other
aircraft is where it is and that it keeps the runway occupied, not how its
brakes work.
"""

import dataclasses
import math

import numpy as np


@dataclasses.dataclass(frozen=True)
class Rollout:
    start_xy: np.ndarray     # (2,) [m] where it touched down, on the centreline
    direction: np.ndarray    # (2,) unit vector of the landing direction
    elevation: float         # [m] MSL
    touchdown_speed: float   # [m/s] ground speed at the gate
    exit_speed: float        # [m/s] at the turn-off
    occupancy: float         # [s] on the runway
    room: float              # [m] of runway left ahead of start_xy: it stops at the far end
    started: float           # [s] sim time of the touchdown

    @classmethod
    def on_runway(cls, airport, runway, position, ground_velocity, time):
        """The roll-out of an aircraft that landed on runway index `runway`
        at sim time `time`, at `position` (3,) with `ground_velocity` (>= 2,)."""
        rwy = airport.runways[runway]
        d = np.asarray(rwy.direction(), dtype=float)
        threshold = np.asarray(rwy.threshold, dtype=float)
        along = float(np.clip((np.asarray(position[:2], dtype=float) - threshold) @ d, 0.0, rwy.length))
        use = airport.runway_use
        speed = float(np.hypot(ground_velocity[0], ground_velocity[1]))
        if not math.isfinite(speed):
            speed = use.exit_speed
        return cls(threshold + along * d, d, float(airport.field_elevation), max(speed, use.exit_speed),
                   float(use.exit_speed), float(use.occupancy), float(rwy.length - along), float(time))

    def state_at(self, time):
        """(position (3,), ground velocity (3,), vacated) at sim time `time`."""
        t = min(max(time - self.started, 0.0), self.occupancy)
        decel = (self.touchdown_speed - self.exit_speed) / self.occupancy
        travelled = self.touchdown_speed * t - 0.5 * decel * t * t
        speed = self.touchdown_speed - decel * t
        if travelled >= self.room:  # at the far end: it waits there to turn off
            travelled, speed = self.room, 0.0
        xy = self.start_xy + travelled * self.direction
        return (np.array([xy[0], xy[1], self.elevation]), np.array([*(speed * self.direction), 0.0]),
                time - self.started >= self.occupancy)
