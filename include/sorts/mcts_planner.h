// SoRTS: Monte Carlo Tree Search over motion primitives, guided by the
// intent model (p_theta), the reference paths (p_r) and the cost map (v).
//
// One search per decision. The tree expands the tree agents' future states
// alternately (round robin: ego, then the other tree agents, then the ego
// again, each move one 20 s primitive). At a node where agent m moves:
//   select   a = argmax U(s,a) = Q + c1 S + c2 R over m's unpruned primitives
//   expand   a new node gets v(s) from the ValueModel (per tree agent),
//            p_theta from the IntentModel and p_r from the ReferenceModel
//            over its mover's primitives, N(s) = 1; successors that lose
//            separation with the other aircraft over the same 20 s are pruned
//   backup   v returns up the path; each edge's Q uses the value of the
//            agent that chose it (every aircraft is selfish about its own
//            cost map value, and the tree is general-sum).
// New leaves are evaluated in batches: up to batch_size leaves are collected
// with virtual loss, then one IntentModel call serves them all.
// With yield_risk_weight > 0 the ego does not count fully on the other tree
// aircraft giving way to its first move: the prior's share of their first
// replies that would need that move known (they lose separation with it, not
// with the ego flying straight on) is a chance of collision in its backup.
// When every root move is pruned the ego is cornered and flies an escape
// (sorts/cornered_escape.h) without searching.
// A move another aircraft's planner announced for this very picture
// (AgentInput::announced_move; PlannerConfig::decision_order) is flown, not
// predicted: it replaces that aircraft's straight flight over the first span
// in every check, and in the tree it is that aircraft's only first reply.
//
// Terminal states: the ego landing on its runway (goal_value; sorts/landing.h:
// the threshold crossed after an unbroken established final of 1/4 mile, the
// judge's definition, so a cut-in is no landing), the ego landing while the
// runway is occupied (a runway conflict: collision_value), loss of separation
// (a node whose every successor is pruned: collision_value for all), the ego
// leaving the boundary (boundary_value).
//
// Departures (AgentInput::task): an aircraft that has taken off and leaves
// towards its exit direction. It has no approach, landing or runway test:
// it reaches its goal (goal_value) at the sample where its move crosses the
// exit ring outward inside its exit sector and high enough (sorts/
// departure.h, the judge's definition); a crossing elsewhere or too low ends
// it as leaving the boundary does (boundary_value); other traffic's unknown
// exit (-1) accepts any sector. While it flies, a departure is worth its
// progress along its departure path (ReferenceModel::progress: share of the
// path flown, discounted by its distance from it), or without one half its
// share of the way out to the exit ring; never the cost map, which is
// landing traffic's. p_r guides it along its departure path (AgentKey::kind).
// Departures are not in the landing sequence and, once gone, occupy no
// runway; on their take-off roll (on_runway in the picture) they are runway
// traffic like a landed aircraft.
// The runway is occupied by aircraft on it in the picture (AgentInput::
// landed_at) and by tree agents that landed earlier on the same path, each
// for Airport::runway_use.occupancy; and it is kept for the aircraft ahead in
// the landing sequence (sorts/landing_sequence.h: nearer to touchdown along
// the pattern circuit) until they are expected to have landed and cleared
// it, so two aircraft never both count on the other to give way. Aircraft on the runway are never tree
// agents: they roll on at constant velocity until they turn off.
// Other tree agents that land, depart or leave stop moving and stop constraining.
//
// The decision is the root action with the most visits. The tree is reset
// for the next decision (as in the paper) unless reuse_tree is set.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sorts/airport.h"
#include "sorts/cornered_escape.h"
#include "sorts/evaluators.h"
#include "sorts/landing_sequence.h"
#include "sorts/primitive_library.h"
#include "sorts/search_tree.h"
#include "sorts/separation.h"
#include "sorts/field_crossing.h"
#include "sorts/pattern_speed.h"
#include "sorts/terrain_clearance.h"
#include "sorts/situation.h"
#include "sorts/units.h"

