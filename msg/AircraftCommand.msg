# A command to one aircraft: fly a motion primitive, or hold autopilot set-points.

uint8 MODE_PRIMITIVE = 0   # fly primitive_id from the shared primitive library
uint8 MODE_SETPOINTS = 1   # hold airspeed / bank / vertical_rate

std_msgs/Header header     # stamp: when the command was issued (sim time) [s]
time decision_stamp        # stamp of the Traffic picture this command answers [s];
                           # lockstep simulation waits for one answer per picture
int32 aircraft_id          # AircraftState.id of the aircraft to command
uint8 mode                 # one of MODE_*
int32 primitive_id         # MODE_PRIMITIVE: index into the primitive library, 0 .. size-1
float64 airspeed           # MODE_SETPOINTS: true airspeed [m/s]
float64 bank               # MODE_SETPOINTS: bank angle [rad], sign as AircraftState.bank
float64 vertical_rate      # MODE_SETPOINTS: rate of climb [m/s], positive up
