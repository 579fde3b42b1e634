// planner_bench: speed of the SoRTS search with the analytic stand-in
// evaluators on fixed 2-, 3- and 4-aircraft situations around KBTP.
// Single-threaded. Prints one JSON object:
//   {"config": {...}, "situations": [{"name", "agents", "sims_per_s_standin",
//    "leaves_per_s_standin", "latency_ms_median", "latency_ms_p95", ...}], ...}
// Usage: planner_bench [--iterations N] [--batch B] [--decisions K] [--config-dir DIR]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "sorts/baseline_planner.h"
#include "sorts/config_yaml.h"
#include "sorts/mcts_planner.h"
#include "sorts/standin_models.h"
#include "sorts/units.h"

namespace u = sorts::units;

namespace {

sorts::AgentInput agent(int id, double x, double y, double z, double heading_deg, double speed_kt, int runway,
                        bool ego) {
  sorts::AgentInput a;
  a.id = id;
  a.pose.position = {x, y, z};
  a.pose.heading = u::deg(heading_deg);
  a.airspeed = u::knots(speed_kt);
  a.goal_runway = runway;
  a.is_ego = ego;
  const Eigen::Vector3d v(a.airspeed * std::cos(a.pose.heading), a.airspeed * std::sin(a.pose.heading), 0.0);
  for (int k = 10; k >= 0; --k) a.history.push_back(a.pose.position - k * v);
  return a;
}

struct Named {
  std::string name;
  sorts::Situation situation;
  bool all_in_tree = false;
};

std::vector<Named> situations(const sorts::Airport& airport) {
  const double pattern = airport.pattern_altitude_msl();
  // Ego on the 45-degree entry to runway 08's downwind.
  const sorts::AgentInput ego = agent(1, 3200, 3900, pattern, -135, 80, 0, true);
  // Traffic on downwind for 08, converging with the ego's entry.
  const sorts::AgentInput downwind = agent(2, 2600, 1400, pattern, 180, 90, 0, false);
  // A straight-in from the west for 08, 6 km out.
  const sorts::AgentInput straight_in = agent(3, -6000, 300, pattern + 100, 0, 100, 0, false);
  // Crossing traffic from the north, heading south through the pattern.
  const sorts::AgentInput crossing = agent(4, 1500, 7000, pattern + 50, -90, 110, 1, false);
  std::vector<Named> out(4);
  out[0].name = "entry_vs_downwind";
  out[0].situation.agents = {ego, downwind};
  out[1].name = "entry_downwind_straight_in";
  out[1].situation.agents = {ego, downwind, straight_in};
  out[2].name = "entry_downwind_straight_in_crossing";
  out[2].situation.agents = {ego, downwind, straight_in, crossing};
  // The same four with every aircraft in the tree (TreeAgentsRule::kAll).
  out[3] = out[2];
  out[3].name = "entry_downwind_straight_in_crossing_all_in_tree";
  out[3].all_in_tree = true;
  return out;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx)), hi = static_cast<size_t>(std::ceil(idx));
  return v[lo] + (idx - lo) * (v[hi] - v[lo]);
}

}  // namespace

int main(int argc, char** argv) {
  int iterations = 2000, batch = 16, decisions = 20;
  std::string config_dir = std::string(SORTS_SOURCE_DIR) + "/config";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "planner_bench: " << arg << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--iterations") {
      iterations = std::stoi(next());
    } else if (arg == "--batch") {
      batch = std::stoi(next());
    } else if (arg == "--decisions") {
      decisions = std::stoi(next());
    } else if (arg == "--config-dir") {
      config_dir = next();
    } else {
      std::cerr << "usage: planner_bench [--iterations N] [--batch B] [--decisions K] [--config-dir DIR]\n";
      return 2;
    }
  }
  try {
    const sorts::Airport airport = sorts::load_airport(config_dir + "/airport.yaml");
    const sorts::PrimitiveLibrary library(sorts::load_primitive_config(config_dir + "/primitives.yaml"));
    sorts::standin::AnalyticIntentModel intent(library, airport);
    sorts::standin::AnalyticValueModel value(airport, 0, 1);
    sorts::standin::PolylineReferenceModel reference;
    for (int r = 0; r < static_cast<int>(airport.runways.size()); ++r) {
      reference.set_runway_path(r, sorts::standin::approach_path(airport, r));
    }
    sorts::PlannerConfig config;
    config.max_iterations = iterations;
    config.batch_size = batch;

    std::ostringstream js;
    js.precision(6);
    js << "{\"benchmark\": \"planner_bench\", \"evaluators\": \"analytic stand-in\", \"threads\": 1, "
       << "\"config\": {\"max_iterations\": " << iterations << ", \"batch_size\": " << batch
       << ", \"c1\": " << config.c1 << ", \"c2\": " << config.c2 << ", \"horizon_s\": " << config.horizon_s
       << ", \"separation_m\": " << config.separation.horizontal << ", \"decisions_per_situation\": " << decisions
       << "}, \"situations\": [";
    bool first = true;
    for (const Named& n : situations(airport)) {
      sorts::PlannerConfig c = config;
      if (n.all_in_tree) c.tree_agents = sorts::TreeAgentsRule::kAll;
      sorts::MctsPlanner planner(c, library, airport, value, reference, intent);
      sorts::BaselinePlanner baseline(sorts::BaselineConfig{}, library, airport, reference, intent);
      planner.plan(n.situation);  // warm-up: first-touch of the tree's memory
      std::vector<double> latency, baseline_latency;
      double sims = 0, leaves = 0, search_s = 0, calls = 0, nodes = 0, depth = 0;
      int tree_agents = 0;
      for (int k = 0; k < decisions; ++k) {
        sorts::Situation s = n.situation;
        s.time = 10.0 * k;
        const sorts::Decision d = planner.plan(s);
        latency.push_back(d.latency_ms);
        sims += d.iterations;
        leaves += d.leaves_evaluated;
        calls += d.intent_calls;
        nodes += d.nodes;
        depth += d.max_depth;
        search_s += d.latency_ms / 1000.0;
        tree_agents = static_cast<int>(d.tree_agent_ids.size());
        baseline_latency.push_back(baseline.plan(s).latency_ms);
      }
      js << (first ? "" : ", ") << "{\"name\": \"" << n.name << "\", \"agents\": " << n.situation.agents.size()
         << ", \"tree_agents\": " << tree_agents << ", \"tree_rule\": \""
         << (n.all_in_tree ? "all" : "ego_and_closest_by_tcpa") << "\"" << ", \"sims_per_s_standin\": " << sims / search_s
         << ", \"leaves_per_s_standin\": " << leaves / search_s
         << ", \"latency_ms_median\": " << percentile(latency, 0.5)
         << ", \"latency_ms_p95\": " << percentile(latency, 0.95) << ", \"iterations_per_decision\": "
         << sims / decisions << ", \"nodes_per_decision\": " << nodes / decisions
         << ", \"intent_calls_per_decision\": " << calls / decisions << ", \"max_depth_mean\": " << depth / decisions
         << ", \"baseline_latency_ms_median\": " << percentile(baseline_latency, 0.5) << "}";
      first = false;
    }
    js << "]}";
    std::cout << js.str() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "planner_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
