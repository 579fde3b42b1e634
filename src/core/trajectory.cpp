#include "sorts/trajectory.h"

#include <algorithm>
#include <cmath>

#include "sorts/units.h"

namespace sorts {

Pose primitive_pose_at(const PrimitiveLibrary& lib, int id, const Pose& start, double t) {
  lib.spec(id);  // bounds check, before the body-frame rows are read
  t = std::clamp(t, 0.0, lib.duration());
  const double dt = lib.duration() / (lib.samples() - 1);
  const int k = std::min(static_cast<int>(t / dt), lib.samples() - 2);
  const double f = t / dt - k;
  const double bx = (1.0 - f) * lib.body_x()(id, k) + f * lib.body_x()(id, k + 1);
  const double by = (1.0 - f) * lib.body_y()(id, k) + f * lib.body_y()(id, k + 1);
  const double bz = (1.0 - f) * lib.body_z()(id, k) + f * lib.body_z()(id, k + 1);
  const double c = std::cos(start.heading), s = std::sin(start.heading);
  Pose out;
  out.position = start.position + Eigen::Vector3d(c * bx - s * by, s * bx + c * by, bz);
  out.heading = units::wrap_angle(start.heading + lib.heading_change(id, t));
  return out;
}

void place_primitive(const PrimitiveLibrary& lib, int id, const Pose& start, double* x, double* y,
                     double* z) {
  const double c = std::cos(start.heading), s = std::sin(start.heading);
  for (int k = 0; k < lib.samples(); ++k) {
    const double bx = lib.body_x()(id, k), by = lib.body_y()(id, k);
    x[k] = start.position.x() + c * bx - s * by;
    y[k] = start.position.y() + s * bx + c * by;
    z[k] = start.position.z() + lib.body_z()(id, k);
  }
}

void constant_velocity_samples(const PrimitiveLibrary& lib, const Eigen::Vector3d& start, double heading,
                               double airspeed, double vertical_rate, double t0, double* x, double* y,
                               double* z) {
  const double w = std::clamp(vertical_rate, -airspeed, airspeed);
  const double vh = std::sqrt(std::max(0.0, airspeed * airspeed - w * w));
  const double vx = vh * std::cos(heading), vy = vh * std::sin(heading);
  for (int k = 0; k < lib.samples(); ++k) {
    const double t = t0 + lib.sample_time(k);
    x[k] = start.x() + vx * t;
    y[k] = start.y() + vy * t;
    z[k] = start.z() + w * t;
  }
}

}  // namespace sorts