namespace sorts {

enum class TreeAgentsRule {
  kEgoAndClosestByTcpa,  // the paper: ego + the aircraft closest to it by TCPA
  kAll,                  // every aircraft (up to kMaxTreeAgents)
};

// How aircraft outside the tree move in collision checks and intent histories.
enum class OtherAgentsPrediction {
  kConstantVelocity,  // straight on at the current heading, airspeed, vertical rate
  kMostLikelyIntent,  // chain of the intent model's most likely primitive
};

// Who decides first among autonomous aircraft (the planner node waits; the
// core plans with whatever moves a situation announces).
enum class DecisionOrder {
  kIndependent,  // every planner decides from the picture alone (the paper)
  kById,         // a lower id decides first and announces its move
};

// What the tree takes the ego's first move to be (PlannerConfig::root_move).
enum class RootMove {
  kWhole,    // the primitive for its whole 20 s (the paper)
  kAsFlown,  // the primitive for decision_interval_s, then wings level to the span's end
};

struct PlannerConfig {
  double c1 = 2.0;  // weight of S (intent-guided exploration), paper default
  double c2 = 5.0;  // weight of R (reference path), paper default
  // Budget: stop at whichever comes first; 0 switches a limit off (not both).
  int max_iterations = 1000;  // simulations per decision
  double max_wall_ms = 0.0;   // anytime limit on the search's wall time
  int batch_size = 64;        // leaves per IntentModel call (1: plain sequential MCTS); 64 amortises a service call
  // Depth limit in sim time: nodes whose next move would start at or after
  // root time + horizon_s are leaves that keep returning their value.
  // 120 s = 6 primitives per agent: beyond two minutes other aircraft's
  // predicted motion says little, and the cost map already encodes where
  // traffic goes, so deeper plies buy little for what they cost.
  double horizon_s = 120.0;
  // For the caller (node, simulation): how long a decision is flown before
  // planning again. 10 s, the paper's planHorizon: half a primitive, so the
  // ego reacts twice per primitive length. The search uses it only for
  // root_move: as_flown.
  double decision_interval_s = 10.0;
  // The ego's first move in the tree. kWhole: its primitive over the whole
  // span, as every later move. kAsFlown: what the ego flies before it
  // decides again - the primitive for decision_interval_s - then wings level
  // at the same airspeed and vertical rate to the span's end (the roll-out
  // p_r already scores near the runway). With 20 s primitives a tree of
  // whole moves cannot say "bank 15 deg for 10 s, then straight", the move
  // that lines up on a final it is about to cross; at 60 kt 15 deg for 20 s
  // turns 98 deg and 7 deg 44 deg, both still turning at the end, so it
  // overshoots or drifts past the landing funnel (#14's missed approaches). The command is the same primitive either way; later moves
  // and the other aircraft's stay whole. Tree reuse is skipped with it (the
  // kept subtree was grown below a rolled-out move).
  RootMove root_move = RootMove::kWhole;
  SeparationConfig separation;
  // How low an arrival may go where (sorts/terrain_clearance.h): a move that
  // sinks below the floor is pruned like one that loses separation.
  TerrainClearance terrain;
  // How fast the ego, arriving, may plan to fly near the field (sorts/pattern_speed.h):
  // its faster moves are pruned there while a slower one stays clear. Off by default.
  PatternSpeed pattern_speed;
  // Where the ego, arriving, may cross the field (sorts/field_crossing.h):
  // its moves that cross it low are pruned while another stays clear. Off by default.
  FieldCrossing field_crossing;
  // Seconds the tree keeps a runway occupied beyond the airport's occupancy
  // time (the judge's): what is flown reaches the threshold a little sooner
  // or later than the primitives say. 0 for the point mass, which flies its
  // primitives almost exactly; self_play sets 10 s with dynamics:=jsbsim,
  // which landed 1-2 s early against a 40 s occupancy (#18, README).
  double runway_margin_s = 0.0;
  uint64_t seed = 1;
  TreeAgentsRule tree_agents = TreeAgentsRule::kEgoAndClosestByTcpa;
  // TCPA rule: aircraft whose closest approach comes within this distance are
  // threats (2 d: closer than that, separation is at stake).
  double tcpa_threat_distance = 1000.0;
  OtherAgentsPrediction other_prediction = OtherAgentsPrediction::kConstantVelocity;
  // A tree agent that has not yet moved over a span constrains the agent
  // moving now through its constant-velocity motion over that span (so the
  // ego does not count on others yielding). Off: only committed moves count.
  bool check_uncommitted_tree_agents = true;
  // When every root move loses separation (sorts/cornered_escape.h): the move
  // furthest from everyone flying straight on (kStraightOn, the default), or
  // (kCoordinated) with an autonomous aircraft that corners it in turn the
  // pair of moves that keeps both furthest apart. At M = 3 the coordinated
  // pairs lost separation all the same (README, "Self-play results").
  CorneredEscape cornered_escape = CorneredEscape::kStraightOn;
  // How much the ego counts on another tree aircraft to give way to its
  // first move. In the tree, the other aircraft's replies that would lose
  // separation with the ego's move are pruned: it gives way. But its own
  // planner checks against the ego flying straight on, so a reply that
  // conflicts with the ego's move and not with its straight flight is one it
  // may well fly. Their share of its intent prior p_theta, times this weight,
  // is the chance that it does not give way, and the ego's value over that
  // first move counts it as a collision with that chance. Two planners that
  // each expected the other to give way turned into each other (README,
  // "Self-play results"). 0: off (the paper; the default).
  double yield_risk_weight = 0.0;  // in [0, 1]
  // Decision order (read by the planner node; here so that one constants
  // file is one condition). kIndependent: each planner decides from the
  // picture alone and checks its first move against the others flying
  // straight on, so two of them can each take a move that is clear of the
  // other's straight flight and turn into each other within one decision
  // period: all seven losses of separation of the table at HEAD (README,
  // "Self-play results"). kById: before deciding, a SoRTS planner waits for
  // the decision (sorts/PlannerDecision, same picture) of every autonomous
  // aircraft with a lower id flying within decision_order_range of its own,
  // and plans with those moves as flown (AgentInput::announced_move), as
  // TCAS resolves an encounter by address order: of any pair one decides
  // knowing the other's move. It waits at most decision_order_wait_ms in all
  // per decision; an aircraft that stayed silent is not waited for again in
  // that episode. The search uses announced moves whenever a situation has
  // them, whatever this key says (a coordinated cornered escape does not
  // pair with such an aircraft: its move is known). kById is the default
  // since it was measured on the table's paired seeds at M = 2, 3, 4
  // (README, "Self-play results"); kIndependent is the paper's.
  DecisionOrder decision_order = DecisionOrder::kById;
  double decision_order_range = 3000.0;    // [m]: two 20 s moves at 50 m/s and d + margin
  double decision_order_wait_ms = 4000.0;  // [ms] wall time
  // Keep the subtree under the last chosen action when the next situation
  // matches one of its nodes: one primitive later (the caller flew the whole
  // primitive), same tree aircraft, the other tree aircraft's observed
  // states matching one of their explored moves and the ego's its predicted
  // state, within the tolerances. Otherwise (e.g. 10 s decisions with 20 s
  // primitives) the tree is reset, as in the paper, where reuse is off.
  bool reuse_tree = false;
  double reuse_position_tolerance = 150.0;  // [m]
  double reuse_heading_tolerance = units::deg(20.0);  // [rad]
  // Most nodes one search may create; 0: max_iterations + batch_size + 1, or
  // 20000 for a wall-time-only budget.
  int node_capacity = 0;
  // Reaching the goal beats every cost-map value (those are in [0, 1]), so a
  // search that sees the goal prefers it to loitering in well-trodden cells.
  double goal_value = 2.0;
  // How much a landing is worth by the final it ends (#14: the value must not
  // reward arriving sooner by cutting in). With goal_full_final > 0, a
  // landing after an established run of at least goal_full_final metres is
  // worth goal_value, one after the shortest run the landing definition
  // accepts (the airport's min_established, 1/4 mile) goal_short_final_fraction
  // of it, linearly between: a tree that sees a short-final landing no longer
  // prefers it by the whole goal_value to flying the pattern on. 0: every
  // landing is worth goal_value (the paper's terminal value).
  double goal_full_final = 1200.0;            // [m]; the default since #14 measured it (README)
  double goal_short_final_fraction = 0.5;     // in [0, 1]
  // A flying aircraft established on final, whose run can still make a
  // landing (begun at least min_established before the gate), is worth this
  // share of the landing it is on course for, when that beats its cost-map
  // value (#14). Without it only a move chain that completes the landing
  // tells the tree the funnel from its surroundings (the cost map's cells
  // are far coarser than the 30-80 m funnel), so a 1-2 ply tree lets the
  // aircraft drift out of the final and go around. Below 1 (the landing
  // itself stays better); at 0.6 a 1/4-mile final (0.6 of half the goal
  // value) is worth less than well-trodden pattern cells while a 1.2 km one
  // (1.2) beats them all. 0: off (the paper, and the default).
  double goal_established_fraction = 0.0;     // in [0, 1); off by default: 0.6 measured no better over 46-50 paired episodes per M (README)
  double collision_value = -1.0;  // also the value a virtual-loss visit counts as
  double boundary_value = -1.0;
};

struct ActionVisits {
  int primitive = -1;
  int visits = 0;
  double q = 0.0, p_theta = 0.0, p_r = 0.0;
};

struct Decision {
  int primitive = -1;                  // the action to fly
  bool separation_unavoidable = false; // every root action was pruned; primitive is the cornered escape (PlannerConfig::cornered_escape)
  int escape_partner = -1;             // id of the aircraft it coordinated that escape with; -1: none (straight on)
  std::vector<ActionVisits> top;       // the most visited root actions, best first (up to 5)
  std::vector<int> tree_agent_ids;     // ego first
  int iterations = 0;                  // simulations (each ends in a new or terminal leaf)
  int nodes = 0;
  int leaves_evaluated = 0;            // nodes that got an intent prior
  int intent_calls = 0;
  int root_pruned = 0;                 // ego actions removed (separation, terrain, pattern speed, field crossing)
  int max_depth = 0;
  long fcl_queries = 0;
  bool reused_tree = false;
  double latency_ms = 0.0;             // wall time of plan()
};

// Throws std::invalid_argument for unusable parameters (non-positive
// budget, batch size, horizon, ...).
void validate_config(const PlannerConfig& config);

class MctsPlanner {
 public:
  // The planner keeps references to the library, airport and models; they
  // must outlive it. Throws std::invalid_argument for a bad config.
  MctsPlanner(const PlannerConfig& config, const PrimitiveLibrary& library, const Airport& airport,
              const ValueModel& value, const ReferenceModel& reference, IntentModel& intent);
  ~MctsPlanner();

