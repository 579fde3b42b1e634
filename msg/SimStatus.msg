# Health of the flight simulator, published once per traffic picture.
std_msgs/Header header       # stamp: sim time [s]
float64 sim_time             # [s]
float64 real_time_factor     # sim seconds per wall second since the start (or last reset)
uint32 decisions             # decision pictures published so far
int32[] aircraft_ids         # autonomous aircraft ...
uint32[] deadline_misses     # ... and how often each missed the lockstep decision deadline
uint32[] late_answers        # ... and how many of its answers came too late and were refused (lockstep)
uint32 judge_misses          # lockstep with ~wait_for_judge: pictures the judge did not confirm in time
