// The airport model: runways, traffic pattern, landing goal regions, the
// spawn ring, the departures' exit ring and the off-track boundary, in the
// airport frame `map`.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sorts/departure.h"
#include "sorts/landing.h"

namespace sorts {

// Landing goal region in a runway's frame (see config/airport.yaml).
struct GoalRegion {
  double along_min = -200.0;  // [m] distance before the threshold; negative = past it
  double along_max = 1500.0;
  double cross_max = 200.0;   // [m] from the extended centreline
  double agl_min = -150.0;    // [m] above field elevation
  double agl_max = 250.0;
  double heading_tolerance = 0.5236;  // [rad]
};

struct PatternGeometry {
  double downwind_offset = 1400.0;  // [m] downwind leg from the runway centreline
  double base_extension = 1400.0;   // [m] base leg this far past the threshold
  double min_final = 402.0;         // [m]
  double entry_leg = 2000.0;        // [m] 45-degree entry leg
};

// A landed aircraft stays on the runway, as traffic, until it turns off: the
// runway is occupied meanwhile and nobody may land on it (see
// config/airport.yaml, `runway_use`).
struct RunwayUse {
  double occupancy = 40.0;         // [s] from crossing the gate to clear of the runway
  double exit_speed = 8.0;         // [m/s] ground speed at the turn-off
  double strip_half_width = 60.0;  // [m] this close to the centreline, between the ends (with the same
                                   // margin beyond them), an aircraft is on the runway
  double calm_wind = 2.572;        // [m/s] (5 kt) below this the calm-wind runway is in use, at and above
                                   // it the runway with the most headwind
};

struct Runway {
  std::string name;
  Eigen::Vector2d threshold = Eigen::Vector2d::Zero();  // [m]
  double landing_heading = 0.0;                         // [rad] map frame
  double length = 0.0;                                  // [m]
  int pattern_side = +1;  // +1: left traffic (pattern on the left of the landing direction)

  Eigen::Vector2d direction() const;     // unit vector of the landing direction
  Eigen::Vector2d pattern_normal() const;  // unit vector from the runway towards the pattern side
  Eigen::Vector2d departure_end() const;
  // Headwind component of a wind (air-mass velocity [m/s]) for an aircraft
  // landing on it: positive against the landing direction.
  double headwind(const Eigen::Vector2d& wind) const { return -wind.dot(direction()); }
};

// Corners of a runway's rectangular traffic pattern, in flying order.
struct PatternLegs {
  Eigen::Vector2d entry_start;      // start of the 45-degree entry leg
  Eigen::Vector2d downwind_entry;   // joins downwind abeam midfield
  Eigen::Vector2d crosswind_end;    // start of downwind, abeam the departure end
  Eigen::Vector2d base_start;       // end of downwind: turn to base
  Eigen::Vector2d final_start;      // turn to final on the extended centreline
  Eigen::Vector2d threshold;
};

struct EntryDirection {
  std::string name;  // N, NE, E, ...
  double bearing;    // [rad] from the reference point, counter-clockwise from +x
};

struct Airport {
  std::string name;
  std::string frame_id = "map";
  double field_elevation = 0.0;          // [m] MSL
  double pattern_altitude_agl = 304.8;   // [m]
  Eigen::Vector2d reference_point = Eigen::Vector2d::Zero();
  double spawn_ring_radius = 10000.0;    // [m]
  double boundary_radius = 12000.0;      // [m]
  PatternGeometry pattern;
  GoalRegion goal;        // where reference paths end (their labelling)
  LandingCriteria landing;  // when an aircraft has landed (planner and judge)
  RunwayUse runway_use;     // how long a landed aircraft occupies its runway
  DepartureCriteria departure;  // when a departure has left (planner and judge)
  std::vector<Runway> runways;
  std::vector<EntryDirection> entry_directions;

  double pattern_altitude_msl() const { return field_elevation + pattern_altitude_agl; }
  // Index of a runway or entry direction by name; -1 when unknown.
  int runway_index(const std::string& name) const;
  int entry_index(const std::string& name) const;
  // Runway `index`; throws std::out_of_range naming `who` (the caller, for
  // the message) when the index is not one of this airport's runways.
  const Runway& runway(int index, const char* who) const;

  // Is an aircraft at `position` with `heading` in the landing goal region of
  // runway `runway`, aligned with it? Throws std::out_of_range for a bad index.
  bool in_goal(int runway, const Eigen::Vector3d& position, double heading) const;
  // Is a point on runway `runway`'s strip (RunwayUse::strip_half_width)?
  // Throws std::out_of_range for a bad index.
  bool on_runway(int runway, const Eigen::Vector2d& xy) const;
  // Do two runway indices name the same strip (a runway and its reciprocal)?
  bool same_strip(int a, int b) const;
  // The runway in use for a steady wind (air-mass velocity in map [m/s]):
  // `calm_runway` when the wind is below RunwayUse::calm_wind, otherwise the
  // runway with the most headwind (ties: the lower index). Throws
  // std::out_of_range for a bad calm_runway and std::invalid_argument for a
  // non-finite wind.
  int runway_in_use(const Eigen::Vector2d& wind, int calm_runway) const;
  // Has it left the off-track boundary?
  bool outside_boundary(const Eigen::Vector3d& position) const;
  // The point on the spawn ring at `bearing`.
  Eigen::Vector2d spawn_point(double bearing) const;
  PatternLegs pattern_legs(int runway) const;
};

}  // namespace sorts
