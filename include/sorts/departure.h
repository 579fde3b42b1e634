// When a departure has left: one definition for the planner's terminal test
// and the self-play judge (bound to Python as sorts._core).
//
// A departing aircraft takes off from its runway, climbs out and leaves the
// airport towards its exit direction (one of Airport::entry_directions). It
// has left when its track crosses the exit ring (by default the 10 km spawn
// ring, where arrivals appear) outward, inside the exit direction's sector
// and at least min_height above the field (pattern altitude: AC 90-66C, climb
// to pattern altitude before leaving the pattern). Crossing the ring
// elsewhere, or too low, is a failed departure. The numbers live in
// config/airport.yaml (`departure`).
#pragma once

#include <Eigen/Core>

#include "sorts/units.h"

namespace sorts {

struct Airport;

struct DepartureCriteria {
  double exit_radius = 10000.0;                   // [m] from Airport::reference_point: the spawn ring
  double sector_half_width = units::deg(30.0);    // [rad] around the exit direction's bearing
  double min_height = 304.8;                      // [m] above field elevation when crossing
};

enum class DepartureCrossing : int { kNone = 0, kExit = 1, kWrongSector = 2, kTooLow = 3 };

// Does the segment from `before` to `after` (map frame, z MSL) cross the exit
// ring outward (|before_xy - ref| < exit_radius <= |after_xy - ref|)? kNone if
// not (also for non-finite input); else, at the crossing point (linear
// interpolation of the segment, z too): kTooLow when its height above field
// elevation is below min_height, kWrongSector when exit >= 0 and its bearing
// from the reference point is more than sector_half_width from
// entry_directions[exit].bearing, kExit otherwise (exit = -1: any sector).
// Throws std::out_of_range for exit outside [-1, number of entry directions).
DepartureCrossing departure_crossing(const Airport& airport, int exit, const Eigen::Vector3d& before,
                                     const Eigen::Vector3d& after);

}  // namespace sorts
