#include "sorts/mcts_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "sorts/departure.h"
#include "sorts/pattern_circuit.h"
#include "sorts/tcpa.h"
#include "sorts/trajectory.h"
#include "sorts/units.h"

namespace sorts {
namespace {

// The pattern's etiquette (pattern speed, field crossing) binds the ego's own
// arrival only: the tree does not count on other pilots to keep to it
// (unlike the ground, which every aircraft keeps off).
bool holds_to_etiquette(const AgentInput& a) { return a.is_ego && !a.departing(); }

using Clock = std::chrono::steady_clock;

double elapsed_ms(const Clock::time_point& since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

bool is_leaf_kind(NodeKind k) { return k == NodeKind::kTerminal || k == NodeKind::kHorizon; }

}  // namespace

void validate_config(const PlannerConfig& c) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("planner config: " + what); };
  if (!std::isfinite(c.c1) || c.c1 < 0.0) bad("c1 must be finite and >= 0");
  if (!std::isfinite(c.c2) || c.c2 < 0.0) bad("c2 must be finite and >= 0");
  if (c.max_iterations < 0) bad("max_iterations must be >= 0");
  if (!std::isfinite(c.max_wall_ms) || c.max_wall_ms < 0.0) bad("max_wall_ms must be finite and >= 0");
  if (c.max_iterations == 0 && c.max_wall_ms == 0.0) bad("set max_iterations or max_wall_ms (both are 0)");
  if (c.batch_size < 1) bad("batch_size must be >= 1");
  if (!std::isfinite(c.horizon_s) || c.horizon_s <= 0.0) bad("horizon_s must be positive");
  if (c.node_capacity < 0) bad("node_capacity must be >= 0");
  if (!std::isfinite(c.decision_interval_s) || c.decision_interval_s <= 0.0) bad("decision_interval_s must be positive");
  if (!std::isfinite(c.separation.horizontal) || c.separation.horizontal <= 0.0) bad("separation must be positive");
  if (!std::isfinite(c.tcpa_threat_distance) || c.tcpa_threat_distance < 0.0) bad("tcpa_threat_distance must be >= 0");
  if (!(c.yield_risk_weight >= 0.0 && c.yield_risk_weight <= 1.0)) bad("yield_risk_weight must be in [0, 1]");
  if (!std::isfinite(c.decision_order_range) || c.decision_order_range <= 0.0) bad("decision_order_range_m must be positive");
  if (!(c.decision_order_wait_ms >= 0.0 && c.decision_order_wait_ms <= 60000.0)) {
    bad("decision_order_wait_ms must be in [0, 60000]");
  }
  if (!std::isfinite(c.goal_value) || !std::isfinite(c.collision_value) || !std::isfinite(c.boundary_value)) {
    bad("terminal values must be finite");
  }
  if (!std::isfinite(c.goal_full_final) || c.goal_full_final < 0.0) bad("goal_full_final_m must be >= 0");
  if (!(c.goal_short_final_fraction >= 0.0 && c.goal_short_final_fraction <= 1.0)) {
    bad("goal_short_final_fraction must be in [0, 1]");
  }
  if (!(c.goal_established_fraction >= 0.0 && c.goal_established_fraction < 1.0)) {
    bad("goal_established_fraction must be in [0, 1)");
  }
  if (!std::isfinite(c.terrain.height)) bad("terrain_clearance_m must be finite");
  if (!(c.runway_margin_s >= 0.0 && c.runway_margin_s < 600.0)) bad("runway_margin_s must be in [0, 600)");
  if (!(c.terrain.threshold_height >= 0.0 && c.terrain.threshold_height <= std::max(c.terrain.height, 0.0))) {
    bad("terrain_threshold_height_m must be in [0, terrain_clearance_m]");
  }
  if (!(c.terrain.floor_angle >= 0.0 && c.terrain.floor_angle < units::deg(10.0))) {
    bad("terrain_floor_angle_deg must be in [0, 10)");
  }
  if (!(c.terrain.corridor_angle >= 0.0 && c.terrain.corridor_angle < units::deg(45.0))) {
    bad("terrain_corridor_angle_deg must be in [0, 45)");
  }
  if (!std::isfinite(c.pattern_speed.max_airspeed) || c.pattern_speed.max_airspeed < 0.0) {
    bad("pattern_max_airspeed_kt must be >= 0 (0: off)");
  }
  if (!std::isfinite(c.pattern_speed.radius) || c.pattern_speed.radius <= 0.0) bad("pattern_speed_radius_m must be positive");
  if (!std::isfinite(c.field_crossing.min_height) || c.field_crossing.min_height < 0.0) {
    bad("field_crossing_above_pattern_m must be >= 0 (0: off)");
  }
  if (!std::isfinite(c.field_crossing.margin) || c.field_crossing.margin < 0.0) bad("field_crossing_margin_m must be >= 0");
}

namespace {

PrimitiveLibraryConfig root_move_config(const PrimitiveLibrary& library, const PlannerConfig& config) {
  PrimitiveLibraryConfig c = library.config();
  // A bad interval is validate_config's to report, in the constructor's body.
  if (config.root_move == RootMove::kAsFlown && config.decision_interval_s > 0.0 &&
      config.decision_interval_s < c.duration) {
    c.turn_for = config.decision_interval_s;
  }
  return c;
}

}  // namespace

MctsPlanner::MctsPlanner(const PlannerConfig& config, const PrimitiveLibrary& library, const Airport& airport,
                         const ValueModel& value, const ReferenceModel& reference, IntentModel& intent)
    : config_(config),
      library_(library),
      root_library_(root_move_config(library, config)),
      airport_(airport),
      value_(value),
      reference_(reference),
      intent_(intent),
      separation_(config.separation, library) {
  validate_config(config);
  if (intent.history_length() < 1) throw std::invalid_argument("planner: the intent model reads no history");
  if (!(intent.history_dt() > 0.0)) throw std::invalid_argument("planner: intent history dt must be positive");
  conflict_.resize(static_cast<size_t>(library.size()));
  const size_t slots = static_cast<size_t>(config_.batch_size) + 1;  // a batch, or the root alone
  yield_pending_.assign(slots, 0);
  yield_masks_.assign(slots * static_cast<size_t>(library.size()), 0);
  yield_straight_masks_.assign(static_cast<size_t>(kMaxTreeAgents) * static_cast<size_t>(library.size()), 0);
  p_r_.resize(library.size());
  for (int r = 0; r < static_cast<int>(airport.runways.size()); ++r) circuits_.push_back(pattern_circuit(airport, r));
}

MctsPlanner::~MctsPlanner() = default;