  // One decision. Throws std::invalid_argument for a bad situation (see
  // validate_situation), std::runtime_error when an evaluator returns a
  // negative or non-finite number; evaluators' own exceptions pass through.
  // The planner stays usable after any of them.
  Decision plan(const Situation& situation);

  const PlannerConfig& config() const { return config_; }
  const SearchTree& tree() const { return tree_; }
  // The primitives the ego's first moves in the tree are flown from (root_move:
  // whole: the library's own; as_flown: rolled out after the decision period).
  const PrimitiveLibrary& root_moves() const { return root_library_; }
  // Situation index of tree agent i of the last search (0 = ego).
  const std::vector<int>& tree_agents() const { return tree_agents_; }

 private:
  struct Move {
    Pose start;
    int primitive = -1;
  };

  void prepare(const Situation& s);
  void predict_others();
  bool try_reuse(const Situation& s);
  int search_capacity() const;
  void init_root();
  // Re-prunes the root's edges against the current picture.
  void reprune_root();
  // Marks in conflict_ the successors_ (just placed for that agent) that
  // sink below the terrain floor of its runway; how many it marked.
  // Tree agent j's announced first move (AgentInput::announced_move), -1: none.
  int announced(int j) const {
    return situation_->agents[static_cast<size_t>(tree_agents_[static_cast<size_t>(j)])].announced_move;
  }
  int prune_terrain_for(int situation_index);
  // Marks the moves from `start` of tree agent `situation_index`, when it is
  // the ego and arriving, that are faster than the pattern speed; how many.
  int prune_pattern_speed_for(int situation_index, const Eigen::Vector3d& start);
  // Likewise for its moves that cross the field low (successors_ placed from its pose).
  int prune_field_crossings_for(int situation_index);
  int create_child(int parent, int action);
  void evaluate_values(int node);
  // goal_value scaled by the established final the landing ends (goal_full_final).
  double landing_value(const ApproachProgress& approach) const;
  // A flying arrival's value: its cost-map value, or goal_established_fraction
  // of the landing its established run is on course for when that is more.
  double flying_value(const AgentNodeState& agent) const;
  // A flying departure's value: its progress along its departure path
  // (ReferenceModel::progress), else half its share of the way out to the exit ring.
  double departure_value(int situation_index, const AgentNodeState& agent) const;
  // The reference-model key of situation agent i (kind from its task).
  AgentKey agent_key(int situation_index) const;
  // Does a move's sample p, at along-track distance `along` (the previous
  // sample's: along_before), descending at vertical_rate, cross runway's
  // gate low over its strip (a would-be landing)?
  bool low_over_threshold(int runway, double along_before, double along, const Eigen::Vector3d& p,
                          double vertical_rate) const;
  // An agent's approach so far, replayed from its recent track.
  ApproachProgress approach_so_far(const AgentInput& agent) const;
  // Edges, pruning, p_r; queues the node for p_theta. False when every successor is pruned.
  bool expand(int node);
  // For batch slot `slot`: marks in yield_masks_ the moves of tree agent m
  // (successors_, placed from its state at `node`) that lose separation with
  // the ego's first move but not with the ego flying straight on.
  void mark_replies_that_need_the_ego_known(int node, int m, int slot);
  void collect_moves(int node);
  // Until when `runway` is occupied for tree agent `lander` on the path to a
  // node with these tree-agent states: aircraft on it in the picture, the
  // other tree agents that landed on its strip, and the aircraft ahead of it
  // in the landing sequence until they are expected to have landed and
  // cleared it.
  double occupied_until(const AgentNodeState* states, int lander, int runway) const;
  void build_obstacles(int node, int mover);
  // Where situation agent i is at `time` on the path to current_node_ (real
  // track before the root, tree moves or predictions after it).
  Eigen::Vector3d agent_position_at(int situation_index, double time) const;
  // Appends one intent query to the batch: every agent's track ending at `now`.
  void append_history_at(int mover_situation_index, double now);
  void flush_batch();
  void backup(int leaf);
  void undo_virtual_loss(int node);
  int select(int node);
  int next_mover(const AgentNodeState* states, int after) const;
  // The library a tree agent's move number `step` is flown from: the ego's
  // first move from root_library_ (root_move), every other from library_.
  const PrimitiveLibrary& moves_of(int slot, int step) const {
    return slot == 0 && step == 0 ? root_library_ : library_;
  }
  Decision finish(const std::chrono::steady_clock::time_point& start);

