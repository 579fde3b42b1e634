// Unit conversions. Everything inside the system is SI (REP 103); aviation
// units appear only in config files and at the edges, converted here.
#pragma once

#include <cmath>

namespace sorts {
namespace units {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFootM = 0.3048;                   // international foot
constexpr double kKnotMps = 1852.0 / 3600.0;        // 1 kt = 1 nmi/h
constexpr double kFpmMps = kFootM / 60.0;           // 1 ft/min
constexpr double kNauticalMileM = 1852.0;

constexpr double deg(double degrees) { return degrees * kPi / 180.0; }
constexpr double to_deg(double radians) { return radians * 180.0 / kPi; }
constexpr double knots(double kt) { return kt * kKnotMps; }
constexpr double fpm(double feet_per_minute) { return feet_per_minute * kFpmMps; }
constexpr double feet(double ft) { return ft * kFootM; }

// Wraps an angle to (-pi, pi].
inline double wrap_angle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

}  // namespace units
}  // namespace sorts
