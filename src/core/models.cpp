#include "sorts/models.h"

#include "sorts/pattern_circuit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sorts {

PathReferenceModel::PathReferenceModel(const ReferencePathSet& paths, double temperature) : paths_(paths) {
  set_temperature(temperature);
  circuit_temperature_ = temperature;
}

PathReferenceModel::PathReferenceModel(const ReferencePathSet& paths, const Airport& airport, double temperature,
                                       double circuit_zone)
    : paths_(paths), circuit_zone_(circuit_zone) {
  set_temperature(temperature);
  circuit_temperature_ = temperature;
  if (!(circuit_zone >= 0.0) || !std::isfinite(circuit_zone)) {
    throw std::invalid_argument("reference model: circuit_zone must be a finite number of metres >= 0");
  }
  for (int r = 0; r < static_cast<int>(airport.runways.size()); ++r) {
    circuits_.push_back(pattern_circuit(airport, r));
    final_from_.push_back(circuits_.back().length() - circuit_final_length(airport));
    touchdown_to_.push_back(circuit_touchdown_length(airport, r));
  }
}

void PathReferenceModel::set_circuit_temperature(double temperature) {
  if (!(temperature > 0.0) || !std::isfinite(temperature)) {
    throw std::invalid_argument("reference model: circuit temperature must be a positive number of metres, not " +
                                std::to_string(temperature));
  }
  circuit_temperature_ = temperature;
}

void PathReferenceModel::set_circuit_rollout(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) {
    throw std::invalid_argument("reference model: circuit roll-out must be a finite number of seconds >= 0, not " +
                                std::to_string(seconds));
  }
  circuit_rollout_ = seconds;
}

void PathReferenceModel::set_final_temperature(double temperature) {
  if (!(temperature > 0.0) || !std::isfinite(temperature)) {
    throw std::invalid_argument("reference model: final temperature must be a positive number of metres, not " +
                                std::to_string(temperature));
  }
  final_temperature_ = temperature;
}

void PathReferenceModel::set_vertical_weight(double weight) {
  if (!(weight > 0.0) || !std::isfinite(weight)) {
    throw std::invalid_argument("reference model: vertical_weight must be a positive number, not " +
                                std::to_string(weight));
  }
  vertical_weight_ = weight;
}

void PathReferenceModel::set_temperature(double temperature) {
  if (!(temperature > 0.0) || !std::isfinite(temperature)) {
    throw std::invalid_argument("reference model: temperature must be a positive number of metres, not " +
                                std::to_string(temperature));
  }
  temperature_ = temperature;
}

void PathReferenceModel::set_agent_path(int agent_id, int path_index) {
  if (path_index < 0 || path_index >= paths_.size()) {
    throw std::out_of_range("reference model: path index " + std::to_string(path_index) + " outside the set of " +
                            std::to_string(paths_.size()) + " paths");
  }
  by_agent_[agent_id] = path_index;
}

int PathReferenceModel::path_for(const AgentKey& agent, const Eigen::Vector3d& position) const {
  return path_and_projection(agent, position, nullptr);
}

int PathReferenceModel::path_and_projection(const AgentKey& agent, const Eigen::Vector3d& position,
                                            PathProjection* on_it) const {
  const auto it = by_agent_.find(agent.id);
  if (it != by_agent_.end()) {
    if (on_it) *on_it = closest_point(paths_.path(it->second), position);
    return it->second;
  }
  // Nearest path of the agent's kind (arrival or departure) and goal runway: a handful of paths, each
  // closest_point prunes by bounding spheres, so this costs far less than
  // scoring the 252 primitives below.
  int best = -1;
  PathProjection best_p;
  best_p.distance = std::numeric_limits<double>::infinity();
  for (int i = 0; i < paths_.size(); ++i) {
    const ReferencePath& p = paths_.path(i);
    if (p.kind != agent.kind || p.runway != agent.goal_runway) continue;
    const PathProjection q = closest_point(p, position);
    if (q.distance < best_p.distance) {
      best_p = q;
      best = i;
    }
  }
  if (on_it) *on_it = best_p;
  return best;
}

