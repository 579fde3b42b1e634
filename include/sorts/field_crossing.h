// Crossing the field: an arrival that has to get to the pattern side of the
// runway crosses over the field high (AC 90-66C: cross the airport at least
// 500 ft above pattern altitude, then enter the pattern on the 45-degree
// leg), so that it is above every aircraft in the pattern, and never
// crosses low over the runway and its ends, where aircraft take off, land
// and go around. The report's "crossed field low" measures the same
// crossing (sorts.experiments.pattern_conformance, README "Metrics"): a step
// that crosses the runway's extended centreline between `margin` before the
// landing threshold and `margin` past the far end, at more than `min_angle`
// to the runway axis (a crossing, not a drift over the centreline or the
// turn onto final), below pattern altitude + `min_height`. In M = 2
// self-play 29 % of the SoRTS landings had such a crossing before their
// final, against 2 of the 16 real arrivals (12.5 %).
//
// The planner prunes its own aircraft's moves that cross low, unless every
// other move is pruned already (for separation or terrain): then the low
// crossing stays open, as a pilot would take it to stay clear; and not while
// traffic threatens the ego (as for the pattern speed, sorts/pattern_speed.h). It does not
// count on other pilots keeping to it.
#pragma once

#include <cstdint>

#include "sorts/units.h"

namespace sorts {

struct Airport;
struct SuccessorTrajectories;

struct FieldCrossing {
  double min_height = 0.0;                  // [m] above pattern altitude (500 ft: 152.4); <= 0: off
  double margin = 500.0;                    // [m] the field spans the runway and this much beyond its ends
  double min_angle = units::deg(45.0);      // [rad] to the runway axis: steeper is a crossing
  bool enabled() const { return min_height > 0.0; }
};

// Whether the step from (x0, y0, z0) to (x1, y1, z1) [m, z MSL] crosses the
// field of runway index `runway` low. Throws std::out_of_range for a bad runway.
bool crosses_field_low(const Airport& airport, int runway, const FieldCrossing& crossing, double x0, double y0,
                       double z0, double x1, double y1, double z1);

// Sets conflict[a] = 1 for each row a of `successors` with a step (sample to
// sample, sample 0 the start) that crosses the field low, but only when some
// row stays unmarked (conflict already set counts as marked). Returns how
// many it set; 0 when off or when it would leave no move.
int prune_low_field_crossings(const Airport& airport, int runway, const FieldCrossing& crossing,
                              const SuccessorTrajectories& successors, uint8_t* conflict);

}  // namespace sorts