  PlannerConfig config_;
  const PrimitiveLibrary& library_;
  // The ego's first move (root_move): library_ rolled out after
  // decision_interval_s, or library_'s own primitives with root_move: whole.
  const PrimitiveLibrary root_library_;
  const Airport& airport_;
  const ValueModel& value_;
  const ReferenceModel& reference_;
  IntentModel& intent_;
  SeparationChecker separation_;
  SearchTree tree_;

  // Per decision.
  const Situation* situation_ = nullptr;
  std::vector<int> tree_agents_;   // situation indices, ego first
  // The etiquette in force this decision: the pattern speed, raised to the
  // ego's own airspeed while traffic threatens it, and the field crossing,
  // waived then.
  PatternSpeed speed_limit_;
  bool field_crossing_applies_ = true;
  std::vector<int> other_agents_;  // situation indices outside the tree
  std::vector<int> tree_slot_;     // situation index -> tree agent index or -1
  int max_steps_ = 0;
  double root_time_ = 0.0;
  // Non-tree agents' predicted motion: [other][step][x|y|z][sample].
  std::vector<double> other_samples_;
  std::vector<double> other_gone_at_;   // per other agent: when it turns off the runway (+inf: flying)
  std::vector<double> runway_free_at_;  // per runway: when the aircraft on it in the picture have left it
  std::vector<ReferencePath> circuits_;  // per runway: its pattern circuit (the landing sequence's yardstick)
  LandingSequence sequence_;             // of this decision's picture
  // Per situation agent: history at dt, oldest first, extended backwards to
  // the intent model's length.
  std::vector<std::vector<Eigen::Vector3d>> histories_;