// ---- Per-decision set-up -------------------------------------------------------------

void MctsPlanner::prepare(const Situation& s) {
  validate_situation(s, airport_);
  situation_ = &s;
  std::fill(std::begin(yield_straight_ready_), std::end(yield_straight_ready_), 0);
  const int n = static_cast<int>(s.agents.size());
  any_announced_ = false;
  for (const AgentInput& a : s.agents) {
    if (a.announced_move >= library_.size()) {
      throw std::invalid_argument("planner: aircraft " + std::to_string(a.id) + " announced move " +
                                  std::to_string(a.announced_move) + ", not in the library (" +
                                  std::to_string(library_.size()) + " primitives)");
    }
    any_announced_ = any_announced_ || a.announced_move >= 0;
  }
  const int ego = s.ego_index();
  tree_agents_.assign(1, ego);
  if (config_.tree_agents == TreeAgentsRule::kAll) {
    // Aircraft on the runway are never tree agents: they do not count.
    const int flying = static_cast<int>(std::count_if(s.agents.begin(), s.agents.end(),
                                                      [](const AgentInput& a) { return !a.on_runway(); }));
    if (flying > kMaxTreeAgents) {
      throw std::invalid_argument("planner: " + std::to_string(flying) + " aircraft do not fit one tree (at most " +
                                  std::to_string(kMaxTreeAgents) + "); use the closest-by-TCPA rule");
    }
    for (int i = 0; i < n; ++i) {
      if (i != ego && !s.agents[static_cast<size_t>(i)].on_runway()) tree_agents_.push_back(i);
    }
  } else {
    const int other = closest_by_tcpa(s, config_.tcpa_threat_distance);
    if (other >= 0) tree_agents_.push_back(other);
  }
  // Pattern speed and the field crossing are the pattern's etiquette; they
  // yield to separation while another flying aircraft's straight-line
  // closest approach to the ego comes within tcpa_threat_distance inside the
  // horizon. Then the field may be crossed low, and the ego may keep the
  // speed it has (slowing down into a conflict is no way clear: three
  // aircraft converging near the field came within 383 m so), but not speed
  // up past the limit (freeing every speed lost the limit's gain on finals).
  const bool threatened = ego_threatened(s, config_.tcpa_threat_distance, config_.horizon_s);
  field_crossing_applies_ = !threatened;
  speed_limit_ = threatened ? kept_speed_limit(config_.pattern_speed, s.agents[static_cast<size_t>(ego)].airspeed)
                            : config_.pattern_speed;
  tree_slot_.assign(static_cast<size_t>(n), -1);
  for (size_t j = 0; j < tree_agents_.size(); ++j) tree_slot_[static_cast<size_t>(tree_agents_[j])] = static_cast<int>(j);
  other_agents_.clear();
  for (int i = 0; i < n; ++i) {
    if (tree_slot_[static_cast<size_t>(i)] < 0) other_agents_.push_back(i);
  }

  // Aircraft on the runway keep it (and its reciprocal) occupied until they
  // turn off; after that they are no obstacle. A departure on its take-off
  // roll is on the runway in the picture too (landed_at = when it was first
  // seen there) and is treated alike: it holds the strip until landed_at +
  // occupancy, about when a light single has rolled, lifted off and climbed
  // out past the departure end, and it rolls on at constant velocity until
  // then. That errs on the safe side for arrivals (nobody counts on it
  // leaving sooner); once airborne it is no longer on_runway in the next
  // picture and becomes flying traffic (a tree agent or a predicted other),
  // which occupies no runway.
  runway_free_at_.resize(airport_.runways.size());
  for (size_t r = 0; r < airport_.runways.size(); ++r) runway_free_at_[r] = runway_free_at(s, airport_, static_cast<int>(r));
  other_gone_at_.clear();
  for (int i : other_agents_) {
    const AgentInput& a = s.agents[static_cast<size_t>(i)];
    other_gone_at_.push_back(a.on_runway() ? a.landed_at + airport_.runway_use.occupancy
                                           : std::numeric_limits<double>::infinity());
  }

  sequence_ = landing_sequence(s, airport_, circuits_);

  root_time_ = s.time;
  max_steps_ = std::max(1, static_cast<int>(std::ceil(config_.horizon_s / library_.duration() - 1e-9)));
  moves_.assign(tree_agents_.size() * static_cast<size_t>(max_steps_), Move{});

  batch_.num_agents = n;
  batch_.history_length = intent_.history_length();
  batch_.dt = intent_.history_dt();
  batch_.wind = s.wind;
  batch_.goals.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) batch_.goals[static_cast<size_t>(i)] = intent_goal_code(airport_, s.agents[static_cast<size_t>(i)]);
  batch_.clear_nodes();
  batch_.positions.reserve(static_cast<size_t>(config_.batch_size) * n * batch_.history_length * 3);
  batch_.mover.reserve(static_cast<size_t>(config_.batch_size));
  batch_nodes_.clear();
  batch_nodes_.reserve(static_cast<size_t>(config_.batch_size));
  if (intent_out_.rows() < std::max(config_.batch_size, n) || intent_out_.cols() != library_.size()) {
    intent_out_.resize(std::max(config_.batch_size, n), library_.size());
  }
  rng_ = splitmix(config_.seed);
  iterations_ = leaves_evaluated_ = intent_calls_ = 0;
  predict_others();
}

