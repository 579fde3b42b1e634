#include "sorts/field_crossing.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sorts/airport.h"
#include "sorts/primitive_library.h"

namespace sorts {

namespace {

// The runway's frame: along past the landing threshold in the landing
// direction, cross to its left (the report's frame, turned to face the
// landing direction).
struct FieldFrame {
  Eigen::Vector2d threshold, direction;
  double first, last, ceiling, steep;

  FieldFrame(const Airport& airport, int runway, const FieldCrossing& c) {
    const Runway& r = airport.runway(runway, "field crossing");
    threshold = r.threshold;
    direction = r.direction();
    first = -c.margin;
    last = r.length + c.margin;
    ceiling = airport.pattern_altitude_msl() + c.min_height;
    steep = std::tan(c.min_angle);
  }

  bool low_crossing(double x0, double y0, double z0, double x1, double y1, double z1) const {
    if (z0 >= ceiling && z1 >= ceiling) return false;  // most steps: high, or nowhere near
    const double ax = x0 - threshold.x(), ay = y0 - threshold.y();
    const double bx = x1 - threshold.x(), by = y1 - threshold.y();
    const double c0 = direction.x() * ay - direction.y() * ax, c1 = direction.x() * by - direction.y() * bx;
    if ((c0 > 0.0) == (c1 > 0.0)) return false;
    const double a0 = ax * direction.x() + ay * direction.y(), a1 = bx * direction.x() + by * direction.y();
    if (!(std::abs(c1 - c0) > std::abs(a1 - a0) * steep)) return false;
    const double u = c0 / (c0 - c1);  // where the step meets the centreline
    const double along = a0 + u * (a1 - a0);
    return along >= first && along <= last && z0 + u * (z1 - z0) < ceiling;
  }
};

}  // namespace

bool crosses_field_low(const Airport& airport, int runway, const FieldCrossing& crossing, double x0, double y0,
                       double z0, double x1, double y1, double z1) {
  if (!crossing.enabled()) return false;
  return FieldFrame(airport, runway, crossing).low_crossing(x0, y0, z0, x1, y1, z1);
}

int prune_low_field_crossings(const Airport& airport, int runway, const FieldCrossing& crossing,
                              const SuccessorTrajectories& successors, uint8_t* conflict) {
  if (!crossing.enabled()) return 0;
  const FieldFrame frame(airport, runway, crossing);
  const int rows = static_cast<int>(successors.x.rows());
  const int samples = static_cast<int>(successors.x.cols());
  // Rows that cross low are marked 2 first, so that they can be let go
  // again when they are all that is open.
  constexpr uint8_t kTentative = 2;
  int open = 0, low = 0;
  for (int a = 0; a < rows; ++a) {
    if (conflict[a]) continue;
    ++open;
    if (successors.z.row(a).minCoeff() >= frame.ceiling) continue;
    for (int k = 1; k < samples; ++k) {
      if (frame.low_crossing(successors.x(a, k - 1), successors.y(a, k - 1), successors.z(a, k - 1),
                             successors.x(a, k), successors.y(a, k), successors.z(a, k))) {
        conflict[a] = kTentative;
        ++low;
        break;
      }
    }
  }
  const uint8_t verdict = low == open ? 0 : 1;
  for (int a = 0; a < rows && low > 0; ++a) {
    if (conflict[a] == kTentative) conflict[a] = verdict;
  }
  if (verdict == 0) return 0;
  return low;
}

}  // namespace sorts