  // Scratch, kept between decisions.
  SuccessorTrajectories successors_;
  ObstacleSet obstacles_;
  std::vector<uint8_t> conflict_;
  // yield_risk_weight: per batch slot, whether its node is a first reply to
  // the ego's first move, and which of its moves need that move known; per
  // tree agent, which of its moves from its root state lose separation with
  // the ego flying straight on (the same for every first reply: computed
  // once a decision, when first needed).
  std::vector<uint8_t> yield_pending_, yield_masks_, yield_straight_masks_;
  uint8_t yield_straight_ready_[kMaxTreeAgents] = {};
  ObstacleSet yield_obstacles_;
  Eigen::ArrayXd p_r_;
  std::vector<Move> moves_;  // [tree agent][step] along the path being worked on
  IntentBatch batch_;
  std::vector<int> batch_nodes_;
  PrimitiveRows intent_out_;
  int current_node_ = 0;
  bool cv_tree_agents_ = false;  // histories with tree agents flying straight on (intent chains)
  bool any_announced_ = false;   // some aircraft of this situation announced its move
  uint64_t rng_ = 1;
  int iterations_ = 0, leaves_evaluated_ = 0, intent_calls_ = 0, max_depth_ = 0;
  long fcl_at_start_ = 0;
  // Tree reuse: what the last decision chose, from which picture.
  bool reused_ = false;
  bool prev_valid_ = false;
  int prev_choice_ = -1;
  double prev_time_ = 0.0;
  std::vector<int> prev_ids_;
  SearchTree spare_;  // the re-rooted subtree is built here, then swapped in
};

}  // namespace sorts