void MctsPlanner::predict_others() {
  const int S = library_.samples();
  const double D = library_.duration();
  const size_t per_agent = static_cast<size_t>(max_steps_) * 3 * S;
  other_samples_.assign(other_agents_.size() * per_agent, 0.0);
  for (size_t o = 0; o < other_agents_.size(); ++o) {
    const AgentInput& a = situation_->agents[static_cast<size_t>(other_agents_[o])];
    if (a.announced_move >= 0) {
      // Its move over the first span is known; straight on after it, at
      // that move's airspeed and vertical rate.
      const PrimitiveSpec& p = library_.spec(a.announced_move);
      const Pose end = library_.end_pose(a.announced_move, a.pose);
      double* x = other_samples_.data() + o * per_agent;
      place_primitive(library_, a.announced_move, a.pose, x, x + S, x + 2 * S);
      for (int k = 1; k < max_steps_; ++k) {
        x = other_samples_.data() + o * per_agent + static_cast<size_t>(k) * 3 * S;
        constant_velocity_samples(library_, end.position, end.heading, p.airspeed, p.vertical_rate, D * (k - 1), x,
                                  x + S, x + 2 * S);
      }
      continue;
    }
    for (int k = 0; k < max_steps_; ++k) {
      double* x = other_samples_.data() + o * per_agent + static_cast<size_t>(k) * 3 * S;
      constant_velocity_samples(library_, a.pose.position, a.pose.heading, a.airspeed, a.vertical_rate, D * k, x,
                                x + S, x + 2 * S);
    }
  }
  if (config_.other_prediction != OtherAgentsPrediction::kMostLikelyIntent || other_agents_.empty()) return;

  // Chain the intent model's most likely primitive, one batched call per step
  // for all non-tree aircraft; tree aircraft count as flying straight on.
  std::vector<Pose> poses;
  for (int i : other_agents_) poses.push_back(situation_->agents[static_cast<size_t>(i)].pose);
  cv_tree_agents_ = true;
  for (int k = 0; k < max_steps_; ++k) {
    batch_.clear_nodes();
    const double now = root_time_ + D * k;
    for (size_t o = 0; o < other_agents_.size(); ++o) append_history_at(other_agents_[o], now);
    const int n = batch_.size();
    intent_.predict(batch_, intent_out_.topRows(n));
    ++intent_calls_;
    for (size_t o = 0; o < other_agents_.size(); ++o) {
      // An aircraft on the runway rolls on (its constant-velocity samples).
      const AgentInput& a = situation_->agents[static_cast<size_t>(other_agents_[o])];
      if (a.on_runway()) continue;
      int best = 0;
      intent_out_.row(static_cast<Eigen::Index>(o)).maxCoeff(&best);
      if (k == 0 && a.announced_move >= 0) best = a.announced_move;  // known, not predicted
      double* x = other_samples_.data() + o * per_agent + static_cast<size_t>(k) * 3 * S;
      place_primitive(library_, best, poses[o], x, x + S, x + 2 * S);
      poses[o] = library_.end_pose(best, poses[o]);
    }
  }
  cv_tree_agents_ = false;
  batch_.clear_nodes();
}

// ---- Positions for intent histories --------------------------------------------------

Eigen::Vector3d MctsPlanner::agent_position_at(int i, double time) const {
  const AgentInput& a = situation_->agents[static_cast<size_t>(i)];
  const double D = library_.duration();
  if (time <= root_time_ + 1e-9) return track_position(a, root_time_ - time);
  const int slot = tree_slot_[static_cast<size_t>(i)];
  const int step = std::min(static_cast<int>(std::floor((time - root_time_) / D)), max_steps_);
  const double local = time - root_time_ - D * step;
  if (slot >= 0) {
    if (cv_tree_agents_) {
      const double t = time - root_time_;
      const Eigen::Vector2d vh = horizontal_velocity(a);
      return a.pose.position + t * Eigen::Vector3d(vh.x(), vh.y(), a.vertical_rate);
    }
    const AgentNodeState& st = tree_.states(current_node_)[slot];
    if (step >= st.steps) return st.position;  // at its current time, or frozen after landing
    const Move& m = moves_[static_cast<size_t>(slot) * max_steps_ + step];
    return primitive_pose_at(moves_of(slot, step), m.primitive, m.start, local).position;
  }
  // Outside the tree: its predicted motion.
  const int S = library_.samples();
  const size_t o = static_cast<size_t>(std::find(other_agents_.begin(), other_agents_.end(), i) - other_agents_.begin());
  // A time on a step boundary is the end of the earlier step (the later one
  // may not be predicted yet while an intent chain is being built).
  const int k = std::clamp(static_cast<int>(std::ceil((time - root_time_) / D)) - 1, 0, max_steps_ - 1);
  const double u = std::clamp(time - root_time_ - D * k, 0.0, D);
  const double dt = D / (S - 1);
  const int s0 = std::min(static_cast<int>(u / dt), S - 2);
  const double f = u / dt - s0;
  const double* x = other_samples_.data() + (o * max_steps_ + static_cast<size_t>(k)) * 3 * S;
  Eigen::Vector3d p0(x[s0], x[S + s0], x[2 * S + s0]), p1(x[s0 + 1], x[S + s0 + 1], x[2 * S + s0 + 1]);
  return (1.0 - f) * p0 + f * p1;
}

void MctsPlanner::append_history_at(int mover, double now) {
  const int n = batch_.num_agents, T = batch_.history_length;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < T; ++j) {
      const Eigen::Vector3d p = agent_position_at(i, now - (T - 1 - j) * batch_.dt);
      batch_.positions.push_back(p.x());
      batch_.positions.push_back(p.y());
      batch_.positions.push_back(p.z());
    }
  }
  batch_.mover.push_back(mover);
}

// ---- Tree building -------------------------------------------------------------------

int MctsPlanner::search_capacity() const {
  if (config_.node_capacity > 0) return config_.node_capacity;
  return config_.max_iterations > 0 ? config_.max_iterations + config_.batch_size + 1 : 20000;
}

void MctsPlanner::init_root() {
  tree_.reset(static_cast<int>(tree_agents_.size()), library_.size(), search_capacity());
  const int root = tree_.add_node(-1, -1);
  for (size_t j = 0; j < tree_agents_.size(); ++j) {
    const AgentInput& a = situation_->agents[static_cast<size_t>(tree_agents_[j])];
    AgentNodeState& st = tree_.states(root)[j];
    st = AgentNodeState{};
    st.position = a.pose.position;
    st.heading = units::wrap_angle(a.pose.heading);
    st.airspeed = a.airspeed;
    st.vertical_rate = a.vertical_rate;
    st.approach = approach_so_far(a);
  }
  tree_.node(root).mover = 0;
  evaluate_values(root);
  if (expand(root)) flush_batch();
  tree_.node(root).visits = 1;
}

ApproachProgress MctsPlanner::approach_so_far(const AgentInput& a) const {
  if (a.departing()) return ApproachProgress{};  // it is not approaching anything
  Eigen::Matrix3Xd track(3, static_cast<Eigen::Index>(a.history.size()));
  for (size_t k = 0; k < a.history.size(); ++k) track.col(static_cast<Eigen::Index>(k)) = a.history[k];
  Eigen::VectorXd course, climb;
  track_course_and_climb(track, 1.0, course, climb);
  ApproachProgress p;
  for (Eigen::Index k = 0; k < track.cols(); ++k) {
    advance_approach(airport_, a.goal_runway, p, track.col(k), course(k), climb(k));
  }
  return p;
}

int MctsPlanner::next_mover(const AgentNodeState* states, int after) const {
  const int n = static_cast<int>(tree_agents_.size());
  for (int i = 1; i <= n; ++i) {
    const int j = (after + i) % n;
    if (states[j].status == AgentStatus::kFlying) return j;
  }
  return -1;
}

