#include "sorts/pattern_circuit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace sorts {

double circuit_final_length(const Airport& airport) { return airport.pattern.base_extension + kTurnRadius; }

double circuit_touchdown_length(const Airport& airport, int runway) {
  const double crosswind_turn = airport.runways.at(static_cast<size_t>(runway)).length + 300.0;
  return std::min(airport.landing.past_threshold_max, 0.5 * crosswind_turn);
}

ReferencePath pattern_circuit(const Airport& airport, int runway, double spacing) {
  const Runway& rwy = airport.runway(runway, "pattern_circuit");
  if (!(spacing > 0.0)) throw std::invalid_argument("pattern_circuit: spacing must be positive");
  const Eigen::Vector2d d = rwy.direction(), n = rwy.pattern_normal(), t = rwy.threshold;
  const double field = airport.field_elevation, pattern = airport.pattern_altitude_msl();
  const double offset = airport.pattern.downwind_offset;
  // The glide path's height at the threshold and at the base turn: on the
  // landing definition's glide path plus half its band above it.
  const double above = 0.5 * airport.landing.above_glide_path;
  const double gp = std::tan(airport.landing.glide_path);
  const double crosswind_turn = rwy.length + 300.0;  // past the departure end
  // The circuit is a loop (ReferencePath::closed): an aircraft on short final
  // is walked on past the threshold along the runway, level over the part of
  // it where the landing definition still counts samples, then up the
  // upwind; it is never held at the threshold point, which taught p_r to
  // point the aircraft at it from the side instead of lining up (#14).
  const double touchdown = circuit_touchdown_length(airport, runway);
  auto at = [&](double along, double side, double z) {
    const Eigen::Vector2d p = t + along * d + side * n;
    return Eigen::Vector3d(p.x(), p.y(), z);
  };
  // The base leg lies two turn radii beyond the base extension: after the
  // rounded turn onto final there is a straight final of base_extension plus
  // one turn radius, room to take out an overshoot of the turn before the
  // last 1/4 mile (which must be flown established) begins.
  const double far = circuit_final_length(airport) + kTurnRadius;
  const std::vector<Eigen::Vector3d> corners = {
      at(0.0, 0.0, field + above),                             // threshold
      at(touchdown, 0.0, field + above),                       // level over the touchdown zone
      at(crosswind_turn, 0.0, pattern - 91.44),                // upwind: within 300 ft of pattern altitude
      at(crosswind_turn, offset, pattern),                     // crosswind
      at(0.0, offset, pattern),                                // downwind, abeam the threshold
      at(-far, offset, field + gp * (far + offset) + above),   // downwind end: the descent began abeam
      at(-far, 0.0, field + gp * far + above),                 // base, onto the extended centreline
      at(0.0, 0.0, field + above),                             // final on the glide path
  };
  // Corners are flown as turns of kTurnRadius (pilots lead a turn to roll
  // out on the next leg; a sharp corner would teach p_r to overshoot the
  // final): each interior corner is replaced by the circular arc tangent to
  // both legs, its height interpolated between the tangent points.
  std::vector<Eigen::Vector3d> pts;
  auto straight = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int k = 0; k < steps; ++k) pts.push_back(a + (b - a) * (static_cast<double>(k) / steps));
  };
  Eigen::Vector3d from = corners.front();
  for (size_t c = 1; c + 1 < corners.size(); ++c) {
    const Eigen::Vector3d a = corners[c - 1], b = corners[c], next = corners[c + 1];
    const Eigen::Vector2d u = (b - a).head<2>().normalized(), w = (next - b).head<2>().normalized();
    const double turn = std::atan2(u.x() * w.y() - u.y() * w.x(), u.dot(w));  // signed, left positive
    const double tangent = kTurnRadius * std::tan(0.5 * std::abs(turn));
    const double in_len = (b - a).head<2>().norm(), out_len = (next - b).head<2>().norm();
    const Eigen::Vector3d p1 = b + (a - b) * (tangent / in_len), p2 = b + (next - b) * (tangent / out_len);
    straight(from, p1);
    const Eigen::Vector2d normal = (turn > 0.0 ? 1.0 : -1.0) * Eigen::Vector2d(-u.y(), u.x());
    const Eigen::Vector2d centre = p1.head<2>() + kTurnRadius * normal;
    const double arc = kTurnRadius * std::abs(turn);
    const int steps = std::max(1, static_cast<int>(std::ceil(arc / spacing)));
    const double start_angle = std::atan2(p1.y() - centre.y(), p1.x() - centre.x());
    for (int k = 0; k < steps; ++k) {
      const double f = static_cast<double>(k) / steps, angle = start_angle + f * turn;
      pts.emplace_back(centre.x() + kTurnRadius * std::cos(angle), centre.y() + kTurnRadius * std::sin(angle),
                       p1.z() + f * (p2.z() - p1.z()));
    }
    from = p2;
  }
  straight(from, corners.back());
  pts.push_back(corners.back());
  Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) m.col(static_cast<Eigen::Index>(i)) = pts[i];
  return ReferencePath::from_points(PathKind::kArrival, runway, -1, m);
}

}  // namespace sorts
