#include "sorts/departure.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sorts/airport.h"

namespace sorts {

DepartureCrossing departure_crossing(const Airport& airport, int exit, const Eigen::Vector3d& before,
                                     const Eigen::Vector3d& after) {
  if (exit < -1 || exit >= static_cast<int>(airport.entry_directions.size())) {
    throw std::out_of_range("departure: exit direction index " + std::to_string(exit) + " out of range (airport has " +
                            std::to_string(airport.entry_directions.size()) + " entry directions)");
  }
  if (!before.allFinite() || !after.allFinite()) return DepartureCrossing::kNone;
  const DepartureCriteria& c = airport.departure;
  const Eigen::Vector2d a = before.head<2>() - airport.reference_point;
  const Eigen::Vector2d b = after.head<2>() - airport.reference_point;
  const double R = c.exit_radius;
  if (!(a.norm() < R && b.norm() >= R)) return DepartureCrossing::kNone;
  // |a + t (b - a)| = R for t in (0, 1]: the larger root of the quadratic
  // (a starts inside the circle, so there is exactly one root in (0, 1]).
  const Eigen::Vector2d d = b - a;
  const double dd = d.squaredNorm(), ad = a.dot(d), aa = a.squaredNorm();
  double t = 1.0;
  if (dd > 0.0) {
    const double disc = std::max(ad * ad - dd * (aa - R * R), 0.0);
    t = std::clamp((-ad + std::sqrt(disc)) / dd, 0.0, 1.0);
  }
  const Eigen::Vector3d p = before + t * (after - before);
  if (p.z() - airport.field_elevation < c.min_height) return DepartureCrossing::kTooLow;
  if (exit >= 0) {
    const Eigen::Vector2d r = p.head<2>() - airport.reference_point;
    const double bearing = std::atan2(r.y(), r.x());
    const double off = units::wrap_angle(bearing - airport.entry_directions[static_cast<size_t>(exit)].bearing);
    if (std::abs(off) > c.sector_half_width) return DepartureCrossing::kWrongSector;
  }
  return DepartureCrossing::kExit;
}

}  // namespace sorts
