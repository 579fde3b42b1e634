#include "sorts/cornered_escape.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>

#include "sorts/trajectory.h"
#include "sorts/units.h"

namespace sorts {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Closest horizontal distance of row a of `fan` to the given motions, samples first..S-1.
double closest_to_given(const SuccessorTrajectories& fan, int a, const ObstacleSet& given, double* at_end,
                        int first = 1) {
  const int S = static_cast<int>(fan.x.cols());
  double closest = kInf, end = kInf;
  for (int o = 0; o < given.size(); ++o) {
    const double* x = given.x(o);
    const double* y = given.y(o);
    for (int k = first; k < S; ++k) {
      const double d = std::hypot(fan.x(a, k) - x[k], fan.y(a, k) - y[k]);
      closest = std::min(closest, d);
      if (k == S - 1) end = std::min(end, d);
    }
  }
  if (at_end) *at_end = end;
  return closest;
}

Pose pose_of(const AgentInput& a) { return Pose{a.pose.position, units::wrap_angle(a.pose.heading)}; }

void add_straight_on(const AgentInput& a, const PrimitiveLibrary& library, ObstacleSet& set) {
  double* x = set.add_x();
  constant_velocity_samples(library, a.pose.position, a.pose.heading, a.airspeed, a.vertical_rate, 0.0, x,
                            set.last_y(), set.last_z());
  set.finish_last();
}

}  // namespace

EscapeChoice widest_escape(const SuccessorTrajectories& own, const ObstacleSet& given, bool from_start) {
  EscapeChoice best;
  best.closest = -kInf;
  double best_end = -kInf;
  for (int a = 0; a < own.x.rows(); ++a) {
    double end = 0.0;
    const double closest = closest_to_given(own, a, given, &end, from_start ? 0 : 1);
    if (closest > best.closest || (!from_start && closest == best.closest && end > best_end)) {
      best.primitive = a;
      best.closest = closest;
      best_end = end;
    }
  }
  return best;
}

JointEscape joint_escape(const SuccessorTrajectories& first, const SuccessorTrajectories& second,
                         const ObstacleSet& given) {
  const int A = static_cast<int>(first.x.rows()), B = static_cast<int>(second.x.rows());
  const int S = static_cast<int>(first.x.cols());
  // Each move's distance to everyone else bounds every pair it is in.
  std::vector<double> to_given_first(static_cast<size_t>(A)), to_given_second(static_cast<size_t>(B));
  for (int a = 0; a < A; ++a) to_given_first[static_cast<size_t>(a)] = closest_to_given(first, a, given, nullptr);
  for (int b = 0; b < B; ++b) to_given_second[static_cast<size_t>(b)] = closest_to_given(second, b, given, nullptr);
  JointEscape best;
  best.closest = -kInf;
  for (int a = 0; a < A; ++a) {
    const double bound_a = to_given_first[static_cast<size_t>(a)];
    if (bound_a <= best.closest) continue;  // no pair with this move can do better
    for (int b = 0; b < B; ++b) {
      double closest = std::min(bound_a, to_given_second[static_cast<size_t>(b)]);
      if (closest <= best.closest) continue;
      for (int k = 1; k < S && closest > best.closest; ++k) {
        closest = std::min(closest, std::hypot(first.x(a, k) - second.x(b, k), first.y(a, k) - second.y(b, k)));
      }
      if (closest > best.closest) {
        best.first = a;
        best.second = b;
        best.closest = closest;
      }
    }
  }
  return best;
}

bool cornered_by(const Situation& s, int i, int j, const PrimitiveLibrary& library, SeparationChecker& checker) {
  const AgentInput& me = s.agents[static_cast<size_t>(i)];
  SuccessorTrajectories fan;
  library.place_all(pose_of(me), fan);
  ObstacleSet other;
  other.reset(library.samples());
  add_straight_on(s.agents[static_cast<size_t>(j)], library, other);
  std::vector<uint8_t> conflict(static_cast<size_t>(library.size()), 0);
  return checker.prune(me.pose.position, fan, other, conflict.data()) == library.size();
}

int escape_partner(const Situation& s, int ego, const PrimitiveLibrary& library, SeparationChecker& checker) {
  const int n = static_cast<int>(s.agents.size());
  auto coordinates = [&](int i) {
    const AgentInput& a = s.agents[static_cast<size_t>(i)];
    return (i == ego || a.autonomous) && !a.on_runway();
  };
  // Candidate pairs, in the order every planner sorts them: nearest first, then by ids.
  std::vector<std::tuple<double, int, int, int, int>> pairs;  // distance, lower id, higher id, i, j
  for (int i = 0; i < n; ++i) {
    if (!coordinates(i)) continue;
    for (int j = i + 1; j < n; ++j) {
      if (!coordinates(j)) continue;
      const AgentInput& a = s.agents[static_cast<size_t>(i)];
      const AgentInput& b = s.agents[static_cast<size_t>(j)];
      const double d = std::hypot(a.pose.position.x() - b.pose.position.x(), a.pose.position.y() - b.pose.position.y());
      pairs.emplace_back(d, std::min(a.id, b.id), std::max(a.id, b.id), i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> matched(static_cast<size_t>(n), false);
  for (const auto& pair : pairs) {
    const int i = std::get<3>(pair), j = std::get<4>(pair);
    if (matched[static_cast<size_t>(i)] || matched[static_cast<size_t>(j)]) continue;
    if (!cornered_by(s, i, j, library, checker) || !cornered_by(s, j, i, library, checker)) continue;
    matched[static_cast<size_t>(i)] = matched[static_cast<size_t>(j)] = true;
    if (i == ego) return j;
    if (j == ego) return i;
  }
  return -1;
}

int coordinated_escape(const Situation& s, int ego, int partner, const PrimitiveLibrary& library) {
  const bool ego_first = s.agents[static_cast<size_t>(ego)].id < s.agents[static_cast<size_t>(partner)].id;
  const int first = ego_first ? ego : partner, second = ego_first ? partner : ego;
  SuccessorTrajectories first_fan, second_fan;
  library.place_all(pose_of(s.agents[static_cast<size_t>(first)]), first_fan);
  library.place_all(pose_of(s.agents[static_cast<size_t>(second)]), second_fan);
  // Everyone else flying straight on, in id order (the situation's order may differ between planners).
  std::vector<std::pair<int, int>> others;  // id, situation index
  for (int k = 0; k < static_cast<int>(s.agents.size()); ++k) {
    if (k != first && k != second) others.emplace_back(s.agents[static_cast<size_t>(k)].id, k);
  }
  std::sort(others.begin(), others.end());
  ObstacleSet given;
  given.reset(library.samples());
  for (const auto& [id, k] : others) add_straight_on(s.agents[static_cast<size_t>(k)], library, given);
  const JointEscape j = joint_escape(first_fan, second_fan, given);
  return ego_first ? j.first : j.second;
}

}  // namespace sorts
