// planner_bench: speed of the SoRTS search with the analytic stand-in
// evaluators on fixed 2-, 3- and 4-aircraft situations around KBTP.
// Single-threaded. Prints one JSON object:
//   {"config": {...}, "situations": [{"name", "agents", "sims_per_s_standin",
//    "leaves_per_s_standin", "latency_ms_median", "latency_ms_p95", ...,
//    "decision_ms_median_50_searches_service", "decision_ms_p95_50_searches_service",
//    "decision_ms_median_1000_searches_service", "searches_in_1s_service"}], "service": {...}}
// The *_service figures come from the deployed configuration: the real
// evaluators (cost map, reference paths) and the intent service
// /intent/query through the node's client (sorts::ServiceIntentModel). The
// bench starts a ROS master and the service (`rosrun sorts intent_service`,
// or --intent-command) when none is running, and stops what it started; when
// the service cannot be started or does not answer, those figures are null
// and "service.skipped" says why.
// Usage: planner_bench [--json] [--iterations N] [--batch B] [--decisions K] [--config-dir DIR]
//                      [--no-service] [--service-searches K] [--service-iterations N]
//                      [--intent-command CMD] [--service-wait-s S]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ros/ros.h>

#include "sorts/baseline_planner.h"
#include "sorts/config_yaml.h"
#include "intent_client.h"
#include "sorts/mcts_planner.h"
#include "sorts/planner_config_yaml.h"
#include "sorts/models.h"
#include "sorts/reference_path.h"
#include "standin_models.h"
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

// A child process started with `sh -c cmd` in its own process group, so it
// and what it spawns (roscore's rosmaster, rosrun's python) stop together.
struct Child {
  pid_t pid = -1;
  std::string what;
  static Child start(const std::string& cmd, const std::string& what) {
    Child c;
    c.what = what;
    c.pid = fork();
    if (c.pid == 0) {
      setpgid(0, 0);
      // Quiet: the bench's stdout is its JSON.
      if (!freopen("/dev/null", "w", stdout)) _exit(127);
      execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    if (c.pid > 0) setpgid(c.pid, c.pid);
    return c;
  }
  bool running() const {
    if (pid <= 0) return false;
    int status = 0;
    return waitpid(pid, &status, WNOHANG) == 0;
  }
  void stop() {
    if (pid <= 0) return;
    kill(-pid, SIGINT);
    for (int i = 0; i < 50 && running(); ++i) usleep(100000);
    if (running()) kill(-pid, SIGKILL);
    waitpid(pid, nullptr, 0);
    pid = -1;
  }
};

template <typename F>
bool wait_until(F ready, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    usleep(200000);
  }
  return ready();
}

struct ServiceFigures {
  bool measured = false;
  double median_ms = 0.0, p95_ms = 0.0, median_1000_ms = 0.0, searches_1s = 0.0;
  double calls_per_1000 = 0.0, call_ms_mean = 0.0, nodes_per_call = 0.0;  // of the 1000-search decisions
  long fallbacks = 0;
};

std::string json_number_or_null(bool ok, double v) {
  if (!ok) return "null";
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}

}  // namespace

