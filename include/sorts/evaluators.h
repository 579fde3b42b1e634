// The three evaluators that guide the search, kept behind small interfaces
// (in the spirit of OpenSpiel's evaluators) so the planner core is tested
// with deterministic stand-ins and deployed with the real cost map,
// reference paths and intent service.
//
//  ValueModel      v(s) of one agent's state          (cost map)
//  ReferenceModel  p_r over one agent's successors    (reference paths)
//  IntentModel     p_theta over one agent's successors, BATCHED over many
//                  tree nodes per call                (intent network)
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "sorts/pose.h"
#include "sorts/primitive_library.h"
#include "sorts/reference_path.h"  // PathKind (reference_path.h does not include this header: no cycle)

namespace sorts {

// Probabilities over the primitive library, one row per query, row-major.
using PrimitiveRows = Eigen::Array<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Which agent a question is about: its index in the Situation, its id, its
// goal runway (index into Airport::runways; a departure's: the runway it took
// off from) and what it is doing (kArrival: landing, kDeparture: leaving; the
// planner fills it from AgentInput::task). A reference-path set keys its
// paths on these; the planner does not interpret them.
struct AgentKey {
  int index = 0;
  int id = 0;
  int goal_runway = 0;
  PathKind kind = PathKind::kArrival;
};

// v(s): how good one agent's state is, higher is better. The planner's
// terminal values (goal, loss of separation, boundary) are set relative to
// the range [0, 1] that the cost map uses.
class ValueModel {
 public:
  virtual ~ValueModel() = default;
  // `wind_sign` is passed through from the Situation (the cost map has one
  // layer per wind direction along the runway).
  virtual double value(const Eigen::Vector3d& position, double heading, int wind_sign) const = 0;
};

// p_r: a distribution over the successors of one agent's pose that falls
// with the distance between each primitive's future and the agent's
// reference path.
class ReferenceModel {
 public:
  virtual ~ReferenceModel() = default;
  // `successors` holds every primitive flown from `start` (rows = primitives).
  // `out` has one entry per primitive; it need not sum to 1 but must be >= 0.
  virtual void distribution(const AgentKey& agent, const Pose& start,
                            const SuccessorTrajectories& successors,
                            Eigen::Ref<Eigen::ArrayXd> out) const = 0;
  // How far along its reference path the agent is at `position`, in [0, 1]
  // (0: at its start, 1: at its end), NaN when the model cannot tell. The
  // planner values a flying departure by it.
  virtual double progress(const AgentKey& agent, const Eigen::Vector3d& position) const {
    (void)agent;
    (void)position;
    return std::numeric_limits<double>::quiet_NaN();
  }
};

// A batch of intent queries: per tree node, the recent track of every agent
// in the situation (the same agents, in Situation order, for every node of
// one batch) and the agent whose next primitive is asked for. Mirrors
// sorts/IntentNode: positions are [node][agent][step][xyz], oldest step
// first, the last step is the node's "now" for the agent to move, steps dt
// apart.
struct IntentBatch {
  int num_agents = 0;
  int history_length = 0;
  double dt = 1.0;
  std::vector<double> positions;  // size() * num_agents * history_length * 3
  std::vector<int> mover;         // per node: index of the agent to move
  std::vector<int> goals;         // per agent: goal code (intent_goal_code: runway index for landing,
                                  // 2 + compass exit for departing, -1 unknown)
  Eigen::Vector2d wind = Eigen::Vector2d::Zero();  // air-mass velocity [m/s]

  int size() const { return static_cast<int>(mover.size()); }
  // Sample `step` of agent `agent` in node `node`: x, y, z.
  const double* sample(int node, int agent, int step) const {
    return positions.data() +
           ((static_cast<size_t>(node) * num_agents + agent) * history_length + step) * 3;
  }
  double* sample(int node, int agent, int step) {
    return positions.data() +
           ((static_cast<size_t>(node) * num_agents + agent) * history_length + step) * 3;
  }
  // Clears the nodes but keeps the capacity (the planner refills one batch
  // per round without allocating).
  void clear_nodes() {
    positions.clear();
    mover.clear();
  }
};

class IntentModel {
 public:
  virtual ~IntentModel() = default;
  // Number of history samples (t_obs) the model reads, dt apart.
  virtual int history_length() const = 0;
  virtual double history_dt() const { return 1.0; }
  // One distribution over the primitive library per node: `out` has
  // batch.size() rows and one column per primitive, non-negative entries.
  // Throws std::runtime_error when the model cannot answer.
  virtual void predict(const IntentBatch& batch, Eigen::Ref<PrimitiveRows> out) = 0;
};

}  // namespace sorts
