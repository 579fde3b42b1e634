"""A departure's take-off: from the runway threshold along the centreline,
accelerating evenly to lift-off speed over the ground roll, then climbing
at that speed to 50 ft over the runway, where the flight dynamics take over
at the best-rate-of-climb set-points. Kinematic, like the roll-out
(sorts.sim.rollout): until it is 50 ft up the aircraft is ``on_runway`` (it
occupies the runway and takes no commands), which is what the other
aircraft and the judge need to know of it.

Numbers: Cessna 172S POH, take-off at maximum weight, flaps 0-10, sea level,
standard day (KBTP is at 1248 ft; the difference is a few per cent):
ground roll 960 ft, 1630 ft over a 50 ft obstacle, lift-off at 51 KIAS;
climb at Vy 74 KIAS, about 730 ft/min.
"""

import dataclasses
import math

import numpy as np

KT = 1852.0 / 3600.0
FT = 0.3048
GROUND_ROLL_M = 960.0 * FT
OVER_50_FT_M = 1630.0 * FT
OBSTACLE_HEIGHT_M = 50.0 * FT
LIFT_OFF_SPEED_MPS = 51.0 * KT
CLIMB_SPEED_MPS = 74.0 * KT           # Vy
CLIMB_RATE_MPS = 730.0 * FT / 60.0


@dataclasses.dataclass(frozen=True)
class Takeoff:
    start_xy: np.ndarray     # (2,) [m] the threshold it rolls from
    direction: np.ndarray    # (2,) unit vector of the take-off direction
    elevation: float         # [m] MSL, the field
    started: float           # [s] sim time the roll began

    @classmethod
    def from_threshold(cls, airport, runway, time):
        """A take-off roll on runway index `runway` beginning at sim time `time`."""
        rwy = airport.runways[runway]
        return cls(np.asarray(rwy.threshold, dtype=float), np.asarray(rwy.direction(), dtype=float),
                   float(airport.field_elevation), float(time))

    @property
    def roll_time(self):
        return 2.0 * GROUND_ROLL_M / LIFT_OFF_SPEED_MPS

    @property
    def duration(self):
        """[s] from brake release to 50 ft over the runway."""
        return self.roll_time + (OVER_50_FT_M - GROUND_ROLL_M) / LIFT_OFF_SPEED_MPS

    @property
    def heading(self):
        return float(math.atan2(self.direction[1], self.direction[0]))

    def state_at(self, time):
        """(position (3,), ground velocity (3,), airborne) at sim time `time`:
        airborne once it is 50 ft over the runway (the dynamics fly it on)."""
        t = min(max(time - self.started, 0.0), self.duration)
        if t <= self.roll_time:
            accel = LIFT_OFF_SPEED_MPS / self.roll_time
            travelled, speed, height, climb = 0.5 * accel * t * t, accel * t, 0.0, 0.0
        else:
            climb = OBSTACLE_HEIGHT_M / (self.duration - self.roll_time)
            travelled = GROUND_ROLL_M + LIFT_OFF_SPEED_MPS * (t - self.roll_time)
            speed, height = LIFT_OFF_SPEED_MPS, climb * (t - self.roll_time)
        xy = self.start_xy + travelled * self.direction
        return (np.array([xy[0], xy[1], self.elevation + height]), np.array([*(speed * self.direction), climb]),
                time - self.started >= self.duration)
