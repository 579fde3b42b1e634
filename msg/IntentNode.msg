# One search-tree node of a batched intent query: the recent tracks of every
# aircraft in the node's situation, and which of them is to move next.
# Arrays are flat and row-major so that a batch of hundreds of nodes
# serialises quickly.

int8 GOAL_UNKNOWN = -1     # goal codes (per agent): -1 unknown,
int8 GOAL_LAND_08 = 0      #  0 / 1 land on runway 08 / 26,
int8 GOAL_LAND_26 = 1      #  2 .. 9 depart towards N, NE, E, SE, S, SW, W, NW
int8 GOAL_DEPART_N = 2     #  (airport.yaml entry_directions order)

int32 ego_index            # agent to move in this node, 0 <= ego_index < num_agents
int32 num_agents           # number of aircraft in the situation, >= 1
int32 num_steps            # samples per history, oldest first; the last is "now"
float32 dt                 # time between history samples [s] (1.0 for TrajAir-like data)
float32[] positions        # [num_agents x num_steps x 3] positions in map [m], row-major
int8[] goals               # [num_agents] goal code per agent (GOAL_*)
float32[] wind             # [2] wind velocity in map, x and y [m/s] (the air mass motion)
