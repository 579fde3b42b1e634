# Something that happened in a run, for the event log and the console:
# spawn, removal, scripted track end, landing, loss of separation, off-track,
# timeout, episode start / end.
std_msgs/Header header   # stamp: sim time [s]
string kind              # e.g. "spawn", "removed", "track_end", "landed", "loss_of_separation"
int32 aircraft_id        # -1 when it concerns no single aircraft
string text              # human-readable detail
