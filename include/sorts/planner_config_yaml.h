// Planner and baseline parameters from YAML (config/planner.yaml), so nodes
// and experiments tune the search without a rebuild. Every key is optional
// (the defaults of PlannerConfig / BaselineConfig apply); an unknown key or
// a value of the wrong type throws std::runtime_error naming the source and
// the key, and the result is checked with validate_config.
#pragma once

#include <string>

#include "sorts/baseline_planner.h"
#include "sorts/mcts_planner.h"

namespace sorts {

// `text` holds a YAML document with a `planner:` map (or the map itself, as
// rosparams hold it); `source` names it in error messages.
PlannerConfig planner_config_from_yaml(const std::string& text, const std::string& source);
PlannerConfig load_planner_config(const std::string& path);
// The `baseline:` map of the same file.
BaselineConfig baseline_config_from_yaml(const std::string& text, const std::string& source);
BaselineConfig load_baseline_config(const std::string& path);

}  // namespace sorts
