#include "sorts/pattern_speed.h"

#include <algorithm>

#include "sorts/airport.h"
#include "sorts/primitive_library.h"

namespace sorts {

bool in_pattern_speed_zone(const Airport& airport, const PatternSpeed& speed, const Eigen::Vector3d& start) {
  return speed.enabled() && (start.head<2>() - airport.reference_point).norm() <= speed.radius;
}

int prune_pattern_speed(const Airport& airport, const PatternSpeed& speed, const PrimitiveLibrary& library,
                        const Eigen::Vector3d& start, uint8_t* conflict) {
  if (!in_pattern_speed_zone(airport, speed, start)) return 0;
  const int n = library.size();
  bool slow_move_left = false;
  for (int a = 0; a < n && !slow_move_left; ++a) {
    slow_move_left = !conflict[a] && library.spec(a).airspeed <= speed.max_airspeed;
  }
  if (!slow_move_left) return 0;  // only fast moves stay clear: speed is free
  int marked = 0;
  for (int a = 0; a < n; ++a) {
    if (!conflict[a] && library.spec(a).airspeed > speed.max_airspeed) {
      conflict[a] = 1;
      ++marked;
    }
  }
  return marked;
}

PatternSpeed kept_speed_limit(const PatternSpeed& speed, double own_airspeed) {
  PatternSpeed kept = speed;
  if (kept.enabled()) kept.max_airspeed = std::max(kept.max_airspeed, own_airspeed + kKeptSpeedTolerance);
  return kept;
}

}  // namespace sorts
