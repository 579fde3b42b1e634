#include "sorts/situation.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace sorts {
namespace {

[[noreturn]] void fail(const AgentInput& a, size_t index, const std::string& what) {
  std::ostringstream msg;
  msg << "situation: agent " << index << " (id " << a.id << ") " << what;
  throw std::invalid_argument(msg.str());
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

int Situation::ego_index() const {
  int ego = -1;
  for (size_t i = 0; i < agents.size(); ++i) {
    if (!agents[i].is_ego) continue;
    if (ego >= 0) throw std::invalid_argument("situation: more than one agent is marked as ego");
    ego = static_cast<int>(i);
  }
  if (ego < 0) throw std::invalid_argument("situation: no agent is marked as ego");
  return ego;
}

Eigen::Vector3d track_position(const AgentInput& a, double seconds_ago) {
  const auto& h = a.history;
  if (h.empty()) throw std::invalid_argument("track_position: the agent has no history");
  const double idx = static_cast<double>(h.size() - 1) - seconds_ago;
  if (idx >= 0.0) {
    const size_t k = static_cast<size_t>(std::floor(idx));
    if (k + 1 >= h.size()) return h.back();
    const double f = idx - static_cast<double>(k);
    return (1.0 - f) * h[k] + f * h[k + 1];
  }
  Eigen::Vector3d v;
  if (h.size() >= 2) {
    v = h[1] - h[0];
  } else {
    const double w = std::min(std::abs(a.vertical_rate), a.airspeed);
    const double vh = std::sqrt(a.airspeed * a.airspeed - w * w);
    v = Eigen::Vector3d(vh * std::cos(a.pose.heading), vh * std::sin(a.pose.heading), a.vertical_rate);
  }
  return h.front() + idx * v;
}

double runway_free_at(const Situation& s, const Airport& airport, int runway) {
  // A runway and its reciprocal are one strip (Airport::on_runway tests it).
  double free_at = -std::numeric_limits<double>::infinity();
  for (const AgentInput& a : s.agents) {
    if (a.on_runway() && airport.on_runway(runway, a.pose.position.head<2>())) {
      free_at = std::max(free_at, a.landed_at + airport.runway_use.occupancy);
    }
  }
  return free_at;
}

int intent_goal_code(const Airport& airport, const AgentInput& a) {
  if (!a.departing()) return a.goal_runway;
  if (a.exit_direction < 0 || a.exit_direction >= static_cast<int>(airport.entry_directions.size())) return -1;
  static const char* const kCompass[] = {"N", "NE", "E", "SE", "S", "SW", "W", "NW"};
  const std::string& name = airport.entry_directions[static_cast<size_t>(a.exit_direction)].name;
  for (int k = 0; k < 8; ++k) {
    if (name == kCompass[k]) return 2 + k;
  }
  return -1;
}

void validate_situation(const Situation& s, const Airport& airport) {
  if (s.agents.empty()) throw std::invalid_argument("situation: no agents");
  if (!std::isfinite(s.time)) throw std::invalid_argument("situation: non-finite time");
  if (!s.wind.allFinite()) throw std::invalid_argument("situation: non-finite wind");
  s.ego_index();
  std::set<int> ids;
  for (size_t i = 0; i < s.agents.size(); ++i) {
    const AgentInput& a = s.agents[i];
    if (!ids.insert(a.id).second) fail(a, i, "has the same id as an earlier agent");
    if (!finite(a.pose.position)) fail(a, i, "has a non-finite position");
    if (!std::isfinite(a.pose.heading)) fail(a, i, "has a non-finite heading");
    if (a.on_runway()) {
      if (!std::isfinite(a.landed_at)) fail(a, i, "has a non-finite landing time");
      if (a.is_ego) fail(a, i, "is the ego and on the runway: it has landed, there is nothing to plan");
      if (!std::isfinite(a.airspeed) || a.airspeed < 0.0) fail(a, i, "needs a finite airspeed >= 0");
    } else if (!std::isfinite(a.airspeed) || a.airspeed <= 0.0) {
      fail(a, i, "needs a finite, positive airspeed");
    }
    if (!std::isfinite(a.vertical_rate)) fail(a, i, "has a non-finite vertical rate");
    if (a.history.empty()) fail(a, i, "has no history (at least the current position is needed)");
    for (size_t k = 0; k < a.history.size(); ++k) {
      if (!finite(a.history[k])) fail(a, i, "has a non-finite history sample " + std::to_string(k));
    }
    if (a.goal_runway < 0 || a.goal_runway >= static_cast<int>(airport.runways.size())) {
      fail(a, i, "has an unknown goal runway index " + std::to_string(a.goal_runway) + " (airport has " +
                     std::to_string(airport.runways.size()) + " runways)");
    }
    if (a.task != Task::kArrival && a.task != Task::kDeparture) {
      fail(a, i, "has an unknown task " + std::to_string(static_cast<int>(a.task)));
    }
    if (a.exit_direction < -1 || a.exit_direction >= static_cast<int>(airport.entry_directions.size())) {
      fail(a, i, "has an unknown exit direction index " + std::to_string(a.exit_direction) + " (airport has " +
                     std::to_string(airport.entry_directions.size()) + " entry directions; -1: not known)");
    }
    if (!a.departing() && a.exit_direction != -1) {
      fail(a, i, "is an arrival with an exit direction (" + std::to_string(a.exit_direction) +
                     "): only departures have one");
    }
    if (a.departing() && a.is_ego && a.exit_direction == -1) {
      fail(a, i, "is the ego and departing without an exit direction: the planner needs to know where it leaves");
    }
    // The library's size is the planner's to check (MctsPlanner::prepare).
    if (a.announced_move < -1) fail(a, i, "has an announced move " + std::to_string(a.announced_move) + " (-1: none)");
    if (a.announced_move >= 0 && a.is_ego) fail(a, i, "is the ego with an announced move: its move is ours to choose");
    if (a.announced_move >= 0 && a.on_runway()) fail(a, i, "is on the runway with an announced move: it takes no moves");
  }
}

}  // namespace sorts