AgentKey MctsPlanner::agent_key(int situation_index) const {
  const AgentInput& a = situation_->agents[static_cast<size_t>(situation_index)];
  return AgentKey{situation_index, a.id, a.goal_runway, a.departing() ? PathKind::kDeparture : PathKind::kArrival};
}

void MctsPlanner::evaluate_values(int node) {
  const AgentNodeState* st = tree_.states(node);
  float* v = tree_.values(node);
  for (size_t j = 0; j < tree_agents_.size(); ++j) {
    const int si = tree_agents_[j];
    const bool departing = situation_->agents[static_cast<size_t>(si)].departing();
    if (st[j].status == AgentStatus::kReachedGoal) {
      // A departure that left through its sector, high enough, has done what
      // it came to do: the whole goal value (there is no final to grade).
      v[j] = static_cast<float>(departing ? config_.goal_value : landing_value(st[j].approach));
    } else if (st[j].status == AgentStatus::kLeftBoundary) {
      v[j] = static_cast<float>(config_.boundary_value);
    } else if (st[j].status == AgentStatus::kRunwayConflict) {
      v[j] = static_cast<float>(config_.collision_value);
    } else if (departing) {
      v[j] = static_cast<float>(departure_value(si, st[j]));
    } else {
      v[j] = static_cast<float>(flying_value(st[j]));
    }
  }
}

double MctsPlanner::departure_value(int situation_index, const AgentNodeState& agent) const {
  // Never the cost map: it counts where landing traffic flies, and a
  // departure that followed it would join the pattern rather than leave.
  const double x = reference_.progress(agent_key(situation_index), agent.position);
  if (std::isfinite(x)) return std::clamp(x, 0.0, 1.0);
  // The reference model cannot tell (no departure path): all that is known
  // is that leaving means getting out to the exit ring, so the farther from
  // the field the better. At most half of a path's full progress (a weak,
  // directionless hint, well below the goal value): the sector and height
  // are enforced by the terminal test, where a wrong-sector or low crossing
  // is worth boundary_value.
  const double r = (agent.position.head<2>() - airport_.reference_point).norm();
  return 0.5 * std::clamp(r / airport_.departure.exit_radius, 0.0, 1.0);
}

double MctsPlanner::flying_value(const AgentNodeState& agent) const {
  const double x = value_.value(agent.position, agent.heading, situation_->wind_sign);
  if (!std::isfinite(x)) throw std::runtime_error("planner: the value model returned a non-finite value");
  if (config_.goal_established_fraction <= 0.0 || !agent.approach.established()) return x;
  // A run begun too close to the gate can no longer become a landing.
  const LandingCriteria& l = airport_.landing;
  if (agent.approach.established_since - l.gate_along < l.min_established) return x;
  return std::max(x, config_.goal_established_fraction * landing_value(agent.approach));
}

double MctsPlanner::landing_value(const ApproachProgress& approach) const {
  if (config_.goal_full_final <= 0.0) return config_.goal_value;
  const double shortest = airport_.landing.min_established;
  const double run = approach.established_since - airport_.landing.gate_along;  // the final it landed from
  const double span = std::max(config_.goal_full_final - shortest, 1e-9);
  const double f = std::clamp((run - shortest) / span, 0.0, 1.0);
  return config_.goal_value * (config_.goal_short_final_fraction + (1.0 - config_.goal_short_final_fraction) * f);
}

int MctsPlanner::create_child(int parent, int action) {
  const int c = tree_.add_node(parent, action);
  if (c < 0) return -1;
  Node& nd = tree_.node(c);
  max_depth_ = std::max<int>(max_depth_, nd.depth);
  const int m = tree_.node(parent).mover;
  AgentNodeState* st = tree_.states(c);
  AgentNodeState& a = st[m];
  const Pose start{a.position, a.heading};
  const PrimitiveLibrary& lib = moves_of(m, a.steps);
  const PrimitiveSpec& spec = lib.spec(action);
  const AgentInput& input = situation_->agents[static_cast<size_t>(tree_agents_[static_cast<size_t>(m)])];
  const int runway = input.goal_runway;
  const double c0 = std::cos(start.heading), s0 = std::sin(start.heading);
  const int S = lib.samples();
  // A departure: no approach, landing or runway test. Each step from one
  // sample to the next that crosses the exit ring outward ends its flight
  // (sorts/departure.h, the judge's definition): through its exit sector and
  // high enough it has left (kReachedGoal, at that sample's time, like a
  // landing); elsewhere or too low it fails as the judge fails it
  // (kLeftBoundary). With an unknown exit (-1) every crossing that is not
  // too low is a departure (it is gone).
  if (input.departing()) {
    Eigen::Vector3d prev = start.position;
    for (int k = 1; k < S; ++k) {
      const double bx = lib.body_x()(action, k), by = lib.body_y()(action, k);
      const Eigen::Vector3d p = start.position + Eigen::Vector3d(c0 * bx - s0 * by, s0 * bx + c0 * by,
                                                                 lib.body_z()(action, k));
      const DepartureCrossing crossing = departure_crossing(airport_, input.exit_direction, prev, p);
      prev = p;
      if (crossing == DepartureCrossing::kNone) continue;
      a.position = p;
      a.heading = units::wrap_angle(start.heading + lib.heading_change(action, lib.sample_time(k)));
      a.landed_at = root_time_ + library_.duration() * a.steps + library_.sample_time(k);
      a.status = crossing == DepartureCrossing::kExit ? AgentStatus::kReachedGoal : AgentStatus::kLeftBoundary;
      break;
    }
  }
  // The move's samples (about 1 s apart) feed an arrival's approach: it lands
  // at the sample that crosses the threshold after an established final
  // (sorts/landing.h, the judge's definition); onto an occupied runway that
  // is a runway conflict.
  for (int k = 1; k < S && !input.departing(); ++k) {
    const double bx = lib.body_x()(action, k), by = lib.body_y()(action, k);
    const Eigen::Vector3d p = start.position + Eigen::Vector3d(c0 * bx - s0 * by, s0 * bx + c0 * by,
                                                               lib.body_z()(action, k));
    const double heading = start.heading + lib.heading_change(action, lib.sample_time(k));
    const double along_before = a.approach.last_along;
    const bool lands = advance_approach(airport_, runway, a.approach, p, heading, spec.vertical_rate);
    // Crossing the threshold low over the strip, descending, while it is
    // occupied is a runway conflict too, established or not: the primitives
    // only approximate the flown track (one the tree sees drift out of the
    // final may still land, as the judge sees it), and a pilot goes around
    // (climbs) rather than descend over an occupied runway.
    if (!lands && !low_over_threshold(runway, along_before, a.approach.last_along, p, spec.vertical_rate)) continue;
    const double at = root_time_ + library_.duration() * a.steps + library_.sample_time(k);
    const bool occupied = at < occupied_until(st, m, runway);
    if (!lands && !occupied) continue;  // a low pass over a free runway flies on
    a.position = p;
    a.heading = units::wrap_angle(heading);
    a.landed_at = at;
    a.status = occupied ? AgentStatus::kRunwayConflict : AgentStatus::kReachedGoal;
    break;
  }
  if (a.status == AgentStatus::kFlying) {
    const Pose end = lib.end_pose(action, start);
    a.position = end.position;
    a.heading = end.heading;
    if (airport_.outside_boundary(a.position)) a.status = AgentStatus::kLeftBoundary;
  }
  a.airspeed = spec.airspeed;
  a.vertical_rate = spec.vertical_rate;
  a.steps = static_cast<int16_t>(a.steps + 1);

  evaluate_values(c);
  if (st[0].status != AgentStatus::kFlying) {
    nd.kind = NodeKind::kTerminal;
    nd.reason = st[0].status == AgentStatus::kReachedGoal     ? TerminalReason::kGoal
                : st[0].status == AgentStatus::kRunwayConflict ? TerminalReason::kRunwayConflict
                                                               : TerminalReason::kBoundary;
    return c;
  }
  const int next = next_mover(st, m);  // the ego is flying, so there is one
  nd.mover = static_cast<int8_t>(next);
  nd.kind = st[next].steps >= max_steps_ ? NodeKind::kHorizon : NodeKind::kPending;
  return c;
}

