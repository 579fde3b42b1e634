#include "sorts/landing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sorts/airport.h"
#include "sorts/units.h"

namespace sorts {

FinalCoordinates final_coordinates(const Airport& airport, int runway, const Eigen::Vector3d& position,
                                   double course) {
  const Runway& rwy = airport.runway(runway, "landing");
  const Eigen::Vector2d d = rwy.direction();
  const Eigen::Vector2d rel = position.head<2>() - rwy.threshold;
  FinalCoordinates c;
  c.along = -rel.dot(d);
  c.cross = d.x() * rel.y() - d.y() * rel.x();
  c.height = position.z() - airport.field_elevation;
  c.course_error = units::wrap_angle(course - rwy.landing_heading);
  return c;
}

bool established_on_final(const Airport& airport, const FinalCoordinates& c, double vertical_rate) {
  const LandingCriteria& l = airport.landing;
  const double out = std::max(c.along, 0.0);
  // Written so that NaN anywhere fails a comparison and so the test.
  return c.along >= -l.past_threshold_max && c.along <= l.final_max &&
         std::abs(c.cross) <= l.cross_track + l.cross_track_per_m * out &&
         std::abs(c.course_error) <= l.course_tolerance && vertical_rate <= l.max_climb &&
         c.height >= l.height_min && c.height <= out * std::tan(l.glide_path) + l.above_glide_path &&
         c.height <= airport.pattern_altitude_agl;
}

bool advance_approach(const Airport& airport, int runway, ApproachProgress& progress,
                      const Eigen::Vector3d& position, double course, double vertical_rate) {
  const FinalCoordinates c = final_coordinates(airport, runway, position, course);
  const bool was_established = progress.established();
  const double before = progress.last_along;
  progress.last_along = c.along;
  if (!established_on_final(airport, c, vertical_rate)) {
    progress.established_since = std::numeric_limits<double>::quiet_NaN();
    return false;
  }
  if (!was_established) {
    progress.established_since = c.along;
    return false;  // a run starts here; the gate needs a run on both sides of it
  }
  const double gate = airport.landing.gate_along;
  return before > gate && c.along <= gate &&
         progress.established_since - gate >= airport.landing.min_established;
}

int first_landing(const Airport& airport, int runway, const Eigen::Matrix3Xd& positions,
                  const Eigen::VectorXd& course, const Eigen::VectorXd& vertical_rate,
                  ApproachProgress* progress) {
  const Eigen::Index n = positions.cols();
  if (course.size() != n || vertical_rate.size() != n) {
    throw std::invalid_argument("first_landing: course and vertical_rate need one value per position");
  }
  ApproachProgress p;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (advance_approach(airport, runway, p, positions.col(k), course(k), vertical_rate(k))) {
      if (progress) *progress = p;
      return static_cast<int>(k);
    }
  }
  if (progress) *progress = p;
  return -1;
}

Eigen::Matrix3Xd continue_to_gate(const Airport& airport, int runway, const Eigen::Matrix3Xd& track, double dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("continue_to_gate: dt must be positive");
  const int n = static_cast<int>(track.cols());
  if (n < 2) return track;
  const Eigen::Vector3d last = track.col(n - 1);
  const double gate = airport.landing.gate_along;
  const double along = final_coordinates(airport, runway, last, 0.0).along;
  if (!(along > gate)) return track;  // reached it (or NaN: nothing to continue)
  const int back = std::min(5, n - 1);
  const double speed = (track.col(n - 1) - track.col(n - 1 - back)).head<2>().norm() / (back * dt);
  if (!(speed > 1.0)) return track;  // standing still: it does not reach the gate
  const int extra = static_cast<int>(std::floor((along - gate) / (speed * dt))) + 1;
  Eigen::Matrix3Xd out(3, n + extra);
  out.leftCols(n) = track;
  const Eigen::Vector2d d = airport.runways[static_cast<size_t>(runway)].direction();
  for (int k = 1; k <= extra; ++k) {
    out.col(n - 1 + k) << last.head<2>() + d * (speed * dt * k), last.z();
  }
  return out;
}

void track_course_and_climb(const Eigen::Matrix3Xd& positions, double dt, Eigen::VectorXd& course,
                            Eigen::VectorXd& vertical_rate) {
  if (!(dt > 0.0)) throw std::invalid_argument("track_course_and_climb: dt must be positive");
  const int n = static_cast<int>(positions.cols());
  course.setZero(n);
  vertical_rate.setZero(n);
  if (n < 2) return;
  constexpr int kCourseHalf = 2, kClimbHalf = 5;
  for (int k = 0; k < n; ++k) {
    int a = std::max(k - kCourseHalf, 0), b = std::min(k + kCourseHalf, n - 1);
    const Eigen::Vector3d d = positions.col(b) - positions.col(a);
    course(k) = std::atan2(d.y(), d.x());
    a = std::max(k - kClimbHalf, 0);
    b = std::min(k + kClimbHalf, n - 1);
    vertical_rate(k) = (positions(2, b) - positions(2, a)) / ((b - a) * dt);
  }
}

}  // namespace sorts
