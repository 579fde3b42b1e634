#include "sorts/airport.h"

#include <cmath>
#include <stdexcept>


namespace sorts {

Eigen::Vector2d Runway::direction() const {
  return {std::cos(landing_heading), std::sin(landing_heading)};
}

Eigen::Vector2d Runway::pattern_normal() const {
  const Eigen::Vector2d d = direction();
  return static_cast<double>(pattern_side) * Eigen::Vector2d(-d.y(), d.x());
}

Eigen::Vector2d Runway::departure_end() const { return threshold + length * direction(); }

int Airport::runway_index(const std::string& runway_name) const {
  for (size_t i = 0; i < runways.size(); ++i) {
    if (runways[i].name == runway_name) return static_cast<int>(i);
  }
  return -1;
}

const Runway& Airport::runway(int index, const char* who) const {
  if (index < 0 || index >= static_cast<int>(runways.size())) {
    throw std::out_of_range(std::string(who) + ": runway index " + std::to_string(index) + " out of range (" +
                            name + " has " + std::to_string(runways.size()) + ")");
  }
  return runways[static_cast<size_t>(index)];
}

int Airport::entry_index(const std::string& entry_name) const {
  for (size_t i = 0; i < entry_directions.size(); ++i) {
    if (entry_directions[i].name == entry_name) return static_cast<int>(i);
  }
  return -1;
}

bool Airport::in_goal(int runway, const Eigen::Vector3d& position, double heading) const {
  const FinalCoordinates c = final_coordinates(*this, runway, position, heading);
  return c.along >= goal.along_min && c.along <= goal.along_max && std::abs(c.cross) <= goal.cross_max &&
         c.height >= goal.agl_min && c.height <= goal.agl_max && std::abs(c.course_error) <= goal.heading_tolerance;
}

bool Airport::on_runway(int runway, const Eigen::Vector2d& xy) const {
  const Runway& rwy = this->runway(runway, "on_runway");
  const Eigen::Vector2d d = rwy.direction(), r = xy - rwy.threshold;
  const double along = r.dot(d), cross = d.x() * r.y() - d.y() * r.x();
  const double w = runway_use.strip_half_width;
  return along >= -w && along <= rwy.length + w && std::abs(cross) <= w;
}

bool Airport::same_strip(int a, int b) const {
  if (a == b) return true;
  const Runway &ra = runway(a, "same_strip"), &rb = runway(b, "same_strip");
  return on_runway(a, rb.threshold) && on_runway(a, rb.departure_end()) && on_runway(b, ra.threshold);
}

int Airport::runway_in_use(const Eigen::Vector2d& wind, int calm_runway) const {
  runway(calm_runway, "runway_in_use");  // a bad index is an error in calm air too
  if (!wind.allFinite()) throw std::invalid_argument("runway_in_use: wind is not finite");
  // JO 7110.65 3-5-1 and AC 90-66C: the runway most nearly into the wind,
  // the calm-wind runway below 5 kt.
  if (wind.norm() < runway_use.calm_wind) return calm_runway;
  int best = 0;
  for (size_t i = 1; i < runways.size(); ++i) {
    if (runways[i].headwind(wind) > runways[static_cast<size_t>(best)].headwind(wind)) best = static_cast<int>(i);
  }
  return best;
}

bool Airport::outside_boundary(const Eigen::Vector3d& position) const {
  return (position.head<2>() - reference_point).norm() > boundary_radius;
}

Eigen::Vector2d Airport::spawn_point(double bearing) const {
  return reference_point + spawn_ring_radius * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
}

PatternLegs Airport::pattern_legs(int runway) const {
  const Runway& rwy = this->runway(runway, "pattern_legs");
  const Eigen::Vector2d d = rwy.direction();
  const Eigen::Vector2d n = rwy.pattern_normal();
  const double off = pattern.downwind_offset;
  PatternLegs legs;
  legs.threshold = rwy.threshold;
  legs.final_start = rwy.threshold - pattern.base_extension * d;
  legs.base_start = legs.final_start + off * n;
  legs.crosswind_end = rwy.departure_end() + off * n;
  legs.downwind_entry = rwy.threshold + 0.5 * rwy.length * d + off * n;
  // Downwind is flown along -d; a 45-degree entry arrives from outside the
  // pattern and from ahead of the midfield point.
  legs.entry_start = legs.downwind_entry + pattern.entry_leg / std::sqrt(2.0) * (n + d);
  return legs;
}

}  // namespace sorts