bool MctsPlanner::low_over_threshold(int runway, double along_before, double along, const Eigen::Vector3d& p,
                                     double vertical_rate) const {
  const LandingCriteria& l = airport_.landing;
  // The along-track distances come from the approach's own update, so the
  // final's frame is computed again only at the one sample that crosses.
  if (!(along_before > l.gate_along && along <= l.gate_along)) return false;  // also NaN: no previous sample
  const FinalCoordinates c = final_coordinates(airport_, runway, p, 0.0);
  return std::abs(c.cross) <= airport_.runway_use.strip_half_width && c.height <= l.above_glide_path &&
         vertical_rate <= l.max_climb;
}

double MctsPlanner::occupied_until(const AgentNodeState* states, int lander, int runway) const {
  double until = runway_free_at_[static_cast<size_t>(runway)];
  const double occupancy = airport_.runway_use.occupancy;
  // Tree agents that landed on this path occupy its strip (departures that
  // left reached their goal far out at the exit ring: they occupy nothing).
  for (size_t j = 0; j < tree_agents_.size(); ++j) {
    if (static_cast<int>(j) == lander || states[j].status != AgentStatus::kReachedGoal) continue;
    const AgentInput& other = situation_->agents[static_cast<size_t>(tree_agents_[j])];
    if (other.departing()) continue;
    const int r = other.goal_runway;
    if (airport_.same_strip(r, runway)) until = std::max(until, states[j].landed_at + occupancy);
  }
  // Aircraft ahead in the landing sequence keep the runway for themselves
  // until they are expected to have landed and cleared it (unless they
  // landed, or stopped, on this path already: then the above holds).
  // Departures are never in the sequence (sorts/landing_sequence.h).
  const int me = tree_agents_[static_cast<size_t>(lander)];
  for (int i = 0; i < static_cast<int>(situation_->agents.size()); ++i) {
    if (i == me || !sequence_.ahead(i, me)) continue;
    const int slot = tree_slot_[static_cast<size_t>(i)];
    if (slot >= 0 && states[slot].status != AgentStatus::kFlying) continue;
    until = std::max(until, sequence_.expected_at[static_cast<size_t>(i)] + occupancy);
  }
  return until + config_.runway_margin_s;
}

void MctsPlanner::collect_moves(int node) {
  // Each ancestor p chose one move for its mover: the primitive of the child on our path.
  for (int c = node, p = tree_.node(node).parent; p >= 0; c = p, p = tree_.node(p).parent) {
    const int m = tree_.node(p).mover;
    const AgentNodeState& st = tree_.states(p)[m];
    Move& mv = moves_[static_cast<size_t>(m) * max_steps_ + st.steps];
    mv.start = Pose{st.position, st.heading};
    mv.primitive = tree_.node(c).action;
  }
}

void MctsPlanner::build_obstacles(int node, int mover) {
  const int S = library_.samples();
  const AgentNodeState* st = tree_.states(node);
  const int k = st[mover].steps;
  obstacles_.reset(S);
  for (int j = 0; j < static_cast<int>(tree_agents_.size()); ++j) {
    if (j == mover || st[j].status != AgentStatus::kFlying) continue;
    if (st[j].steps > k) {
      // Already committed over this span in the tree.
      const Move& mv = moves_[static_cast<size_t>(j) * max_steps_ + k];
      double* x = obstacles_.add_x();
      place_primitive(moves_of(j, k), mv.primitive, mv.start, x, obstacles_.last_y(), obstacles_.last_z());
    } else if (k == 0 && announced(j) >= 0) {
      // Not moved in the tree yet, but its first move is known: it flies it.
      double* x = obstacles_.add_x();
      place_primitive(library_, announced(j), Pose{st[j].position, st[j].heading}, x, obstacles_.last_y(),
                      obstacles_.last_z());
    } else if (config_.check_uncommitted_tree_agents) {
      double* x = obstacles_.add_x();
      constant_velocity_samples(library_, st[j].position, st[j].heading, st[j].airspeed, st[j].vertical_rate, 0.0,
                                x, obstacles_.last_y(), obstacles_.last_z());
    } else {
      continue;
    }
    obstacles_.finish_last();
  }
  if (k < max_steps_) {
    const double span_start = root_time_ + library_.duration() * k;
    for (size_t o = 0; o < other_agents_.size(); ++o) {
      if (other_gone_at_[o] <= span_start) continue;  // turned off the runway before this span
      const double* src = other_samples_.data() + (o * max_steps_ + static_cast<size_t>(k)) * 3 * S;
      double* x = obstacles_.add_x();
      std::copy(src, src + S, x);
      std::copy(src + S, src + 2 * S, obstacles_.last_y());
      std::copy(src + 2 * S, src + 3 * S, obstacles_.last_z());
      obstacles_.finish_last();
    }
  }
}