const ReferencePath* PathReferenceModel::guiding_path(const AgentKey& agent, const Eigen::Vector3d& position) const {
  PathProjection at;  // where the agent projects onto its path, found with the path itself
  const int path = path_and_projection(agent, position, circuit_zone_ > 0.0 ? &at : nullptr);
  if (path < 0) return nullptr;
  const ReferencePath& own = paths_.path(path);
  // Only an arrival's base and final hand over to the circuit; a departure
  // follows its own path all the way out.
  const bool circuit = circuit_zone_ > 0.0 && own.kind == PathKind::kArrival && own.runway >= 0 &&
                       own.runway < static_cast<int>(circuits_.size()) &&
                       own.length() - at.arc_length < circuit_zone_;
  return circuit ? &circuits_[static_cast<size_t>(own.runway)] : &own;
}

double PathReferenceModel::progress(const AgentKey& agent, const Eigen::Vector3d& position) const {
  PathProjection at;
  const int path = path_and_projection(agent, position, &at);
  if (path < 0 || !position.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const double length = paths_.path(path).length();
  const double share = length > 0.0 ? std::clamp(at.arc_length / length, 0.0, 1.0) : 0.0;
  return share * std::exp(-at.distance / kProgressDistanceScale);
}

void PathReferenceModel::distribution(const AgentKey& agent, const Pose& start, const SuccessorTrajectories& succ,
                                      Eigen::Ref<Eigen::ArrayXd> out) const {
  const ReferencePath* guide = guiding_path(agent, start.position);
  if (guide == nullptr) {
    throw std::out_of_range("reference model: no reference path for aircraft " + std::to_string(agent.id) +
                            " (no assignment and no " + path_kind_name(agent.kind) + " path for runway index " +
                            std::to_string(agent.goal_runway) + ")");
  }
  const ReferencePath& ref = *guide;
  const int n = static_cast<int>(succ.x.rows());
  const bool near_runway = !circuits_.empty() && guide >= circuits_.data() && guide < circuits_.data() + circuits_.size();
  const SuccessorTrajectories* scored = &succ;
  if (near_runway && circuit_rollout_ > 0.0 && succ.placed_from != nullptr) {
    const PrimitiveLibrary& lib = *succ.placed_from;
    const int cols = static_cast<int>(succ.x.cols());
    int cut = 1;  // the first sample at or after the roll-out time (at least the second)
    while (cut < cols - 1 && lib.sample_time(cut) < circuit_rollout_ - 1e-9) ++cut;
    if (cut < cols - 1) {
      // Only the samples up to the cut are the primitive's; the rest are written below.
      rolled_.x.resize(succ.x.rows(), cols);
      rolled_.y.resize(succ.y.rows(), cols);
      rolled_.z.resize(succ.z.rows(), cols);
      rolled_.x.leftCols(cut + 1) = succ.x.leftCols(cut + 1);
      rolled_.y.leftCols(cut + 1) = succ.y.leftCols(cut + 1);
      rolled_.z.leftCols(cut + 1) = succ.z.leftCols(cut + 1);
      rolled_.placed_from = succ.placed_from;
      for (int k = cut + 1; k < cols; ++k) {
        const double steps = k - cut;
        rolled_.x.col(k) = succ.x.col(cut) + steps * (succ.x.col(cut) - succ.x.col(cut - 1));
        rolled_.y.col(k) = succ.y.col(cut) + steps * (succ.y.col(cut) - succ.y.col(cut - 1));
        rolled_.z.col(k) = succ.z.col(cut) + steps * (succ.z.col(cut) - succ.z.col(cut - 1));
      }
      scored = &rolled_;
    }
  }
  mean_aligned_distances(ref, *scored, out.head(n), vertical_weight_);
  double d_min = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) d_min = std::min(d_min, out(i));  // NaN rows do not set the minimum
  // exp(-(d - d_min) / T): the best primitive gets 1, nothing underflows for
  // the others that matter; normalised so p_r is a distribution.
  // Near the runway (guided by the circuit) the kernel is sharper: on base and
  // final a pilot holds the centreline and glide path far tighter than en
  // route, and on final (the landing funnel is 30-110 m wide) tighter still.
  double t = temperature_;
  if (near_runway) {
    t = circuit_temperature_;
    if (final_temperature_ > 0.0) {
      const size_t r = static_cast<size_t>(guide - circuits_.data());
      const PathProjection at = closest_point(*guide, start.position);
      const bool on_final = at.distance < kFinalCorridor && (at.arc_length >= final_from_[r] || at.arc_length <= touchdown_to_[r]);
      if (on_final) t = final_temperature_;
    }
  }
  const double inv_t = 1.0 / t;
  double sum = 0.0;
  for (int i = 0; i < n; ++i) {
    out(i) = std::exp(-(out(i) - d_min) * inv_t);
    sum += out(i);
  }
  out /= sum;
}

}  // namespace sorts
