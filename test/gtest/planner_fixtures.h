// Shared set-up for the planner tests: the project's airport and primitive
// library, agents with straight-line tracks, and closed-loop execution of a
// chosen primitive (the planner's decision flown for one decision interval).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sorts/config_yaml.h"
#include "sorts/situation.h"
#include "sorts/trajectory.h"
#include "sorts/units.h"

namespace fixtures {

inline const sorts::Airport& airport() {
  static const sorts::Airport a = sorts::load_airport(std::string(SORTS_SOURCE_DIR) + "/config/airport.yaml");
  return a;
}

inline const sorts::PrimitiveLibrary& library() {
  static const sorts::PrimitiveLibrary lib(
      sorts::load_primitive_config(std::string(SORTS_SOURCE_DIR) + "/config/primitives.yaml"));
  return lib;
}

// An aircraft that has flown straight and level at `airspeed` for the last
// `history` seconds and is now at `position` heading `heading`.
inline sorts::AgentInput straight_agent(int id, const Eigen::Vector3d& position, double heading,
                                        double airspeed, int goal_runway, bool ego, int history = 11) {
  sorts::AgentInput a;
  a.id = id;
  a.pose.position = position;
  a.pose.heading = heading;
  a.airspeed = airspeed;
  a.goal_runway = goal_runway;
  a.is_ego = ego;
  const Eigen::Vector3d v(airspeed * std::cos(heading), airspeed * std::sin(heading), 0.0);
  for (int k = history - 1; k >= 0; --k) a.history.push_back(position - k * v);
  return a;
}

// Flies `primitive` from the agent's pose for `seconds` (1 Hz), appending
// the 1 Hz positions to its history (kept to the last 30) and to `trace`.
inline void fly(sorts::AgentInput& a, int primitive, double seconds, std::vector<Eigen::Vector3d>* trace,
                std::vector<double>* headings = nullptr) {
  const sorts::PrimitiveLibrary& lib = library();
  const sorts::Pose start = a.pose;
  for (int k = 1; k <= static_cast<int>(std::lround(seconds)); ++k) {
    const sorts::Pose p = sorts::primitive_pose_at(lib, primitive, start, k);
    a.history.push_back(p.position);
    if (trace) trace->push_back(p.position);
    if (headings) headings->push_back(p.heading);
  }
  while (a.history.size() > 30) a.history.erase(a.history.begin());
  a.pose = sorts::primitive_pose_at(lib, primitive, start, seconds);
  a.airspeed = lib.spec(primitive).airspeed;
  a.vertical_rate = lib.spec(primitive).vertical_rate;
}

// Primitive id closest to (airspeed, bank, vertical rate).
inline int primitive_id(double airspeed, double bank, double vertical_rate) {
  const sorts::PrimitiveLibrary& lib = library();
  int best = 0;
  double err = 1e18;
  for (int i = 0; i < lib.size(); ++i) {
    const auto& s = lib.spec(i);
    const double e = std::abs(s.airspeed - airspeed) + 100.0 * std::abs(s.bank - bank) +
                     std::abs(s.vertical_rate - vertical_rate);
    if (e < err) {
      err = e;
      best = i;
    }
  }
  return best;
}

}  // namespace fixtures