bool MctsPlanner::try_reuse(const Situation& s) {
  if (!prev_valid_ || prev_choice_ < 0 || tree_.size() == 0) return false;
  // The kept subtree explored replies that an announced move now rules out.
  if (any_announced_) return false;
  // Its nodes were grown below a rolled-out first move, not the whole one flown since.
  if (config_.root_move == RootMove::kAsFlown) return false;
  std::vector<int> ids;
  for (int j : tree_agents_) ids.push_back(s.agents[static_cast<size_t>(j)].id);
  if (ids != prev_ids_) return false;
  if (std::abs(s.time - (prev_time_ + library_.duration())) > 0.5) return false;
  if (tree_.node(0).first_edge < 0) return false;
  auto matches = [&](const AgentNodeState& st, const AgentInput& a) {
    return (st.position - a.pose.position).norm() <= config_.reuse_position_tolerance &&
           std::abs(units::wrap_angle(st.heading - a.pose.heading)) <= config_.reuse_heading_tolerance;
  };
  int n = tree_.edges(0)[prev_choice_].child;
  // Walk down through the other tree aircraft's moves, following what they did.
  while (n >= 0 && tree_.node(n).kind == NodeKind::kOpen && tree_.node(n).mover != 0) {
    const int j = tree_.node(n).mover;
    const AgentInput& a = s.agents[static_cast<size_t>(tree_agents_[static_cast<size_t>(j)])];
    const Edge* e = tree_.edges(n);
    int best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (int k = 0; k < library_.size(); ++k) {
      if (e[k].child < 0) continue;
      const AgentNodeState& st = tree_.states(e[k].child)[j];
      const double dist = (st.position - a.pose.position).norm();
      if (matches(st, a) && dist < best_d) {
        best_d = dist;
        best = e[k].child;
      }
    }
    n = best;
  }
  if (n < 0 || tree_.node(n).kind != NodeKind::kOpen || tree_.node(n).mover != 0) return false;
  const AgentNodeState* st = tree_.states(n);
  for (size_t j = 0; j < tree_agents_.size(); ++j) {
    if (st[j].status != AgentStatus::kFlying || st[j].steps != 1) return false;
    if (!matches(st[j], s.agents[static_cast<size_t>(tree_agents_[j])])) return false;
  }
  spare_.assign_subtree(tree_, n, search_capacity());
  std::swap(tree_, spare_);
  // One primitive has been flown: every time in the tree moves one step closer.
  for (int i = 0; i < tree_.size(); ++i) {
    for (size_t j = 0; j < tree_agents_.size(); ++j) tree_.states(i)[j].steps = static_cast<int16_t>(tree_.states(i)[j].steps - 1);
  }
  // The root is what is observed now.
  for (size_t j = 0; j < tree_agents_.size(); ++j) {
    const AgentInput& a = s.agents[static_cast<size_t>(tree_agents_[j])];
    AgentNodeState& r = tree_.states(0)[j];
    r = AgentNodeState{};
    r.position = a.pose.position;
    r.heading = units::wrap_angle(a.pose.heading);
    r.airspeed = a.airspeed;
    r.vertical_rate = a.vertical_rate;
    // New children of the root continue the observed approach (a reset one
    // could not land before another min_established of final).
    r.approach = approach_so_far(a);
  }
  evaluate_values(0);
  reprune_root();
  return true;
}

int MctsPlanner::prune_terrain_for(int situation_index) {
  const AgentInput& a = situation_->agents[static_cast<size_t>(situation_index)];
  if (a.departing()) return 0;  // it climbs away from the runway it left
  return prune_terrain(airport_, a.goal_runway, config_.terrain, successors_, conflict_.data());
}

int MctsPlanner::prune_pattern_speed_for(int situation_index, const Eigen::Vector3d& start) {
  if (!holds_to_etiquette(situation_->agents[static_cast<size_t>(situation_index)])) return 0;
  return prune_pattern_speed(airport_, speed_limit_, library_, start, conflict_.data());
}

int MctsPlanner::prune_field_crossings_for(int situation_index) {
  const AgentInput& a = situation_->agents[static_cast<size_t>(situation_index)];
  if (!field_crossing_applies_ || !holds_to_etiquette(a)) return 0;
  return prune_low_field_crossings(airport_, a.goal_runway, config_.field_crossing, successors_, conflict_.data());
}

void MctsPlanner::reprune_root() {
  const AgentNodeState& st = tree_.states(0)[0];
  moves_of(0, 0).place_all(Pose{st.position, st.heading}, successors_);
  collect_moves(0);
  build_obstacles(0, 0);
  const int conflicts = separation_.prune(st.position, successors_, obstacles_, conflict_.data()) +
                        prune_terrain_for(tree_agents_[0]);
  // Never all of them: each leaves a move open or prunes nothing (sorts/pattern_speed.h, field_crossing.h).
  prune_pattern_speed_for(tree_agents_[0], st.position);
  prune_field_crossings_for(tree_agents_[0]);
  Edge* e = tree_.edges(0);
  for (int a = 0; a < library_.size(); ++a) e[a].pruned = conflict_[static_cast<size_t>(a)];
  if (conflicts == library_.size()) {
    tree_.node(0).kind = NodeKind::kTerminal;
    tree_.node(0).reason = TerminalReason::kLossOfSeparation;
  }
}

bool MctsPlanner::expand(int node) {
  Node& nd = tree_.node(node);
  const int m = nd.mover;
  const AgentNodeState& st = tree_.states(node)[m];
  const Pose start{st.position, st.heading};
  moves_of(m, st.steps).place_all(start, successors_);
  collect_moves(node);
  build_obstacles(node, m);
  const int conflicts = separation_.prune(st.position, successors_, obstacles_, conflict_.data()) +
                        prune_terrain_for(tree_agents_[static_cast<size_t>(m)]);
  prune_pattern_speed_for(tree_agents_[static_cast<size_t>(m)], st.position);  // each leaves a move, as above
  prune_field_crossings_for(tree_agents_[static_cast<size_t>(m)]);
  tree_.expand(node);
  Edge* e = tree_.edges(node);
  const int A = library_.size();
  for (int a = 0; a < A; ++a) e[a].pruned = conflict_[static_cast<size_t>(a)];
  const int known = st.steps == 0 ? announced(m) : -1;
  if (known >= 0) {
    // Its first move was announced: it is what it flies, whatever it meets
    // (its planner checked it against the aircraft it knew of).
    for (int a = 0; a < A; ++a) e[a].pruned = a != known;
  } else if (conflicts == A) {
    nd.kind = NodeKind::kTerminal;
    nd.reason = TerminalReason::kLossOfSeparation;
    std::fill(tree_.values(node), tree_.values(node) + tree_agents_.size(), static_cast<float>(config_.collision_value));
    return false;
  }
  const int si = tree_agents_[static_cast<size_t>(m)];
  reference_.distribution(agent_key(si), start, successors_, p_r_);
  for (int i = 0; i < A; ++i) {
    if (!(p_r_(i) >= 0.0) || !std::isfinite(p_r_(i))) {
      throw std::runtime_error("planner: the reference model returned a negative or non-finite probability");
    }
    e[i].p_r = static_cast<float>(p_r_(i));
    // R(s,a) is the running mean of p_r(s,a); before the first visit it
    // starts at p_r itself (the update rule keeps it there), so the
    // reference path steers which untried actions are tried, not only the
    // intent prior through S.
    e[i].r = e[i].p_r;
  }
  current_node_ = node;
  append_history_at(si, root_time_ + library_.duration() * st.steps);
  const int slot = static_cast<int>(batch_nodes_.size());
  yield_pending_[static_cast<size_t>(slot)] = 0;
  const AgentNodeState& ego = tree_.states(node)[0];
  if (config_.yield_risk_weight > 0.0 && m != 0 && known < 0 && st.steps == 0 && ego.steps == 1 &&
      ego.status == AgentStatus::kFlying) {
    mark_replies_that_need_the_ego_known(node, m, slot);
  }
  batch_nodes_.push_back(node);
  nd.kind = NodeKind::kPending;
  return true;
}

