// The paper's baseline: no search, the ego flies
//   a = argmax_a  lambda p_r(s,a) + (1 - lambda) p_theta(s,a)
// over its successors from the current traffic picture (one intent query).
// Optionally (off by default, as in the paper) actions that lose separation
// with the other aircraft flying straight on are excluded first.
#pragma once

#include <vector>

#include "sorts/airport.h"
#include "sorts/evaluators.h"
#include "sorts/mcts_planner.h"
#include "sorts/primitive_library.h"
#include "sorts/separation.h"
#include "sorts/situation.h"

namespace sorts {

struct BaselineConfig {
  double lambda = 0.3;  // weight of the reference prior (paper)
  bool prune_separation = false;
  SeparationConfig separation;
};

class BaselinePlanner {
 public:
  // Throws std::invalid_argument for lambda outside [0, 1].
  BaselinePlanner(const BaselineConfig& config, const PrimitiveLibrary& library, const Airport& airport,
                  const ReferenceModel& reference, IntentModel& intent);

  // Same contract as MctsPlanner::plan: bad input throws std::invalid_argument.
  Decision plan(const Situation& situation);

 private:
  BaselineConfig config_;
  const PrimitiveLibrary& library_;
  const Airport& airport_;
  const ReferenceModel& reference_;
  IntentModel& intent_;
  SeparationChecker separation_;
  SuccessorTrajectories successors_;
  ObstacleSet obstacles_;
  std::vector<uint8_t> conflict_;
  Eigen::ArrayXd p_r_;
  IntentBatch batch_;
  PrimitiveRows p_theta_;
};

}  // namespace sorts
