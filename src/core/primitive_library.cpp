#include "sorts/primitive_library.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sorts/units.h"

namespace sorts {
namespace {

void require(bool condition, const std::string& what) {
  if (!condition) throw std::invalid_argument("primitive library: " + what);
}

// Horizontal displacement of a coordinated turn at constant horizontal speed
// vh and yaw rate r after time t, starting at the origin heading +x.
// For |r t| small the closed form loses precision, so a series is used.
void turn_displacement(double vh, double r, double t, double* x, double* y) {
  const double a = r * t;
  if (std::abs(a) < 1e-6) {
    *x = vh * t * (1.0 - a * a / 6.0);
    *y = vh * t * (a / 2.0);
    return;
  }
  *x = vh / r * std::sin(a);
  *y = vh / r * (1.0 - std::cos(a));
}

}  // namespace

PrimitiveLibrary::PrimitiveLibrary(const PrimitiveLibraryConfig& config) : config_(config) {
  require(!config.airspeeds.empty(), "no airspeeds");
  require(!config.banks.empty(), "no bank angles");
  require(!config.vertical_rates.empty(), "no vertical rates");
  require(config.samples >= 2, "samples must be at least 2");
  require(std::isfinite(config.duration) && config.duration > 0.0, "duration must be positive");
  require(std::isfinite(config.gravity) && config.gravity > 0.0, "gravity must be positive");
  require(std::isfinite(config.turn_for) && config.turn_for >= 0.0, "turn_for must be 0 (whole primitives) or positive");
  for (double v : config.airspeeds) require(std::isfinite(v) && v > 0.0, "airspeeds must be positive");
  for (double b : config.banks) {
    require(std::isfinite(b) && std::abs(b) < units::deg(80.0), "bank angles must be within +-80 deg");
  }
  for (double w : config.vertical_rates) {
    require(std::isfinite(w), "vertical rates must be finite");
    for (double v : config.airspeeds) {
      std::ostringstream msg;
      msg << "vertical rate " << w << " m/s is not below airspeed " << v << " m/s";
      require(std::abs(w) < v, msg.str());
    }
  }

  const int n = static_cast<int>(config.airspeeds.size() * config.banks.size() *
                                 config.vertical_rates.size());
  const int s = config.samples;
  specs_.reserve(static_cast<size_t>(n));
  body_x_.resize(n, s);
  body_y_.resize(n, s);
  body_z_.resize(n, s);

  for (size_t iv = 0; iv < config.airspeeds.size(); ++iv) {
    for (size_t ib = 0; ib < config.banks.size(); ++ib) {
      for (size_t iw = 0; iw < config.vertical_rates.size(); ++iw) {
        const double v = config.airspeeds[iv];
        const double bank = config.banks[ib];
        const double w = config.vertical_rates[iw];
        // Airspeed is along the flight path: the horizontal share shrinks in a climb or descent.
        const double vh = std::sqrt(v * v - w * w);
        const double r = config.gravity * std::tan(bank) / vh;
        const int row = static_cast<int>(specs_.size());
        specs_.push_back(PrimitiveSpec{v, bank, w, r, static_cast<int>(iv), static_cast<int>(ib),
                                       static_cast<int>(iw)});
        // Rolled out after turn_for: straight on along the heading reached then.
        const double turn_t = turning_time(config.duration);
        double x_turn, y_turn;
        turn_displacement(vh, r, turn_t, &x_turn, &y_turn);
        for (int k = 0; k < s; ++k) {
          const double t = sample_time(k);
          double x, y;
          if (t <= turn_t) {
            turn_displacement(vh, r, t, &x, &y);
          } else {
            x = x_turn + vh * (t - turn_t) * std::cos(r * turn_t);
            y = y_turn + vh * (t - turn_t) * std::sin(r * turn_t);
          }
          body_x_(row, k) = x;
          body_y_(row, k) = y;
          body_z_(row, k) = w * t;
        }
      }
    }
  }
  group_arc_lengths();
}

void PrimitiveLibrary::group_arc_lengths() {
  const int n = size(), s = samples();
  body_arc_.resize(n, s);
  for (int row = 0; row < n; ++row) {
    double arc = 0.0;
    body_arc_(row, 0) = 0.0;
    for (int k = 1; k < s; ++k) {
      arc += Eigen::Vector3d(body_x_(row, k) - body_x_(row, k - 1), body_y_(row, k) - body_y_(row, k - 1),
                             body_z_(row, k) - body_z_(row, k - 1)).norm();
      body_arc_(row, k) = arc;
    }
  }
  // Rows with bit-identical arc lengths share a group (n is a few hundred:
  // the quadratic scan runs once, at construction).
  std::vector<int> group_of(static_cast<size_t>(n), -1);
  arc_members_.clear();
  arc_group_start_.clear();
  for (int row = 0; row < n; ++row) {
    if (group_of[static_cast<size_t>(row)] >= 0) continue;
    arc_group_start_.push_back(static_cast<int>(arc_members_.size()));
    for (int other = row; other < n; ++other) {
      if (group_of[static_cast<size_t>(other)] < 0 && (body_arc_.row(other) == body_arc_.row(row)).all()) {
        group_of[static_cast<size_t>(other)] = static_cast<int>(arc_group_start_.size()) - 1;
        arc_members_.push_back(other);
      }
    }
  }
  arc_group_start_.push_back(static_cast<int>(arc_members_.size()));
}

int PrimitiveLibrary::id(int airspeed_index, int bank_index, int vertical_rate_index) const {
  const int nb = static_cast<int>(config_.banks.size());
  const int nw = static_cast<int>(config_.vertical_rates.size());
  if (airspeed_index < 0 || airspeed_index >= static_cast<int>(config_.airspeeds.size()) ||
      bank_index < 0 || bank_index >= nb || vertical_rate_index < 0 || vertical_rate_index >= nw) {
    throw std::out_of_range("primitive library: grid index out of range");
  }
  return (airspeed_index * nb + bank_index) * nw + vertical_rate_index;
}

double PrimitiveLibrary::sample_time(int k) const {
  return config_.duration * static_cast<double>(k) / static_cast<double>(config_.samples - 1);
}

double PrimitiveLibrary::turning_time(double t) const {
  return config_.turn_for > 0.0 ? std::min(t, config_.turn_for) : t;
}

double PrimitiveLibrary::heading_change(int id, double t) const { return spec(id).yaw_rate * turning_time(t); }

Eigen::Matrix3Xd PrimitiveLibrary::body_trajectory(int id) const {
  spec(id);  // bounds check
  Eigen::Matrix3Xd out(3, samples());
  out.row(0) = body_x_.row(id).matrix();
  out.row(1) = body_y_.row(id).matrix();
  out.row(2) = body_z_.row(id).matrix();
  return out;
}

Eigen::Matrix3Xd PrimitiveLibrary::place(int id, const Pose& start) const {
  const Eigen::Matrix3Xd body = body_trajectory(id);
  const double c = std::cos(start.heading), s = std::sin(start.heading);
  Eigen::Matrix3d rotation;
  rotation << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return (rotation * body).colwise() + start.position;
}

Pose PrimitiveLibrary::end_pose(int id, const Pose& start) const {
  const Eigen::Matrix3Xd path = place(id, start);
  Pose end;
  end.position = path.col(path.cols() - 1);
  end.heading = units::wrap_angle(start.heading + heading_change(id, config_.duration));
  return end;
}

void PrimitiveLibrary::place_all(const Pose& start, SuccessorTrajectories& out) const {
  const double c = std::cos(start.heading), s = std::sin(start.heading);
  out.x = c * body_x_ - s * body_y_ + start.position.x();
  out.y = s * body_x_ + c * body_y_ + start.position.y();
  out.z = body_z_ + start.position.z();
  out.placed_from = this;
  out.end_heading.resize(size());
  for (int i = 0; i < size(); ++i) {
    out.end_heading(i) = units::wrap_angle(start.heading + heading_change(i, config_.duration));
  }
}

}  // namespace sorts
