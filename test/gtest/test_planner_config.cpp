// config/planner.yaml: the committed file holds the code's defaults, and
// malformed files name the source and the key.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "sorts/planner_config_yaml.h"

namespace {
const std::string kFile = std::string(SORTS_SOURCE_DIR) + "/config/planner.yaml";

void expect_error(const std::string& yaml, const std::string& words) {
  try {
    sorts::planner_config_from_yaml(yaml, "test.yaml");
    ADD_FAILURE() << "no error for " << yaml;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("test.yaml"), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(PlannerConfigYaml, CommittedFileHoldsTheDefaults) {
  const sorts::PlannerConfig c = sorts::load_planner_config(kFile);
  const sorts::PlannerConfig d;
  EXPECT_EQ(c.c1, d.c1);
  EXPECT_EQ(c.c2, d.c2);
  EXPECT_EQ(c.max_iterations, d.max_iterations);
  EXPECT_EQ(c.max_wall_ms, d.max_wall_ms);
  EXPECT_EQ(c.batch_size, d.batch_size);
  EXPECT_EQ(c.horizon_s, d.horizon_s);
  EXPECT_EQ(c.decision_interval_s, d.decision_interval_s);
  EXPECT_EQ(c.separation.horizontal, d.separation.horizontal);
  EXPECT_FALSE(c.separation.vertical_band_enabled());
  EXPECT_EQ(c.seed, d.seed);
  EXPECT_EQ(c.tree_agents, d.tree_agents);
  EXPECT_EQ(c.tcpa_threat_distance, d.tcpa_threat_distance);
  EXPECT_EQ(c.other_prediction, d.other_prediction);
  EXPECT_EQ(c.check_uncommitted_tree_agents, d.check_uncommitted_tree_agents);
  EXPECT_EQ(c.cornered_escape, d.cornered_escape);
  EXPECT_EQ(c.yield_risk_weight, d.yield_risk_weight);
  EXPECT_EQ(c.decision_order, d.decision_order);
  EXPECT_EQ(c.decision_order_range, d.decision_order_range);
  EXPECT_EQ(c.decision_order_wait_ms, d.decision_order_wait_ms);
  EXPECT_EQ(c.root_move, d.root_move);
  EXPECT_EQ(c.reuse_tree, d.reuse_tree);
  EXPECT_EQ(c.reuse_position_tolerance, d.reuse_position_tolerance);
  EXPECT_NEAR(c.reuse_heading_tolerance, d.reuse_heading_tolerance, 1e-12);
  EXPECT_EQ(c.node_capacity, d.node_capacity);
  EXPECT_EQ(c.goal_value, d.goal_value);
  EXPECT_EQ(c.goal_full_final, d.goal_full_final);
  EXPECT_EQ(c.goal_short_final_fraction, d.goal_short_final_fraction);
  EXPECT_EQ(c.goal_established_fraction, d.goal_established_fraction);
  EXPECT_EQ(c.collision_value, d.collision_value);
  EXPECT_EQ(c.boundary_value, d.boundary_value);
  EXPECT_EQ(c.terrain.height, d.terrain.height);
  EXPECT_EQ(c.runway_margin_s, d.runway_margin_s);
  EXPECT_NEAR(c.terrain.floor_angle, d.terrain.floor_angle, 1e-12);
  EXPECT_NEAR(c.terrain.corridor_angle, d.terrain.corridor_angle, 1e-12);
  EXPECT_EQ(c.terrain.threshold_height, d.terrain.threshold_height);
  EXPECT_NEAR(c.pattern_speed.max_airspeed, d.pattern_speed.max_airspeed, 1e-9);
  EXPECT_EQ(c.pattern_speed.radius, d.pattern_speed.radius);
  EXPECT_EQ(c.field_crossing.min_height, d.field_crossing.min_height);
  EXPECT_EQ(c.field_crossing.margin, d.field_crossing.margin);
  const sorts::BaselineConfig b = sorts::load_baseline_config(kFile);
  EXPECT_EQ(b.lambda, sorts::BaselineConfig{}.lambda);
  EXPECT_EQ(b.prune_separation, sorts::BaselineConfig{}.prune_separation);
}

TEST(PlannerConfigYaml, ReadsChoicesAndRosparamStyleMaps) {
  const sorts::PlannerConfig c = sorts::planner_config_from_yaml(
      "tree_agents: all\nother_prediction: most_likely_intent\nseparation_vertical_band_m: 300\nbatch_size: 4\n",
      "rosparam");
  EXPECT_EQ(c.tree_agents, sorts::TreeAgentsRule::kAll);
  EXPECT_EQ(c.other_prediction, sorts::OtherAgentsPrediction::kMostLikelyIntent);
  EXPECT_TRUE(c.separation.vertical_band_enabled());
  EXPECT_EQ(c.separation.vertical_band, 300.0);
  EXPECT_EQ(c.batch_size, 4);
  EXPECT_EQ(c.c1, 2.0);  // absent keys keep their defaults
  const sorts::PlannerConfig p = sorts::planner_config_from_yaml("pattern_max_airspeed_kt: 85\n", "rosparam");
  EXPECT_NEAR(p.pattern_speed.max_airspeed, 85.0 * 1852.0 / 3600.0, 1e-9);  // knots in the file, m/s inside
  EXPECT_TRUE(p.pattern_speed.enabled());
  EXPECT_FALSE(c.pattern_speed.enabled());  // off by default
  EXPECT_EQ(c.cornered_escape, sorts::CorneredEscape::kStraightOn);
  EXPECT_EQ(sorts::planner_config_from_yaml("cornered_escape: coordinated\n", "rosparam").cornered_escape,
            sorts::CorneredEscape::kCoordinated);
  EXPECT_EQ(c.decision_order, sorts::DecisionOrder::kById);  // the default since #14 measured it
  EXPECT_EQ(sorts::planner_config_from_yaml("decision_order: independent\n", "rosparam").decision_order,
            sorts::DecisionOrder::kIndependent);
  const sorts::PlannerConfig o = sorts::planner_config_from_yaml(
      "decision_order: by_id\ndecision_order_range_m: 2500\ndecision_order_wait_ms: 1500\n", "rosparam");
  EXPECT_EQ(o.decision_order, sorts::DecisionOrder::kById);
  EXPECT_EQ(o.decision_order_range, 2500.0);
  EXPECT_EQ(o.decision_order_wait_ms, 1500.0);
  EXPECT_EQ(c.root_move, sorts::RootMove::kWhole);  // the paper's, until measured otherwise
  EXPECT_EQ(sorts::planner_config_from_yaml("root_move: as_flown\n", "rosparam").root_move, sorts::RootMove::kAsFlown);
}

TEST(PlannerConfigYaml, BadFilesNameTheKey) {
  expect_error("planner:\n  c3: 1.0\n", "planner.c3 is not a known key");
  expect_error("planner:\n  c1: fast\n", "planner.c1 has the wrong type");
  expect_error("planner:\n  tree_agents: some\n", "planner.tree_agents must be one of");
  expect_error("planner:\n  cornered_escape: left\n", "planner.cornered_escape must be one of");
  expect_error("planner:\n  yield_risk_weight: 1.5\n", "yield_risk_weight must be in [0, 1]");
  expect_error("planner:\n  decision_order: first\n", "planner.decision_order must be one of");
  expect_error("planner:\n  root_move: rolled\n", "planner.root_move must be one of");
  expect_error("planner:\n  decision_order_range_m: 0\n", "decision_order_range_m must be positive");
  expect_error("planner:\n  decision_order_wait_ms: -1\n", "decision_order_wait_ms must be in [0, 60000]");
  expect_error("planner:\n  batch_size: 0\n", "batch_size must be >= 1");
  expect_error("planner:\n  goal_established_fraction: 1.0\n", "goal_established_fraction must be in [0, 1)");
  expect_error("planner:\n  terrain_floor_angle_deg: 12\n", "terrain_floor_angle_deg must be in [0, 10)");
  expect_error("planner:\n  terrain_threshold_height_m: -5\n", "terrain_threshold_height_m must be in [0, terrain_clearance_m]");
  expect_error("planner:\n  terrain_threshold_height_m: 80\n", "terrain_threshold_height_m must be in [0, terrain_clearance_m]");
  expect_error("planner:\n  pattern_max_airspeed_kt: -1\n", "pattern_max_airspeed_kt must be >= 0 (0: off)");
  expect_error("planner:\n  pattern_speed_radius_m: 0\n", "pattern_speed_radius_m must be positive");
  expect_error("planner:\n  field_crossing_above_pattern_m: -1\n", "field_crossing_above_pattern_m must be >= 0 (0: off)");
  expect_error("planner:\n  field_crossing_margin_m: -1\n", "field_crossing_margin_m must be >= 0");
  expect_error("planner: [1, 2]\n", "'planner' is not a map");
  expect_error("planner:\n  c1: [\n", "not valid YAML");
  EXPECT_THROW(sorts::load_planner_config("/nonexistent/planner.yaml"), std::runtime_error);
  EXPECT_THROW(sorts::baseline_config_from_yaml("baseline:\n  lambda: 2\n", "b.yaml"), std::runtime_error);
}
