// Pattern speed: how fast an arriving aircraft may plan to fly near the
// field. Pilots slow to pattern speed before they enter the pattern and fly
// downwind, base and final at the speeds their aeroplane's manual gives
// (a Cessna 172: 80-90 kt downwind, 65-70 kt final; its flaps may come out
// only below 85 kt, the white arc's top), so that the turns are the pattern's
// radius and the final is stabilised on speed (the FAA's stabilised-approach
// criteria, AC 120-71B: "the aircraft speed is not more than VREF + 20
// knots"). Without a limit the tree chose 100-120 kt primitives for 18 % of
// its decisions within 1.5 km of the threshold (M = 2 self-play), and a
// 30 deg bank turn onto final at 120 kt has four times the radius of one at
// 60 kt: the base-to-final turns that overshot the centreline by 150-200 m
// and broke the last 1/4 mile of the final (README, "Self-play results").
//
// A move started within `radius` of the airport reference point (the runway
// midpoint; 3 km holds the pattern with its 45-degree entry) may not be
// faster than `max_airspeed`, unless every slower move is pruned already
// (for loss of separation or terrain): then speed is left free, as a pilot
// would use it to stay clear. While traffic threatens the ego (another
// aircraft's straight-line closest approach within the planner's
// tcpa_threat_distance inside its horizon) the planner raises the limit to
// the ego's own airspeed (kept_speed_limit): it need not slow down into a
// conflict, but does not speed up either (MctsPlanner::prepare says what
// each measured).
// The planner holds its own aircraft to it, not
// the other tree aircraft (it does not count on other pilots keeping to it),
// and not a departure (it climbs away).
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "sorts/units.h"

namespace sorts {

struct Airport;
class PrimitiveLibrary;

struct PatternSpeed {
  double max_airspeed = 0.0;  // [m/s] fastest move near the field; <= 0: off (the default: README)
  double radius = 3000.0;     // [m] from the airport reference point
  bool enabled() const { return max_airspeed > 0.0; }
};

// True when a move started at `start` is held to the pattern speed.
bool in_pattern_speed_zone(const Airport& airport, const PatternSpeed& speed, const Eigen::Vector3d& start);

// How much faster than an aircraft's own airspeed a move may be and still
// count as keeping it (its measured speed is not exactly a primitive's) [m/s].
constexpr double kKeptSpeedTolerance = 0.5;

// The limit while traffic threatens the aircraft: raised to its own airspeed
// (+ kKeptSpeedTolerance) when that is faster, so that it keeps its speed
// but does not speed up; unchanged when off or when it is slower already.
PatternSpeed kept_speed_limit(const PatternSpeed& speed, double own_airspeed);

// Sets conflict[a] = 1 for each primitive a of `library` faster than
// speed.max_airspeed when `start` is in the zone, but only when some
// primitive no faster stays unmarked (conflict already set counts as
// marked). Returns how many it set; 0 when off, out of the zone or when it
// would leave no move.
int prune_pattern_speed(const Airport& airport, const PatternSpeed& speed, const PrimitiveLibrary& library,
                        const Eigen::Vector3d& start, uint8_t* conflict);

}  // namespace sorts
