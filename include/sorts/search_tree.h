// Flat storage of the search tree: nodes, per-node agent states and values,
// and child-edge blocks, all in contiguous arrays indexed by integers.
// Expanding a node hands it one contiguous block of `num_actions` edge
// records (N, Q, R, p_theta, p_r, child, pruned). Capacity is reserved once
// and kept between decisions, so the search never allocates per node.
//
// The UCT score and the three update rules of the paper live here as small
// free functions so tests can check them on hand-computed cases:
//   U(s,a) = Q(s,a) + c1 S(s,a) + c2 R(s,a)
//   S(s,a) = sqrt(N(s)) / (N(s,a) + 1) * p_theta(s,a)
//   Q(s,a) <- (N(s,a) Q(s,a) + v(s)) / (N(s,a) + 1)
//   R(s,a) <- (N(s,a) R(s,a) + p_r(s,a)) / (N(s,a) + 1)
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sorts/landing.h"

namespace sorts {

// Most aircraft one tree can expand ("all aircraft in the tree" is limited by it).
constexpr int kMaxTreeAgents = 8;

// kRunwayConflict: it landed while the runway was occupied (a failure; it
// stops like a landed agent).
enum class AgentStatus : uint8_t { kFlying = 0, kReachedGoal = 1, kLeftBoundary = 2, kRunwayConflict = 3 };

// One tree agent's state in a node.
struct AgentNodeState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m]
  double heading = 0.0;        // [rad]
  double airspeed = 0.0;       // [m/s] of the last primitive (the input's at the root)
  double vertical_rate = 0.0;  // [m/s] of the last primitive
  int16_t steps = 0;           // primitives flown since the root; its time is root time + steps * duration
  AgentStatus status = AgentStatus::kFlying;
  ApproachProgress approach;   // its established final so far (kReachedGoal: it landed)
  double landed_at = 0.0;      // [s] sim time it landed (kReachedGoal): it occupies the runway after
};

struct Edge {
  int32_t n = 0;              // N(s,a)
  int32_t virtual_loss = 0;   // pending visits of a batch round
  float q = 0.0f;             // Q(s,a)
  float r = 0.0f;             // R(s,a)
  float p_theta = 0.0f;       // intent prior
  float p_r = 0.0f;           // reference prior
  int32_t child = -1;         // node index, -1 while unvisited
  uint8_t pruned = 0;         // 1: loses separation, never selected
};

enum class NodeKind : uint8_t {
  kOpen = 0,      // evaluated, has an edge block, selectable
  kPending = 1,   // created, waiting for its intent prior in the current batch
  kTerminal = 2,  // goal, boundary, runway conflict, or loss of separation (every successor pruned)
  kHorizon = 3,   // at the depth limit: keeps returning its value
};

enum class TerminalReason : uint8_t {
  kNone = 0, kGoal = 1, kBoundary = 2, kLossOfSeparation = 3, kRunwayConflict = 4
};

struct Node {
  int32_t parent = -1;
  int32_t action = -1;       // primitive taken from the parent
  int32_t first_edge = -1;   // start of the edge block, -1 when not expanded
  int32_t visits = 0;        // N(s)
  int32_t virtual_visits = 0;
  int16_t depth = 0;
  int8_t mover = 0;          // tree-agent index that chooses at this node
  NodeKind kind = NodeKind::kPending;
  TerminalReason reason = TerminalReason::kNone;
  // The chance, as the ego sees it, that this node's mover does not give way
  // to the ego's move just before it (PlannerConfig::yield_risk_weight):
  // the ego's value passing up through it is mixed with a collision.
  float yield_risk = 0.0f;
};

// S(s,a) with the given visit counts.
inline double exploration_term(double parent_visits, double edge_visits, double p_theta) {
  return std::sqrt(parent_visits) / (edge_visits + 1.0) * p_theta;
}

// U(s,a). Pending (virtual-loss) visits count as visits that returned
// `virtual_loss_value`, which steers the other leaves of a batch elsewhere.
inline double uct_score(const Edge& e, int parent_visits, double c1, double c2,
                        double virtual_loss_value = 0.0) {
  const double n = e.n, vl = e.virtual_loss;
  const double q = vl > 0.0 ? (n * e.q + vl * virtual_loss_value) / (n + vl) : e.q;
  return q + c1 * exploration_term(parent_visits, n + vl, e.p_theta) + c2 * e.r;
}

// The paper's update of one edge on the path of a simulation that returned v.
inline void update_edge(Edge& e, double v) {
  const double n = e.n;
  e.q = static_cast<float>((n * e.q + v) / (n + 1.0));
  e.r = static_cast<float>((n * e.r + e.p_r) / (n + 1.0));
  e.n += 1;
}

class SearchTree {
 public:
  // Empties the tree for `num_agents` tree agents and `num_actions` edges per
  // expanded node; keeps the memory and grows it only to `node_capacity`.
  void reset(int num_agents, int num_actions, int node_capacity);

  int size() const { return size_; }
  int capacity() const { return capacity_; }
  bool full() const { return size_ >= capacity_; }
  int num_agents() const { return num_agents_; }
  int num_actions() const { return num_actions_; }
  int edge_blocks() const { return blocks_; }

  // Replaces this tree with the subtree of `src` under `src_root` (which
  // becomes node 0, its parent link cut), renumbering nodes and edge blocks
  // in breadth-first order; capacity is the subtree's size plus
  // `extra_capacity`. Used for tree reuse between decisions.
  void assign_subtree(const SearchTree& src, int src_root, int extra_capacity);

  // New node, its agent states copied from `parent` (none for the root).
  // Returns -1 when the tree is full.
  int add_node(int parent, int action);
  // Gives `node` its block of edges (zeroed). Returns the first edge index.
  int expand(int node);

  Node& node(int i) { return nodes_[static_cast<size_t>(i)]; }
  const Node& node(int i) const { return nodes_[static_cast<size_t>(i)]; }
  Edge* edges(int i) { return edges_.data() + nodes_[static_cast<size_t>(i)].first_edge; }
  const Edge* edges(int i) const { return edges_.data() + nodes_[static_cast<size_t>(i)].first_edge; }
  AgentNodeState* states(int i) { return states_.data() + static_cast<size_t>(i) * num_agents_; }
  const AgentNodeState* states(int i) const {
    return states_.data() + static_cast<size_t>(i) * num_agents_;
  }
  // v(s) per tree agent.
  float* values(int i) { return values_.data() + static_cast<size_t>(i) * num_agents_; }
  const float* values(int i) const { return values_.data() + static_cast<size_t>(i) * num_agents_; }

 private:
  int num_agents_ = 0, num_actions_ = 0, capacity_ = 0, size_ = 0, blocks_ = 0;
  std::vector<Node> nodes_;
  std::vector<AgentNodeState> states_;
  std::vector<float> values_;
  std::vector<Edge> edges_;
};

}  // namespace sorts
