#include "sorts/planner_config_yaml.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "yaml_document.h"

#include "sorts/units.h"

namespace sorts {
namespace {

// Reads optional keys of one map and rejects the ones it was not asked for,
// so a misspelt key does not silently leave a default in place.
class Keys {
 public:
  Keys(YAML::Node map, std::string source, std::string section)
      : map_(std::move(map)), source_(std::move(source)), section_(std::move(section)) {}

  template <typename T>
  void get(const std::string& key, T* out) {
    known_.insert(key);
    const YAML::Node v = map_[key];
    if (!v) return;
    try {
      *out = v.as<T>();
    } catch (const YAML::Exception&) {
      throw error(key, "has the wrong type");
    }
  }
  void number(const std::string& key, double* out) {
    get(key, out);
    if (!std::isfinite(*out)) throw error(key, "is not finite");
  }
  std::string choice(const std::string& key, const std::string& fallback, const std::set<std::string>& allowed) {
    std::string v = fallback;
    get(key, &v);
    if (!allowed.count(v)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw error(key, "must be one of: " + list);
    }
    return v;
  }
  void finish() const {
    for (const auto& kv : map_) {
      const std::string key = kv.first.as<std::string>();
      if (section_ == "planner" && key == "baseline") continue;  // a sibling section in the same document
      if (section_ == "baseline" && key == "planner") continue;
      if (!known_.count(key)) throw error(key, "is not a known key");
    }
  }

 private:
  std::runtime_error error(const std::string& key, const std::string& what) const {
    return std::runtime_error(source_ + ": " + section_ + "." + key + " " + what);
  }
  YAML::Node map_;
  std::string source_, section_;
  std::set<std::string> known_;
};

}  // namespace

PlannerConfig planner_config_from_yaml(const std::string& text, const std::string& source) {
  PlannerConfig c;
  Keys k(detail::yaml_section(text, source, "planner"), source, "planner");
  k.number("c1", &c.c1);
  k.number("c2", &c.c2);
  k.get("max_iterations", &c.max_iterations);
  k.number("max_wall_ms", &c.max_wall_ms);
  k.get("batch_size", &c.batch_size);
  k.number("horizon_s", &c.horizon_s);
  k.number("decision_interval_s", &c.decision_interval_s);
  k.number("separation_horizontal_m", &c.separation.horizontal);
  double band = 0.0;
  k.number("separation_vertical_band_m", &band);
  c.separation.vertical_band = band > 0.0 ? band : std::numeric_limits<double>::infinity();
  k.get("seed", &c.seed);
  c.tree_agents = k.choice("tree_agents", "ego_and_closest_by_tcpa", {"ego_and_closest_by_tcpa", "all"}) == "all"
                      ? TreeAgentsRule::kAll
                      : TreeAgentsRule::kEgoAndClosestByTcpa;
  k.number("tcpa_threat_distance_m", &c.tcpa_threat_distance);
  c.other_prediction = k.choice("other_prediction", "constant_velocity",
                                {"constant_velocity", "most_likely_intent"}) == "most_likely_intent"
                           ? OtherAgentsPrediction::kMostLikelyIntent
                           : OtherAgentsPrediction::kConstantVelocity;
  k.get("check_uncommitted_tree_agents", &c.check_uncommitted_tree_agents);
  k.number("yield_risk_weight", &c.yield_risk_weight);
  c.cornered_escape = k.choice("cornered_escape", "straight_on", {"straight_on", "coordinated"}) == "coordinated"
                          ? CorneredEscape::kCoordinated
                          : CorneredEscape::kStraightOn;
  c.root_move = k.choice("root_move", "whole", {"whole", "as_flown"}) == "as_flown" ? RootMove::kAsFlown
                                                                                       : RootMove::kWhole;
  c.decision_order = k.choice("decision_order", "by_id", {"by_id", "independent"}) == "by_id"
                         ? DecisionOrder::kById
                         : DecisionOrder::kIndependent;
  k.number("decision_order_range_m", &c.decision_order_range);
  k.number("decision_order_wait_ms", &c.decision_order_wait_ms);
  k.get("reuse_tree", &c.reuse_tree);
  k.number("reuse_position_tolerance_m", &c.reuse_position_tolerance);
  double heading_deg = units::to_deg(c.reuse_heading_tolerance);
  k.number("reuse_heading_tolerance_deg", &heading_deg);
  c.reuse_heading_tolerance = units::deg(heading_deg);
  k.get("node_capacity", &c.node_capacity);
  k.number("goal_value", &c.goal_value);
  k.number("goal_full_final_m", &c.goal_full_final);
  k.number("goal_short_final_fraction", &c.goal_short_final_fraction);
  k.number("goal_established_fraction", &c.goal_established_fraction);
  k.number("collision_value", &c.collision_value);
  k.number("boundary_value", &c.boundary_value);
  k.number("terrain_clearance_m", &c.terrain.height);
  k.number("terrain_threshold_height_m", &c.terrain.threshold_height);
  k.number("runway_margin_s", &c.runway_margin_s);
  double floor_deg = units::to_deg(c.terrain.floor_angle), corridor_deg = units::to_deg(c.terrain.corridor_angle);
  k.number("terrain_floor_angle_deg", &floor_deg);
  k.number("terrain_corridor_angle_deg", &corridor_deg);
  c.terrain.floor_angle = units::deg(floor_deg);
  c.terrain.corridor_angle = units::deg(corridor_deg);
  double pattern_kt = c.pattern_speed.max_airspeed / units::kKnotMps;
  k.number("pattern_max_airspeed_kt", &pattern_kt);
  c.pattern_speed.max_airspeed = units::knots(pattern_kt);
  k.number("pattern_speed_radius_m", &c.pattern_speed.radius);
  k.number("field_crossing_above_pattern_m", &c.field_crossing.min_height);
  k.number("field_crossing_margin_m", &c.field_crossing.margin);
  k.finish();
  try {
    validate_config(c);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(source + ": " + e.what());
  }
  return c;
}

PlannerConfig load_planner_config(const std::string& path) { return planner_config_from_yaml(detail::read_text_file(path), path); }

BaselineConfig baseline_config_from_yaml(const std::string& text, const std::string& source) {
  BaselineConfig c;
  Keys k(detail::yaml_section(text, source, "baseline"), source, "baseline");
  k.number("lambda", &c.lambda);
  k.get("prune_separation", &c.prune_separation);
  k.number("separation_horizontal_m", &c.separation.horizontal);
  double band = 0.0;
  k.number("separation_vertical_band_m", &band);
  c.separation.vertical_band = band > 0.0 ? band : std::numeric_limits<double>::infinity();
  k.finish();
  if (!(c.lambda >= 0.0 && c.lambda <= 1.0)) throw std::runtime_error(source + ": baseline.lambda must be in [0, 1]");
  return c;
}

BaselineConfig load_baseline_config(const std::string& path) {
  return baseline_config_from_yaml(detail::read_text_file(path), path);
}

}  // namespace sorts