int main(int argc, char** argv) {
  int iterations = 2000, batch = 0, decisions = 20;  // batch 0: the deployed config/planner.yaml's
  // The figures: decisions of 50 searches (the paper code's budget),
  // 20 of them, each with a cold intent cache; and searches in a 1 s budget.
  int service_searches = 20, service_iterations = 50;
  const int service_searches_1000 = 5;  // decisions of 1000 searches (about a second each before #13)
  double service_wait_s = 60.0;
  bool use_service = true;
  std::string intent_command = "rosrun sorts intent_service";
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
    } else if (arg == "--json") {
      // The output is always one JSON object; the flag is accepted for clarity.
    } else if (arg == "--no-service") {
      use_service = false;
    } else if (arg == "--service-searches") {
      service_searches = std::stoi(next());
    } else if (arg == "--service-iterations") {
      service_iterations = std::stoi(next());
    } else if (arg == "--intent-command") {
      intent_command = next();
    } else if (arg == "--service-wait-s") {
      service_wait_s = std::stod(next());
    } else {
      std::cerr << "usage: planner_bench [--json] [--iterations N] [--batch B] [--decisions K] [--config-dir DIR]\n"
                   "                     [--no-service] [--service-searches K] [--service-iterations N]\n"
                   "                     [--intent-command CMD] [--service-wait-s S]\n";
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
    // The batch size the nodes deploy (config/planner.yaml) unless --batch says otherwise.
    config.batch_size = batch > 0 ? batch : sorts::load_planner_config(config_dir + "/planner.yaml").batch_size;
    batch = config.batch_size;

    // The deployed evaluators for the service figures.
    const sorts::CostMap cost_map = sorts::CostMap::load(config_dir + "/cost_map.bin");
    const sorts::ReferencePathSet paths = sorts::ReferencePathSet::load(config_dir + "/reference_paths.csv", airport);
    const sorts::CostMapValueModel real_value(cost_map);
    sorts::PathReferenceModel real_reference(paths, airport);
    real_reference.set_vertical_weight(sorts::PathReferenceModel::kPilotVerticalWeight);
    real_reference.set_circuit_temperature(sorts::PathReferenceModel::kPilotCircuitTemperature);
    real_reference.set_circuit_rollout(sorts::PathReferenceModel::kPilotCircuitRollout);
    real_reference.set_final_temperature(sorts::PathReferenceModel::kPilotFinalTemperature);

    // ROS master and intent service: use running ones, else start them.
    std::vector<Child> children;
    std::string skipped;
    std::unique_ptr<sorts::ServiceIntentModel> service;
    const std::string service_name = "/intent/query";
    if (!use_service) {
      skipped = "--no-service given";
    } else {
      int ros_argc = 1;
      char name[] = "planner_bench";
      char* ros_argv[] = {name, nullptr};
      ros::init(ros_argc, ros_argv, "planner_bench",
                ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
      if (!ros::master::check()) {
        std::cerr << "planner_bench: no ROS master at " << ros::master::getURI() << "; starting roscore\n";
        children.push_back(Child::start("roscore -p " + std::to_string(ros::master::getPort()), "roscore"));
        if (!wait_until([] { return ros::master::check(); }, 30.0)) {
          skipped = "no ROS master at " + ros::master::getURI() + " and roscore did not start";
        }
      }
      if (skipped.empty() && !ros::service::exists(service_name, false)) {
        std::cerr << "planner_bench: " << service_name << " is not advertised; starting `" << intent_command << "`\n";
        children.push_back(Child::start(intent_command, "intent service"));
        Child& c = children.back();
        wait_until([&] { return ros::service::exists(service_name, false) || !c.running(); }, service_wait_s);
        if (!ros::service::exists(service_name, false)) {
          skipped = c.running() ? "`" + intent_command + "` did not advertise " + service_name + " within " +
                                      std::to_string(static_cast<int>(service_wait_s)) + " s"
                                : "`" + intent_command + "` could not be started or exited (is the intent service "
                                  "installed?)";
        }
      }
      if (skipped.empty()) {
        sorts::IntentClientConfig ic;
        ic.service = service_name;
        ic.call_deadline_ms = 5000.0;  // a benchmark measures the service, it does not fall back on it
        service = std::make_unique<sorts::ServiceIntentModel>(ic, library.size());
        // Probe: one decision's worth of a single query must be answered.
        sorts::IntentBatch probe;
        probe.num_agents = 1;
        probe.history_length = ic.history_length;
        probe.positions.assign(static_cast<size_t>(ic.history_length) * 3, 0.0);
        for (int k = 0; k < ic.history_length; ++k) {
          probe.positions[k * 3] = -6000.0 + 41.0 * k;
          probe.positions[k * 3 + 2] = airport.pattern_altitude_msl();
        }
        probe.mover = {0};
        probe.goals = {0};
        sorts::PrimitiveRows rows(1, library.size());
        service->begin_decision();
        service->predict(probe, rows);
        if (service->decision_fell_back()) {
          skipped = service_name + " does not answer: " + service->stats().last_error;
          service.reset();
        }
      }
      if (!skipped.empty()) std::cerr << "planner_bench: skipping the service figures: " << skipped << "\n";
    }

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
         << ", \"baseline_latency_ms_median\": " << percentile(baseline_latency, 0.5);
      ServiceFigures f;
      if (service) {
        sorts::PlannerConfig sc = c;
        sc.max_iterations = service_iterations;
        sorts::MctsPlanner sp(sc, library, airport, real_value, real_reference, *service);
        const long fallbacks_before = service->stats().fallback_decisions;
        std::vector<double> lat;
        for (int k = 0; k < service_searches; ++k) {
          sorts::Situation s = n.situation;
          s.time = 10.0 * k;
          service->clear_cache();  // every decision pays for its own intent calls
          service->begin_decision();
          lat.push_back(sp.plan(s).latency_ms);
        }
        // The self-play budget: decisions of 1000 searches, cold cache.
        sorts::PlannerConfig s1000 = c;
        s1000.max_iterations = 1000;
        sorts::MctsPlanner p1000(s1000, library, airport, real_value, real_reference, *service);
        std::vector<double> lat1000;
        const sorts::IntentClientStats before = service->stats();
        for (int k = 0; k < service_searches_1000; ++k) {
          sorts::Situation s = n.situation;
          s.time = 10.0 * k;
          service->clear_cache();
          service->begin_decision();
          lat1000.push_back(p1000.plan(s).latency_ms);
        }
        f.median_1000_ms = percentile(lat1000, 0.5);
        const sorts::IntentClientStats& after = service->stats();
        const long calls_1000 = after.calls - before.calls;
        f.calls_per_1000 = static_cast<double>(calls_1000) / service_searches_1000;
        f.call_ms_mean = calls_1000 > 0 ? (after.call_ms_total - before.call_ms_total) / calls_1000 : 0.0;
        f.nodes_per_call = calls_1000 > 0 ? static_cast<double>(after.nodes_queried - before.nodes_queried) / calls_1000
                                          : 0.0;
        // Simulations in a 1 s anytime budget: the median of three searches.
        sorts::PlannerConfig s1 = c;
        s1.max_iterations = 0;
        s1.max_wall_ms = 1000.0;
        sorts::MctsPlanner p1(s1, library, airport, real_value, real_reference, *service);
        std::vector<double> in_1s;
        for (int k = 0; k < 3; ++k) {
          service->clear_cache();
          service->begin_decision();
          in_1s.push_back(p1.plan(n.situation).iterations);
        }
        f.measured = true;
        f.median_ms = percentile(lat, 0.5);
        f.p95_ms = percentile(lat, 0.95);
        f.searches_1s = percentile(in_1s, 0.5);
        f.fallbacks = service->stats().fallback_decisions - fallbacks_before;
      }
      js << ", \"decision_ms_median_50_searches_service\": " << json_number_or_null(f.measured, f.median_ms)
         << ", \"decision_ms_p95_50_searches_service\": " << json_number_or_null(f.measured, f.p95_ms)
         << ", \"decision_ms_median_1000_searches_service\": " << json_number_or_null(f.measured, f.median_1000_ms)
         << ", \"intent_calls_per_1000_searches_service\": " << json_number_or_null(f.measured, f.calls_per_1000)
         << ", \"intent_call_ms_mean_service\": " << json_number_or_null(f.measured, f.call_ms_mean)
         << ", \"intent_nodes_per_call_service\": " << json_number_or_null(f.measured, f.nodes_per_call)
         << ", \"searches_in_1s_service\": " << json_number_or_null(f.measured, f.searches_1s)
         << ", \"service_fallback_decisions\": " << json_number_or_null(f.measured, f.fallbacks) << "}";
      first = false;
    }
    js << "], \"service\": {\"name\": " << json_string(service_name) << ", \"measured\": "
       << (service ? "true" : "false") << ", \"searches\": " << service_searches
       << ", \"iterations\": " << service_iterations << ", \"evaluators\": \"cost map + reference paths\""
       << ", \"skipped\": " << (skipped.empty() ? std::string("null") : json_string(skipped)) << "}}";
    service.reset();
    for (Child& ch : children) ch.stop();
    std::cout << js.str() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "planner_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
