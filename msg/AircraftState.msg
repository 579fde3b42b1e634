# State of one aircraft at one instant, in the airport frame `map`.
# REP 103: origin at the runway 08 threshold, x along the runway towards the
# 26 threshold, y to the left (about north), z up. z is altitude above mean
# sea level, as in TrajAir, so TrajAir data need only a km -> m conversion.

# Roles
uint8 ROLE_AUTONOMOUS = 0   # flown by a planner of this system
uint8 ROLE_SCRIPTED = 1     # replays a recorded track or a reference path (human-pilot stand-in)
uint8 ROLE_HUMAN = 2        # flown by a person through teleop

std_msgs/Header header         # stamp: instant of the state (sim time) [s]; frame_id: "map"
int32 id                       # aircraft id, unique within a run, >= 0
uint8 role                     # one of ROLE_*
geometry_msgs/Point position   # position in map [m]; z = altitude MSL [m]
geometry_msgs/Vector3 velocity # ground velocity in map [m/s] (includes wind)
float64 heading                # yaw of the nose [rad] from +x, counter-clockwise positive, in (-pi, pi]
float64 airspeed               # true airspeed along the flight path [m/s]
float64 bank                   # bank angle [rad]; positive banks into a left (counter-clockwise)
                               # turn, so yaw rate = g * tan(bank) / horizontal airspeed [rad/s]
float64 vertical_rate          # rate of climb [m/s], positive up
bool on_runway                 # landed and rolling out: traffic that takes no commands and keeps the
                               # runway occupied until it turns off (then it leaves the picture)
