// Fixture-grade evaluators for tests and the benchmark: analytic,
// deterministic and cheap, so the planner can be exercised without the cost
// map, the reference-path set or the intent network. They are NOT the
// project's models (those are sorts::CostMap, sorts::ReferencePathSet and the
// intent service); they only have the right shape and plausible behaviour.
#pragma once

#include <map>
#include <vector>

#include <Eigen/Core>

#include "sorts/airport.h"
#include "sorts/evaluators.h"
#include "sorts/primitive_library.h"

namespace sorts {
namespace standin {

using Polyline = std::vector<Eigen::Vector3d>;

// A pattern-shaped approach to `runway`: 45-degree entry, downwind at pattern
// altitude, base, final descending to the threshold.
Polyline approach_path(const Airport& airport, int runway);

// Closest point of a polyline: distance (vertical differences weighted by
// `z_weight`), arc length along it, and the direction of that segment.
struct PolylinePoint {
  double distance = 0.0;
  double arc = 0.0;
  double heading = 0.0;
};
PolylinePoint closest_point(const Polyline& line, const Eigen::Vector3d& p, double z_weight);
double polyline_length(const Polyline& line);
// The point `arc` metres along the polyline (clamped to its ends).
Eigen::Vector3d point_at_arc(const Polyline& line, double arc);

// p_theta stand-in: softmax over primitives of minus the squared distance
// between each primitive's end point and the constant-velocity extrapolation
// of the mover's track (sigma), plus a pull towards its goal runway's final
// approach fix (goal_weight per km of distance).
class AnalyticIntentModel : public IntentModel {
 public:
  AnalyticIntentModel(const PrimitiveLibrary& library, const Airport& airport, int history_length = 11,
                      double sigma = 500.0, double goal_weight = 0.3);
  int history_length() const override { return history_length_; }
  void predict(const IntentBatch& batch, Eigen::Ref<PrimitiveRows> out) override;
  long nodes_seen() const { return nodes_seen_; }
  long calls() const { return calls_; }

 private:
  const PrimitiveLibrary& library_;
  std::vector<Eigen::Vector2d> goal_fix_;  // per runway
  int history_length_;
  double sigma_, goal_weight_;
  Eigen::ArrayXd end_x_, end_y_, score_;  // body-frame end points, scratch
  long nodes_seen_ = 0, calls_ = 0;
};

// v(s) stand-in, in [0, 1]: progress along the approach path of the runway
// in use (wind_sign >= 0: runway_positive, else runway_negative), times
// closeness to it and heading agreement (squared), plus a weak pull to the threshold
// everywhere.
class AnalyticValueModel : public ValueModel {
 public:
  AnalyticValueModel(const Airport& airport, int runway_positive, int runway_negative, double sigma = 400.0);
  double value(const Eigen::Vector3d& position, double heading, int wind_sign) const override;

 private:
  const Airport& airport_;
  Polyline path_[2];
  double length_[2];
  int runway_[2];
  double sigma_;
};

// The same value everywhere (tests where only separation should matter).
class ConstantValueModel : public ValueModel {
 public:
  explicit ConstantValueModel(double v) : v_(v) {}
  double value(const Eigen::Vector3d&, double, int) const override { return v_; }

 private:
  double v_;
};

// p_r stand-in: softmax of minus the mean distance (over a few samples)
// between each primitive's future and the agent's polyline followed from its
// closest point for the same distance flown; paths are looked up by agent id
// first, then by goal runway.
class PolylineReferenceModel : public ReferenceModel {
 public:
  explicit PolylineReferenceModel(double temperature = 150.0, double z_weight = 3.0)
      : temperature_(temperature), z_weight_(z_weight) {}
  void set_runway_path(int runway, Polyline path) { by_runway_[runway] = std::move(path); }
  void set_agent_path(int id, Polyline path) { by_agent_[id] = std::move(path); }
  // Throws std::out_of_range when neither the agent nor its runway has a path.
  void distribution(const AgentKey& agent, const Pose& start, const SuccessorTrajectories& successors,
                    Eigen::Ref<Eigen::ArrayXd> out) const override;

 private:
  double temperature_, z_weight_;
  std::map<int, Polyline> by_runway_, by_agent_;
};

}  // namespace standin
}  // namespace sorts
