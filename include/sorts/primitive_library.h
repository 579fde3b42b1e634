// The motion-primitive library: the single source of truth for primitive
// kinematics. The planner expands tree nodes with it, and Python (flight
// simulator, intent model, data tools) uses the same code through the
// sorts._core binding.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sorts/pose.h"

namespace sorts {

// Parameters of the library, SI units.
struct PrimitiveLibraryConfig {
  std::vector<double> airspeeds;       // true airspeed along the flight path [m/s]
  std::vector<double> banks;           // bank angle [rad], positive = left turn
  std::vector<double> vertical_rates;  // rate of climb [m/s]
  double duration = 20.0;              // [s]
  int samples = 20;                    // evenly spaced over [0, duration], inclusive
  double gravity = 9.81;               // [m/s^2]
  // > 0: each primitive holds its bank only this long [s], then flies on
  // wings level (same airspeed and vertical rate) to `duration`: a primitive
  // as flown for one decision period and rolled out (the planner's
  // root_move: as_flown). 0 (or >= duration): the bank for the whole primitive.
  double turn_for = 0.0;
};

// The control held for the length of one primitive.
struct PrimitiveSpec {
  double airspeed;       // [m/s]
  double bank;           // [rad]
  double vertical_rate;  // [m/s]
  double yaw_rate;       // [rad/s], g tan(bank) / horizontal airspeed
  int airspeed_index;
  int bank_index;
  int vertical_rate_index;
};

class PrimitiveLibrary;

// All successor trajectories of one pose: row i is primitive i, column k is
// sample k. Allocated once and refilled, so the planner's hot path does not
// allocate.
struct SuccessorTrajectories {
  using Rows = Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Rows x, y, z;              // map-frame positions [m]
  Eigen::ArrayXd end_heading;  // heading at the end of each primitive [rad], wrapped
  // The library the rows were placed from by place_all (nullptr for rows
  // filled otherwise): a rigid copy of its body frame, so they share its
  // arc lengths (PrimitiveLibrary::body_arc_length).
  const PrimitiveLibrary* placed_from = nullptr;
};

class PrimitiveLibrary {
 public:
  // Throws std::invalid_argument with a readable reason for an unusable config
  // (empty grids, non-positive airspeed, a vertical rate not below the airspeed, ...).
  explicit PrimitiveLibrary(const PrimitiveLibraryConfig& config);

  int size() const { return static_cast<int>(specs_.size()); }
  int samples() const { return config_.samples; }
  double duration() const { return config_.duration; }
  const PrimitiveLibraryConfig& config() const { return config_; }
  const PrimitiveSpec& spec(int id) const { return specs_.at(static_cast<size_t>(id)); }

  // Id of a grid cell; the grid order of the config.
  int id(int airspeed_index, int bank_index, int vertical_rate_index) const;
  // Time of sample k [s].
  double sample_time(int k) const;
  // How far primitive `id` has turned after t seconds of it [rad] (its yaw
  // rate times t, or times turn_for after the bank is rolled out).
  double heading_change(int id, double t) const;

  // Body-frame samples (start at the origin, initial heading +x, y left, z up).
  const SuccessorTrajectories::Rows& body_x() const { return body_x_; }
  const SuccessorTrajectories::Rows& body_y() const { return body_y_; }
  const SuccessorTrajectories::Rows& body_z() const { return body_z_; }
  // Cumulative 3D arc length along each primitive's samples [m] (0 at
  // sample 0, then the sum of the distances between consecutive samples):
  // rotations and translations keep it, so it is every placed copy's too.
  const SuccessorTrajectories::Rows& body_arc_length() const { return body_arc_; }
  // The primitives grouped by identical body_arc_length rows (a left turn
  // and its mirror-image right turn share theirs, a climb and the descent
  // at the same rate too): group g is
  // arc_group_members()[arc_group_start()[g] .. arc_group_start()[g + 1]).
  const std::vector<int>& arc_group_members() const { return arc_members_; }
  const std::vector<int>& arc_group_start() const { return arc_group_start_; }
  // 3 x samples trajectory of one primitive in the body frame.
  Eigen::Matrix3Xd body_trajectory(int id) const;

  // One primitive flown from a pose: 3 x samples, map frame.
  Eigen::Matrix3Xd place(int id, const Pose& start) const;
  // The pose at the end of a primitive flown from `start`.
  Pose end_pose(int id, const Pose& start) const;
  // Every primitive flown from `start` at once (vectorised rotation and
  // translation of the whole body-frame library). `out` is resized only when
  // its shape is wrong.
  void place_all(const Pose& start, SuccessorTrajectories& out) const;

 private:
  void group_arc_lengths();  // fills body_arc_ and the groups, once
  double turning_time(double t) const;  // of the first t seconds, how long the bank is held

  PrimitiveLibraryConfig config_;
  std::vector<PrimitiveSpec> specs_;
  SuccessorTrajectories::Rows body_x_, body_y_, body_z_;
  SuccessorTrajectories::Rows body_arc_;
  std::vector<int> arc_members_, arc_group_start_;
};

}  // namespace sorts
