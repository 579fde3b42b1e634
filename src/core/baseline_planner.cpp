#include "sorts/baseline_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "sorts/trajectory.h"

namespace sorts {

BaselinePlanner::BaselinePlanner(const BaselineConfig& config, const PrimitiveLibrary& library,
                                 const Airport& airport, const ReferenceModel& reference, IntentModel& intent)
    : config_(config),
      library_(library),
      airport_(airport),
      reference_(reference),
      intent_(intent),
      separation_(config.separation, library) {
  if (!(config.lambda >= 0.0 && config.lambda <= 1.0)) {
    throw std::invalid_argument("baseline config: lambda must be in [0, 1]");
  }
  if (intent.history_length() < 1) throw std::invalid_argument("baseline: the intent model reads no history");
  conflict_.resize(static_cast<size_t>(library.size()));
  p_r_.resize(library.size());
  p_theta_.resize(1, library.size());
}

Decision BaselinePlanner::plan(const Situation& s) {
  const auto start = std::chrono::steady_clock::now();
  validate_situation(s, airport_);
  const int ego = s.ego_index();
  const AgentInput& e = s.agents[static_cast<size_t>(ego)];
  const int n = static_cast<int>(s.agents.size());

  batch_.num_agents = n;
  batch_.history_length = intent_.history_length();
  batch_.dt = intent_.history_dt();
  batch_.wind = s.wind;
  batch_.goals.clear();
  batch_.clear_nodes();
  for (const AgentInput& a : s.agents) {
    batch_.goals.push_back(intent_goal_code(airport_, a));
    for (int j = 0; j < batch_.history_length; ++j) {
      const Eigen::Vector3d p = track_position(a, (batch_.history_length - 1 - j) * batch_.dt);
      batch_.positions.insert(batch_.positions.end(), {p.x(), p.y(), p.z()});
    }
  }
  batch_.mover.push_back(ego);
  intent_.predict(batch_, p_theta_);

  library_.place_all(e.pose, successors_);
  reference_.distribution(AgentKey{ego, e.id, e.goal_runway, e.departing() ? PathKind::kDeparture : PathKind::kArrival},
                          e.pose, successors_, p_r_);

  Decision d;
  d.tree_agent_ids.push_back(e.id);
  std::fill(conflict_.begin(), conflict_.end(), uint8_t{0});
  if (config_.prune_separation) {
    obstacles_.reset(library_.samples());
    for (int i = 0; i < n; ++i) {
      if (i == ego) continue;
      const AgentInput& a = s.agents[static_cast<size_t>(i)];
      double* x = obstacles_.add_x();
      constant_velocity_samples(library_, a.pose.position, a.pose.heading, a.airspeed, a.vertical_rate, 0.0, x,
                                obstacles_.last_y(), obstacles_.last_z());
      obstacles_.finish_last();
    }
    d.root_pruned = separation_.prune(e.pose.position, successors_, obstacles_, conflict_.data());
  }
  const bool all_pruned = d.root_pruned == library_.size();
  d.separation_unavoidable = config_.prune_separation && all_pruned;
  double best = -1.0;
  for (int a = 0; a < library_.size(); ++a) {
    if (conflict_[static_cast<size_t>(a)] && !all_pruned) continue;
    const double score = config_.lambda * p_r_(a) + (1.0 - config_.lambda) * p_theta_(0, a);
    if (!std::isfinite(score)) throw std::runtime_error("baseline: an evaluator returned a non-finite probability");
    if (score > best) {
      best = score;
      d.primitive = a;
    }
  }
  d.top.push_back(ActionVisits{d.primitive, 0, best, p_theta_(0, d.primitive), p_r_(d.primitive)});
  d.leaves_evaluated = 1;
  d.intent_calls = 1;
  d.nodes = 1;
  d.latency_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return d;
}

}  // namespace sorts
