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

namespace {

// Calls f(i, closest approach of agent i to the ego) for every flying aircraft
// but the ego (on the runway, landed or rolling out, an aircraft takes no
// decisions and threatens nobody in the air).
template <typename F>
void for_each_approach_to_ego(const Situation& s, F&& f) {
  const int ego = s.ego_index();
  const AgentInput& e = s.agents[static_cast<size_t>(ego)];
  const Eigen::Vector2d pe = e.pose.position.head<2>(), ve = horizontal_velocity(e);
  for (size_t i = 0; i < s.agents.size(); ++i) {
    const AgentInput& a = s.agents[i];
    if (static_cast<int>(i) == ego || a.on_runway()) continue;
    if (!f(static_cast<int>(i), closest_approach(pe, ve, a.pose.position.head<2>(), horizontal_velocity(a)))) return;
  }
}

}  // namespace

bool ego_threatened(const Situation& s, double threat_distance, double horizon_s) {
  bool threatened = false;
  for_each_approach_to_ego(s, [&](int, const ClosestApproach& ca) {
    threatened = ca.dcpa <= threat_distance && ca.tcpa <= horizon_s;
    return !threatened;  // the first threat settles it
  });
  return threatened;
}

int closest_by_tcpa(const Situation& s, double threat_distance) {
  int best_threat = -1, best_other = -1;
  ClosestApproach bt{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double best_other_dcpa = std::numeric_limits<double>::infinity();
  for_each_approach_to_ego(s, [&](int i, const ClosestApproach& ca) {
    if (ca.dcpa <= threat_distance) {
      if (ca.tcpa < bt.tcpa || (ca.tcpa == bt.tcpa && ca.dcpa < bt.dcpa)) {
        bt = ca;
        best_threat = i;
      }
    } else if (ca.dcpa < best_other_dcpa) {
      best_other_dcpa = ca.dcpa;
      best_other = i;
    }
    return true;
  });
  return best_threat >= 0 ? best_threat : best_other;
}

}  // namespace sorts