void MctsPlanner::mark_replies_that_need_the_ego_known(int node, int m, int slot) {
  const int A = library_.size();
  const AgentNodeState& st = tree_.states(node)[m];
  const Move& first = moves_[0];  // the ego's first move (collect_moves filled the path)
  yield_obstacles_.reset(library_.samples());
  double* x = yield_obstacles_.add_x();
  place_primitive(moves_of(0, 0), first.primitive, first.start, x, yield_obstacles_.last_y(), yield_obstacles_.last_z());
  yield_obstacles_.finish_last();
  uint8_t* mask = yield_masks_.data() + static_cast<size_t>(slot) * A;
  if (separation_.prune(st.position, successors_, yield_obstacles_, mask) == 0) return;  // nothing to give way to
  // What its own planner sees of the ego: the ego flying straight on from the
  // root. It has not moved yet (st is its root state, successors_ its moves
  // from there), so this is the same for all its first replies.
  uint8_t* straight = yield_straight_masks_.data() + static_cast<size_t>(m) * A;
  if (!yield_straight_ready_[m]) {
    const AgentNodeState& root = tree_.states(0)[0];
    yield_obstacles_.reset(library_.samples());
    x = yield_obstacles_.add_x();
    constant_velocity_samples(library_, root.position, root.heading, root.airspeed, root.vertical_rate, 0.0, x,
                              yield_obstacles_.last_y(), yield_obstacles_.last_z());
    yield_obstacles_.finish_last();
    separation_.prune(st.position, successors_, yield_obstacles_, straight);
    yield_straight_ready_[m] = 1;
  }
  for (int a = 0; a < A; ++a) mask[a] = mask[a] && !straight[a];
  yield_pending_[static_cast<size_t>(slot)] = 1;
}

void MctsPlanner::flush_batch() {
  const int n = batch_.size();
  if (n == 0) return;
  auto out = intent_out_.topRows(n);
  intent_.predict(batch_, out);
  ++intent_calls_;
  const int A = library_.size();
  for (int b = 0; b < n; ++b) {
    const int node = batch_nodes_[static_cast<size_t>(b)];
    Edge* e = tree_.edges(node);
    for (int a = 0; a < A; ++a) {
      const double p = out(b, a);
      if (!(p >= 0.0) || !std::isfinite(p)) {
        throw std::runtime_error("planner: the intent model returned a negative or non-finite probability");
      }
      e[a].p_theta = static_cast<float>(p);
    }
    tree_.node(node).kind = NodeKind::kOpen;
    if (yield_pending_[static_cast<size_t>(b)]) {
      // The prior's share of the replies that need the ego's move known.
      const uint8_t* mask = yield_masks_.data() + static_cast<size_t>(b) * A;
      double total = 0.0, risky = 0.0;
      for (int a = 0; a < A; ++a) {
        total += e[a].p_theta;
        if (mask[a]) risky += e[a].p_theta;
      }
      tree_.node(node).yield_risk = total > 0.0 ? static_cast<float>(config_.yield_risk_weight * risky / total) : 0.0f;
    }
  }
  leaves_evaluated_ += n;
  for (int b = 0; b < n; ++b) {
    const int node = batch_nodes_[static_cast<size_t>(b)];
    if (node == 0) continue;  // the root's evaluation is no simulation
    ++tree_.node(node).visits;  // 1 for a new node (a horizon leaf re-opened after reuse keeps its count)
    backup(node);
    ++iterations_;
  }
  batch_.clear_nodes();
  batch_nodes_.clear();
}

void MctsPlanner::backup(int leaf) {
  float v[kMaxTreeAgents];
  std::copy(tree_.values(leaf), tree_.values(leaf) + tree_agents_.size(), v);
  const float collision = static_cast<float>(config_.collision_value);
  for (int c = leaf, p = tree_.node(leaf).parent; p >= 0; c = p, p = tree_.node(p).parent) {
    // Above a reply that may not give way, the ego's value counts that chance as a collision.
    const float risk = tree_.node(c).yield_risk;
    if (risk > 0.0f) v[0] = (1.0f - risk) * v[0] + risk * collision;
    Node& pn = tree_.node(p);
    Edge& e = tree_.edges(p)[tree_.node(c).action];
    if (e.virtual_loss > 0) {
      --e.virtual_loss;
      --pn.virtual_visits;
    }
    update_edge(e, v[pn.mover]);
    ++pn.visits;
  }
}

void MctsPlanner::undo_virtual_loss(int node) {
  for (int c = node, p = tree_.node(node).parent; p >= 0; c = p, p = tree_.node(p).parent) {
    Edge& e = tree_.edges(p)[tree_.node(c).action];
    if (e.virtual_loss > 0) {
      --e.virtual_loss;
      --tree_.node(p).virtual_visits;
    }
  }
}

