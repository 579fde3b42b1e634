#include "sorts/tcpa.h"

#include <cmath>
#include <limits>

namespace sorts {

ClosestApproach closest_approach(const Eigen::Vector2d& pa, const Eigen::Vector2d& va,
                                 const Eigen::Vector2d& pb, const Eigen::Vector2d& vb) {
  const Eigen::Vector2d r = pb - pa;
  const Eigen::Vector2d v = vb - va;
  const double vv = v.squaredNorm();
  ClosestApproach out;
  // Same velocity: the distance never changes, the closest approach is now.
  out.tcpa = vv > 1e-12 ? std::max(0.0, -r.dot(v) / vv) : 0.0;
  out.dcpa = (r + out.tcpa * v).norm();
  return out;
}

Eigen::Vector2d horizontal_velocity(const AgentInput& a) {
  const double w = std::min(std::abs(a.vertical_rate), a.airspeed);
  const double vh = std::sqrt(a.airspeed * a.airspeed - w * w);
  return vh * Eigen::Vector2d(std::cos(a.pose.heading), std::sin(a.pose.heading));
}

int closest_by_tcpa(const Situation& s, double threat_distance) {
  const int ego = s.ego_index();
  const AgentInput& e = s.agents[static_cast<size_t>(ego)];
  const Eigen::Vector2d pe = e.pose.position.head<2>(), ve = horizontal_velocity(e);
  int best_threat = -1, best_other = -1;
  ClosestApproach bt{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double best_other_dcpa = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < s.agents.size(); ++i) {
    const AgentInput& a = s.agents[i];
    if (static_cast<int>(i) == ego || a.on_runway()) continue;
    const ClosestApproach ca =
        closest_approach(pe, ve, a.pose.position.head<2>(), horizontal_velocity(a));
    if (ca.dcpa <= threat_distance) {
      if (ca.tcpa < bt.tcpa || (ca.tcpa == bt.tcpa && ca.dcpa < bt.dcpa)) {
        bt = ca;
        best_threat = static_cast<int>(i);
      }
    } else if (ca.dcpa < best_other_dcpa) {
      best_other_dcpa = ca.dcpa;
      best_other = static_cast<int>(i);
    }
  }
  return best_threat >= 0 ? best_threat : best_other;
}

}  // namespace sorts
