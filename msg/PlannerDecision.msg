# Telemetry of one planner decision for one autonomous aircraft.
std_msgs/Header header        # stamp: the Traffic picture decided on (sim time) [s]
int32 aircraft_id
string planner                # "sorts" or "baseline"
int32 primitive_id            # the chosen action
int32 iterations              # searches run
int32 nodes                   # tree nodes allocated
int32 leaves_evaluated        # new leaves sent to the intent model
int32 intent_calls            # batched intent-model calls
int32 intent_fallbacks        # decisions of this episode (since the last simulator reset) made with p_theta uniform (service missing or late)
float64 latency_ms            # wall-clock time of the decision [ms]
int32[] top_actions           # most visited root actions, best first ...
int32[] top_visits            # ... and their visit counts
geometry_msgs/Vector3 wind    # the wind it planned with (the picture's) [m/s]
string traffic_runway         # the runway in use it assumed for the traffic (its goal runway unless ~traffic_runway)
int8 cost_map_wind_sign       # the cost map's slice it valued with: that runway's (+1: 26's traffic, -1: 08's)
bool cornered                 # every move lost separation: it flies the cornered escape (sorts/cornered_escape.h)
int32 escape_partner          # ... coordinated with this aircraft's (its id), -1: the straight-on escape or not cornered
int32[] coasted               # other aircraft missing from the picture (an ADS-B gap), predicted on from their last report
int32[] announced_by          # decision_order by_id: the aircraft (lower ids) whose decisions on this picture it planned with as flown
float64 announce_wait_ms      # wall time it waited for those decisions before planning [ms] (not in latency_ms)