int MctsPlanner::select(int node) {
  const Node& nd = tree_.node(node);
  const Edge* e = tree_.edges(node);
  // uct_score() written out with sqrt(N(s)) hoisted: this loop is the
  // search's hottest (252 edges per level of every simulation).
  const double c1_sqrt_n = config_.c1 * std::sqrt(static_cast<double>(nd.visits + nd.virtual_visits));
  const double c2 = config_.c2, loss = config_.collision_value;
  int best = -1, ties = 0;
  double best_u = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < library_.size(); ++a) {
    const Edge& x = e[a];
    if (x.pruned) continue;
    const double n = x.n, vl = x.virtual_loss;
    const double q = vl > 0.0 ? (n * x.q + vl * loss) / (n + vl) : x.q;
    const double u = q + c1_sqrt_n * x.p_theta / (n + vl + 1.0) + c2 * x.r;
    if (u > best_u) {
      best_u = u;
      best = a;
      ties = 1;
    } else if (u == best_u) {
      // Exact ties (common among unvisited actions with equal priors) are
      // broken uniformly by the seeded generator, so a seed fixes the search.
      ++ties;
      rng_ ^= rng_ << 13;
      rng_ ^= rng_ >> 7;
      rng_ ^= rng_ << 17;
      if (rng_ % static_cast<uint64_t>(ties) == 0) best = a;
    }
  }
  return best;
}

// ---- The search ----------------------------------------------------------------------

Decision MctsPlanner::plan(const Situation& s) {
  const Clock::time_point start = Clock::now();
  fcl_at_start_ = separation_.fcl_queries();
  const bool may_reuse = prev_valid_;
  prev_valid_ = false;  // stays false if this decision throws
  prepare(s);
  max_depth_ = 0;
  prev_valid_ = may_reuse;
  reused_ = config_.reuse_tree && try_reuse(s);
  prev_valid_ = false;
  if (!reused_) init_root();
  const int root = 0;
  // The wall-time budget is the search's; set-up and the root's evaluation
  // come before it (they are small, except for the first touch of the
  // tree's memory in a planner's first decision).
  const Clock::time_point search_start = Clock::now();
  const bool limit_iterations = config_.max_iterations > 0;
  const bool limit_time = config_.max_wall_ms > 0.0;
  auto budget_left = [&](int pending) {
    if (limit_iterations && iterations_ + pending >= config_.max_iterations) return false;
    if (limit_time && elapsed_ms(search_start) >= config_.max_wall_ms) return false;
    return true;
  };

  while (tree_.node(root).kind == NodeKind::kOpen && budget_left(0) && !tree_.full()) {
    const int before = iterations_;
    bool stalled = false;
    while (static_cast<int>(batch_nodes_.size()) < config_.batch_size &&
           budget_left(static_cast<int>(batch_nodes_.size())) && !tree_.full() && !stalled) {
      int n = root;
      for (;;) {
        Node& nd = tree_.node(n);
        if (is_leaf_kind(nd.kind)) {
          // After tree reuse the horizon has moved on: old horizon leaves open up.
          if (nd.kind == NodeKind::kHorizon && tree_.states(n)[nd.mover].steps < max_steps_ && expand(n)) break;
          ++nd.visits;
          backup(n);
          ++iterations_;
          break;
        }
        if (nd.kind == NodeKind::kPending) {
          // Reached a leaf already waiting in this batch: evaluate what we have first.
          undo_virtual_loss(n);
          stalled = true;
          break;
        }
        const int a = select(n);
        if (a < 0) throw std::logic_error("planner: an open node without selectable actions");
        Edge& e = tree_.edges(n)[a];
        ++e.virtual_loss;
        ++nd.virtual_visits;
        if (e.child >= 0) {
          n = e.child;
          continue;
        }
        const int c = create_child(n, a);
        if (c < 0) {  // tree full
          --e.virtual_loss;
          --nd.virtual_visits;
          undo_virtual_loss(n);
          stalled = true;
          break;
        }
        tree_.edges(n)[a].child = c;  // re-read: the edge storage is stable, the reference too
        if (tree_.node(c).kind == NodeKind::kPending && expand(c)) break;  // queued for the batch
        tree_.node(c).visits = 1;
        backup(c);
        ++iterations_;
        break;
      }
    }
    flush_batch();
    if (iterations_ == before) break;  // nothing more can be searched
  }
  Decision d = finish(start);
  prev_valid_ = !d.separation_unavoidable;
  prev_choice_ = d.primitive;
  prev_time_ = s.time;
  prev_ids_ = d.tree_agent_ids;
  return d;
}

Decision MctsPlanner::finish(const Clock::time_point& start) {
  Decision d;
  for (int j : tree_agents_) d.tree_agent_ids.push_back(situation_->agents[static_cast<size_t>(j)].id);
  const Edge* e = tree_.edges(0);
  const int A = library_.size();
  std::vector<int> order;
  order.reserve(static_cast<size_t>(A));
  for (int a = 0; a < A; ++a) {
    if (e[a].pruned) {
      ++d.root_pruned;
    } else {
      order.push_back(a);
    }
  }
  if (order.empty()) {
    // Every action loses separation: the cornered escape (sorts/cornered_escape.h).
    d.separation_unavoidable = true;
    const int ego = tree_agents_[0];
    int partner = config_.cornered_escape == CorneredEscape::kCoordinated
                      ? escape_partner(*situation_, ego, library_, separation_)
                      : -1;
    // A partner that announced its move has flown its part already: the
    // escape is the widest against that move (in obstacles_).
    if (partner >= 0 && situation_->agents[static_cast<size_t>(partner)].announced_move >= 0) partner = -1;
    if (partner >= 0) {
      d.primitive = coordinated_escape(*situation_, ego, partner, library_);
      d.escape_partner = situation_->agents[static_cast<size_t>(partner)].id;
    } else {
      // Against the others' motion over the next primitive as the root sees
      // it: obstacles_ still holds the root's, since with every root move
      // pruned no search ran after the root's expansion (or re-pruning).
      const AgentNodeState& st = tree_.states(0)[0];
      moves_of(0, 0).place_all(Pose{st.position, st.heading}, successors_);
      d.primitive =
          widest_escape(successors_, obstacles_, config_.cornered_escape == CorneredEscape::kStraightOn).primitive;
    }
  } else {
    // Most visits; ties (e.g. a budget too small to visit all) by Q, then by prior.
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
      if (e[x].n != e[y].n) return e[x].n > e[y].n;
      if (e[x].q != e[y].q) return e[x].q > e[y].q;
      return e[x].p_theta > e[y].p_theta;
    });
    d.primitive = order.front();
    for (size_t i = 0; i < order.size() && i < 5; ++i) {
      const Edge& x = e[order[i]];
      d.top.push_back(ActionVisits{order[i], x.n, x.q, x.p_theta, x.p_r});
    }
  }
  d.iterations = iterations_;
  d.nodes = tree_.size();
  d.leaves_evaluated = leaves_evaluated_;
  d.intent_calls = intent_calls_;
  d.max_depth = max_depth_;
  d.fcl_queries = separation_.fcl_queries() - fcl_at_start_;
  d.reused_tree = reused_;
  d.latency_ms = elapsed_ms(start);
  return d;
}

}  // namespace sorts
