// sorts_planner: the roscpp adapter over the planner core for ONE autonomous
// aircraft (run one per aircraft, each in its own namespace with
// ~aircraft_id). It keeps 1 Hz tracks of every aircraft from /traffic, plans
// on pictures with decision=true (SoRTS or the baseline), answers with an
// AircraftCommand (MODE_PRIMITIVE, decision_stamp = the picture's stamp) on
// /aircraft_command and publishes telemetry on /planner_decision. See README,
// "Planner node", for topics, parameters and the fallback behaviour.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <unordered_set>
#include <vector>

#include <dynamic_reconfigure/server.h>
#include <ros/callback_queue.h>
#include <ros/package.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "sorts/AircraftCommand.h"
#include "sorts/PlannerNodeConfig.h"
#include "sorts/PlannerDecision.h"
#include "sorts/Traffic.h"
#include "sorts/baseline_planner.h"
#include "sorts/config_yaml.h"
#include "sorts/cost_map.h"
#include "intent_client.h"
#include "sorts/mcts_planner.h"
#include "sorts/models.h"
#include "sorts/planner_config_yaml.h"
#include "sorts/reference_path.h"
#include "sorts/traffic_tracks.h"

namespace {

// A rosparam tree as YAML text, so the core's strict loaders (one reader for
// the files and the rosparams) check it: unknown keys and wrong types fail
// with the key's name.
void emit_yaml(const XmlRpc::XmlRpcValue& cv, std::ostringstream& out) {
  // Flow style throughout ({k: v}, [a, b]): valid YAML at any nesting depth.
  XmlRpc::XmlRpcValue& v = const_cast<XmlRpc::XmlRpcValue&>(cv);  // XmlRpc's accessors are not const
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeStruct: {
      out << "{";
      bool first = true;
      for (auto it = v.begin(); it != v.end(); ++it) {
        out << (first ? "" : ", ") << '"' << it->first << "\": ";
        emit_yaml(it->second, out);
        first = false;
      }
      out << "}";
      break;
    }
    case XmlRpc::XmlRpcValue::TypeArray:
      out << "[";
      for (int i = 0; i < v.size(); ++i) {
        if (i) out << ", ";
        emit_yaml(v[i], out);
      }
      out << "]";
      break;
    case XmlRpc::XmlRpcValue::TypeBoolean:
      out << (static_cast<bool>(v) ? "true" : "false");
      break;
    case XmlRpc::XmlRpcValue::TypeInt:
      out << static_cast<int>(v);
      break;
    case XmlRpc::XmlRpcValue::TypeDouble: {
      std::ostringstream d;
      d.precision(17);
      d << static_cast<double>(v);
      std::string s = d.str();
      if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // stays a float in YAML
      out << s;
      break;
    }
    case XmlRpc::XmlRpcValue::TypeString: {
      out << '"';
      for (char c : static_cast<std::string>(v)) {
        if (c == '"' || c == '\\') out << '\\';
        out << c;
      }
      out << '"';
      break;
    }
    default:
      out << "null";
  }
}

std::string param_yaml(const ros::NodeHandle& nh, const std::string& key) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(key, v)) return "";
  std::ostringstream out;
  emit_yaml(v, out);
  return out.str();
}

// A string rosparam; a value of another type (e.g. `runway: 08` read as the
// integer 8) is reported rather than silently replaced by the default.
std::string string_param(const ros::NodeHandle& nh, const std::string& key, const std::string& fallback,
                         std::string* error) {
  XmlRpc::XmlRpcValue v;
  if (!nh.getParam(key, v)) return fallback;
  if (v.getType() == XmlRpc::XmlRpcValue::TypeString) return static_cast<std::string>(v);
  std::ostringstream out;
  emit_yaml(v, out);
  if (error) *error = "~" + key + " must be a string (use type=\"str\" in launch files), not " + out.str();
  return out.str();
}

bool finite_state(const sorts::AircraftState& a) {
  return std::isfinite(a.position.x) && std::isfinite(a.position.y) && std::isfinite(a.position.z) &&
         std::isfinite(a.heading) && std::isfinite(a.airspeed) && std::isfinite(a.vertical_rate);
}

// The core's view of one aircraft of a picture (its state's own stamp: an
// ADS-B report may describe an earlier instant than its picture).
sorts::ObservedAircraft observed(const sorts::AircraftState& a) {
  sorts::ObservedAircraft o;
  o.id = a.id;
  o.position = {a.position.x, a.position.y, a.position.z};
  o.velocity = {a.velocity.x, a.velocity.y, a.velocity.z};
  if (!o.velocity.allFinite()) o.velocity.setZero();
  o.stamp = a.header.stamp.toSec();
  o.heading = a.heading;
  o.airspeed = a.airspeed;
  o.vertical_rate = a.vertical_rate;
  o.on_runway = a.on_runway;
  return o;
}

class PlannerNode {
 public:
  PlannerNode(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), pnh_(pnh) {
    if (!pnh_.getParam("aircraft_id", aircraft_id_)) {
      throw std::runtime_error("~aircraft_id is required (the AircraftState.id this planner flies)");
    }
    planner_kind_ = pnh_.param<std::string>("planner", "sorts");
    if (planner_kind_ != "sorts" && planner_kind_ != "baseline") {
      throw std::runtime_error("~planner must be 'sorts' or 'baseline', not '" + planner_kind_ + "'");
    }
    const std::string share = ros::package::getPath("sorts");
    const std::string config_dir = share.empty() ? std::string("config") : share + "/config";
    // The airport: the /airport rosparams (airport.launch) when present, else the file.
    const std::string airport_yaml = param_yaml(nh_, "/airport");
    airport_ = airport_yaml.empty()
                   ? sorts::load_airport(pnh_.param<std::string>("airport_config", config_dir + "/airport.yaml"))
                   : sorts::airport_from_yaml(airport_yaml, "rosparam /airport");
    library_ = std::make_unique<sorts::PrimitiveLibrary>(sorts::load_primitive_config(
        pnh_.param<std::string>("primitives_config", config_dir + "/primitives.yaml")));
    cost_map_ = sorts::CostMap::load(pnh_.param<std::string>("cost_map", config_dir + "/cost_map.bin"));
    paths_ = sorts::ReferencePathSet::load(
        pnh_.param<std::string>("reference_paths", config_dir + "/reference_paths.csv"), airport_);
    value_ = std::make_unique<sorts::CostMapValueModel>(cost_map_);
    reference_ = std::make_unique<sorts::PathReferenceModel>(
        paths_, airport_, pnh_.param("reference/temperature_m", sorts::PathReferenceModel::kDefaultTemperature),
        pnh_.param("reference/circuit_zone_m", sorts::PathReferenceModel::kDefaultCircuitZone));
    reference_->set_vertical_weight(
        pnh_.param("reference/vertical_weight", sorts::PathReferenceModel::kPilotVerticalWeight));
    reference_->set_circuit_temperature(
        pnh_.param("reference/circuit_temperature_m", sorts::PathReferenceModel::kPilotCircuitTemperature));
    reference_->set_circuit_rollout(
        pnh_.param("reference/circuit_rollout_s", sorts::PathReferenceModel::kPilotCircuitRollout));
    reference_->set_final_temperature(
        pnh_.param("reference/final_temperature_m", sorts::PathReferenceModel::kPilotFinalTemperature));

    // Planner constants: ~config/planner and ~config/baseline (config/planner.yaml
    // loaded as rosparams under ~config, since ~planner names the planner kind);
    // absent keys keep the core's defaults.
    const std::string planner_yaml = param_yaml(pnh_, "config/planner");
    const std::string baseline_yaml = param_yaml(pnh_, "config/baseline");
    config_ = planner_yaml.empty() ? sorts::PlannerConfig{}
                                   : sorts::planner_config_from_yaml(planner_yaml, "rosparam ~config/planner");
    baseline_config_ = baseline_yaml.empty()
                           ? sorts::BaselineConfig{}
                           : sorts::baseline_config_from_yaml(baseline_yaml, "rosparam ~config/baseline");
    // How long the simulator flies each decision (the launch file's
    // decision_period): what root_move: as_flown rolls the first move out after.
    const double period = pnh_.param("decision_period_s", config_.decision_interval_s);
    if (period != config_.decision_interval_s) {
      ROS_WARN("sorts_planner %d: decision_interval_s %.1f of the planner constants replaced by the launch file's "
               "decision_period %.1f s (how long the simulator flies each decision)",
               aircraft_id_, config_.decision_interval_s, period);
    }
    config_.decision_interval_s = period;

    // Goal: runway and entry direction names -> the ego's arrival path.
    std::string type_error;
    runway_name_ = string_param(pnh_, "runway", "08", &type_error);
    entry_name_ = string_param(pnh_, "entry", "W", &type_error);
    task_name_ = string_param(pnh_, "task", "arrival", &type_error);
    exit_name_ = string_param(pnh_, "exit", "", &type_error);
    traffic_runway_name_ = string_param(pnh_, "traffic_runway", "", &type_error);
    resolve_goal();
    if (!type_error.empty()) {
      goal_error_ = type_error;
      ROS_ERROR("sorts_planner %d: %s; not planning", aircraft_id_, goal_error_.c_str());
    }

    // The wind comes with each traffic picture (Traffic.wind); a ~wind
    // parameter from older launch files would be silently ignored, so say so.
    if (pnh_.hasParam("wind")) {
      ROS_WARN("sorts_planner %d: ~wind is no longer read: the wind comes with each traffic picture "
               "(Traffic.wind, the flight simulator's steady wind)", aircraft_id_);
    }
    // Seen through ADS-B (planner.launch adsb:=true), another aircraft may be
    // missing from pictures for seconds: it is predicted on through a gap of
    // up to ~coast_s along its last ground velocity (0: an aircraft missing
    // from a picture is gone, as with the simulator's true traffic).
    sorts::TrackConfig tracks;
    tracks.timeout_s = pnh_.param("track_timeout_s", 5.0);
    tracks.coast_s = std::max(0.0, pnh_.param("coast_s", 0.0));
    tree_markers_ = pnh_.param("tree_markers", false);
    max_marker_edges_ = pnh_.param("max_marker_edges", 3000);

    sorts::IntentClientConfig ic;
    ic.service = pnh_.param<std::string>("intent/service", ic.service);
    ic.history_length = pnh_.param("intent/history_length", ic.history_length);
    ic.call_deadline_ms = pnh_.param("intent/deadline_ms", ic.call_deadline_ms);
    ic.cache_capacity = pnh_.param("intent/cache_capacity", ic.cache_capacity);
    if (ic.history_length < 1) throw std::runtime_error("~intent/history_length must be >= 1");
    intent_ = std::make_unique<sorts::ServiceIntentModel>(ic, library_->size());
    // The intent model's t_obs, and at least 30 s: the planner replays the
    // ego's approach from it (a 1/4 mile final takes 13 s at 60 kt).
    tracks.history_keep = std::max(std::max(ic.history_length, 2) + 2, 30);
    tracks.history_dt = ic.history_dt;
    tracks_ = sorts::TrafficTracks(tracks);

    // Publishers first: the lockstep simulator waits for our answers from
    // the first decision picture on, so they must be connected before we
    // subscribe to /traffic.
    command_pub_ = nh_.advertise<sorts::AircraftCommand>("/aircraft_command", 10);
    decision_pub_ = nh_.advertise<sorts::PlannerDecision>("/planner_decision", 10);
    markers_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("/planner_tree_markers", 2);
    // The other planners' decisions, for decision_order: by_id (fixed at
    // start: dynamic_reconfigure does not change it). On a queue of their
    // own, read only while a decision waits for them: the spinner thread is
    // busy planning then. Subscribed before /traffic, so that the first
    // decision of the run finds the other planners connected.
    if (planner_kind_ == "sorts" && config_.decision_order == sorts::DecisionOrder::kById) {
      ros::SubscribeOptions announce;
      announce.initByFullCallbackType<sorts::PlannerDecision::ConstPtr>(
          "/planner_decision", 100, [this](const sorts::PlannerDecision::ConstPtr& m) { on_announcement(*m); });
      announce.callback_queue = &announce_queue_;
      announce.transport_hints = ros::TransportHints().tcpNoDelay();
      announce_sub_ = nh_.subscribe(announce);
      ROS_INFO("sorts_planner %d: decision order by id: waits up to %.0f ms for the decisions of lower ids within %.0f m",
               aircraft_id_, config_.decision_order_wait_ms, config_.decision_order_range);
    }

    // dynamic_reconfigure in ~config/planner: its parameters are
    // ~config/planner/c1, ..., the same rosparams as the file's keys.
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<sorts::PlannerNodeConfig>>(
        ros::NodeHandle(pnh_, "config/planner"));
    reconfigure_->setCallback(
        [this](sorts::PlannerNodeConfig& c, uint32_t) { on_reconfigure(c); });
    rebuild_planners();

    // Give the intent service (a torch model loading) time to come up before
    // the first picture, so runs do not start in fallback by accident.
    const double wait_s = pnh_.param("intent/wait_s", 30.0);
    if (wait_s > 0.0 && !ros::service::waitForService(ic.service, ros::Duration(wait_s))) {
      ROS_WARN("sorts_planner %d: intent service %s not up after %.0f s; deciding with uniform p_theta until it is",
               aircraft_id_, ic.service.c_str(), wait_s);
    }
    // Room for every picture between two decisions (10 at the defaults) while one is planned.
    traffic_sub_ = nh_.subscribe(pnh_.param<std::string>("traffic_topic", "/traffic"), 200, &PlannerNode::on_traffic, this,
                                 ros::TransportHints().tcpNoDelay());
    ROS_INFO("sorts_planner: aircraft %d, %s planner, runway %s entry %s, budget %d iterations / %.0f ms, "
             "intent service %s (deadline %.0f ms)",
             aircraft_id_, planner_kind_.c_str(), runway_name_.c_str(), entry_name_.c_str(), config_.max_iterations,
             config_.max_wall_ms, ic.service.c_str(), ic.call_deadline_ms);
  }

 private:
  // The ego's goal: an arrival to ~runway via ~entry (its arrival path), or
  // with ~task departure a departure from ~runway towards ~exit (its
  // departure path; ~entry is not read).
  void resolve_goal() {
    goal_runway_ = airport_.runway_index(runway_name_);
    departing_ = task_name_ == "departure";
    const int entry = airport_.entry_index(entry_name_);
    exit_direction_ = departing_ ? airport_.entry_index(exit_name_) : -1;
    traffic_runway_ = traffic_runway_name_.empty() ? goal_runway_ : airport_.runway_index(traffic_runway_name_);
    goal_error_.clear();
    if (task_name_ != "arrival" && task_name_ != "departure") {
      goal_error_ = "~task must be 'arrival' or 'departure', not '" + task_name_ + "'";
    } else if (goal_runway_ < 0) {
      goal_error_ = "unknown runway '" + runway_name_ + "' (~runway)";
    } else if (departing_) {
      const int path = exit_direction_ < 0 ? -1 : paths_.index(sorts::PathKind::kDeparture, goal_runway_,
                                                               exit_direction_);
      if (exit_direction_ < 0) {
        goal_error_ = "unknown exit direction '" + exit_name_ + "' (~exit) of a departure";
      } else if (traffic_runway_ < 0) {
        goal_error_ = "unknown runway '" + traffic_runway_name_ + "' (~traffic_runway)";
      } else if (path < 0) {
        goal_error_ = "no departure reference path from runway " + runway_name_ + " to " + exit_name_;
      } else {
        reference_->set_agent_path(aircraft_id_, path);
      }
    } else if (entry < 0) {
      goal_error_ = "unknown entry direction '" + entry_name_ + "' (~entry)";
    } else if (traffic_runway_ < 0) {
      goal_error_ = "unknown runway '" + traffic_runway_name_ + "' (~traffic_runway)";
    } else {
      const int path = paths_.index(sorts::PathKind::kArrival, goal_runway_, entry);
      if (path < 0) {
        goal_error_ = "no arrival reference path for entry " + entry_name_ + " to runway " + runway_name_;
      } else {
        reference_->set_agent_path(aircraft_id_, path);
      }
    }
    if (!goal_error_.empty()) ROS_ERROR("sorts_planner %d: %s; not planning", aircraft_id_, goal_error_.c_str());
  }

  void on_reconfigure(sorts::PlannerNodeConfig& c) {
    sorts::PlannerConfig next = config_;
    next.c1 = c.c1;
    next.c2 = c.c2;
    next.max_iterations = c.max_iterations;
    next.max_wall_ms = c.max_wall_ms;
    next.separation.horizontal = c.separation_horizontal_m;
    try {
      sorts::validate_config(next);
    } catch (const std::invalid_argument& e) {
      ROS_ERROR("sorts_planner %d: reconfigure refused (%s); keeping the last configuration", aircraft_id_,
                e.what());
      c.c1 = config_.c1;
      c.c2 = config_.c2;
      c.max_iterations = config_.max_iterations;
      c.max_wall_ms = config_.max_wall_ms;
      c.separation_horizontal_m = config_.separation.horizontal;
      return;
    }
    config_ = next;
    baseline_config_.separation.horizontal = next.separation.horizontal;
    // Callbacks run on the spinner thread, as does planning: rebuilding here
    // cannot race a search.
    if (mcts_ || baseline_) rebuild_planners();
  }

  void rebuild_planners() {
    mcts_ = std::make_unique<sorts::MctsPlanner>(config_, *library_, airport_, *value_, *reference_, *intent_);
    baseline_ = std::make_unique<sorts::BaselinePlanner>(baseline_config_, *library_, airport_, *reference_, *intent_);
  }

  void on_traffic(const sorts::Traffic::ConstPtr& msg) {
    const double t = msg->header.stamp.toSec();
    // Time did not go on: the simulator was reset, a new episode begins
    // (stamps strictly increase within an episode).
    if (last_picture_time_ >= 0.0 && t <= last_picture_time_) start_episode();
    last_picture_time_ = t;
    observed_.clear();
    for (const sorts::AircraftState& a : msg->aircraft) {
      if (finite_state(a)) observed_.push_back(observed(a));
      // Nobody announces a departure on our frequency here: an aircraft
      // whose first report this episode is on the runway, or low and
      // climbing over the field (its reports on the roll lost, as ADS-B
      // reports are), is taking off; a landing one flew in first. Its exit
      // stays unknown.
      if (seen_.insert(a.id).second && (a.on_runway || climbing_out(a))) departing_ids_.insert(a.id);
    }
    tracks_.observe(t, observed_);
    if (msg->decision) decide(*msg);
  }

  // Another planner's decision: its aircraft's move for that picture.
  void on_announcement(const sorts::PlannerDecision& m) {
    if (m.aircraft_id == aircraft_id_) return;
    announced_[m.aircraft_id] = Announcement{m.header.stamp, m.primitive_id};
  }

  // decision_order: by_id. Every autonomous aircraft with a lower id flying
  // within decision_order_range decides first: wait (wall time, at most
  // decision_order_wait_ms for all of them) for its decision on this
  // picture, and plan with its move as flown. One that does not answer in
  // time is flown straight on (as with decision_order: independent) and not
  // waited for again this episode (a planner that is always slower than the
  // wait would cost it at every decision); its move is still used when it
  // happens to be there in time.
  void take_announced_moves(const ros::Time& stamp) {
    announced_by_.clear();
    announce_wait_ms_ = 0.0;
    if (planner_kind_ != "sorts" || config_.decision_order != sorts::DecisionOrder::kById) return;
    const Eigen::Vector3d own = situation_.agents[static_cast<size_t>(situation_.ego_index())].pose.position;
    const ros::WallTime begin = ros::WallTime::now();
    const ros::WallTime until = begin + ros::WallDuration(config_.decision_order_wait_ms / 1000.0);
    announce_queue_.callAvailable();
    for (sorts::AgentInput& a : situation_.agents) {
      if (a.is_ego || !a.autonomous || a.id > aircraft_id_ || a.on_runway()) continue;
      if (std::find(coasted_.begin(), coasted_.end(), a.id) != coasted_.end()) continue;  // not in this picture
      if ((a.pose.position - own).head<2>().norm() > config_.decision_order_range) continue;
      auto have = [&] {
        const auto it = announced_.find(a.id);
        return it != announced_.end() && it->second.stamp == stamp;
      };
      while (!have() && silent_.count(a.id) == 0 && ros::ok() && ros::WallTime::now() < until) {
        announce_queue_.callAvailable(ros::WallDuration(0.002));
      }
      if (!have()) {
        if (silent_.insert(a.id).second) {
          ROS_WARN("sorts_planner %d: no decision from aircraft %d's planner for the picture at %.1f s within %.0f ms; "
                   "it counts as flying straight on, not waited for again this episode",
                   aircraft_id_, a.id, stamp.toSec(), config_.decision_order_wait_ms);
        }
        continue;
      }
      const int move = announced_[a.id].primitive;
      if (move < 0 || move >= library_->size()) {
        ROS_WARN_THROTTLE(10.0, "sorts_planner %d: aircraft %d announced primitive %d, not in the library; ignored",
                          aircraft_id_, a.id, move);
        continue;
      }
      a.announced_move = move;
      announced_by_.push_back(a.id);
    }
    announce_wait_ms_ = (ros::WallTime::now() - begin).toSec() * 1000.0;
  }

  // Low over the field and climbing: what a departure's first report looks
  // like when its reports on the runway were lost.
  bool climbing_out(const sorts::AircraftState& a) const {
    constexpr double kFieldRadius = 2000.0;  // [m] from the reference point: the runway and its ends
    constexpr double kLow = 150.0;           // [m] above the field: half pattern altitude
    constexpr double kClimb = 1.0;           // [m/s]
    const Eigen::Vector2d xy(a.position.x, a.position.y);
    return (xy - airport_.reference_point).norm() < kFieldRadius &&
           a.position.z - airport_.field_elevation < kLow && a.vertical_rate > kClimb;
  }

  // A new episode plans as a freshly started node would: no tree to reuse,
  // no cached intent answers, so that a re-run episode repeats exactly
  // whatever the planner did before it (the search's seed restarts with
  // every decision anyway).
  void start_episode() {
    intent_->clear_cache();
    intent_->reset_stats();  // intent_fallbacks counts this episode's decisions
    seen_.clear();
    departing_ids_.clear();
    // Decisions heard in the last episode (its stamps come round again; one
    // still queued from it could match only a picture of an aircraft whose
    // planner has not decided since, as each decision replaces the last).
    // Those of this one may wait in the queue already. Every planner is
    // waited for again.
    announced_.clear();
    silent_.clear();
    rebuild_planners();
    goal_unread_ = true;
  }

  // The episode manager sets ~runway and ~entry before each episode; a
  // cached read costs nothing when they have not changed.
  void refresh_goal() {
    std::string runway, entry, task = "arrival", exit;
    // The first decision of an episode reads the master: a cached value is
    // updated by a message that may not have arrived yet.
    const bool fresh = goal_unread_;
    goal_unread_ = false;
    auto read = [&](const char* key, std::string& value) {
      return fresh ? pnh_.getParam(key, value) : pnh_.getParamCached(key, value);
    };
    const bool have = read("runway", runway) && read("entry", entry);
    // ~task and ~exit are optional (an arrival without them).
    read("task", task);
    read("exit", exit);
    if (have && (runway != runway_name_ || entry != entry_name_ || task != task_name_ || exit != exit_name_)) {
      runway_name_ = runway;
      entry_name_ = entry;
      task_name_ = task;
      exit_name_ = exit;
      resolve_goal();
      if (departing_) {
        ROS_INFO("sorts_planner %d: goal now a departure from runway %s towards %s", aircraft_id_,
                 runway_name_.c_str(), exit_name_.c_str());
      } else {
        ROS_INFO("sorts_planner %d: goal now runway %s via entry %s", aircraft_id_, runway_name_.c_str(),
                 entry_name_.c_str());
      }
    }
  }

  void decide(const sorts::Traffic& msg) {
    refresh_goal();
    if (!goal_error_.empty()) {
      ROS_ERROR_THROTTLE(10.0, "sorts_planner %d: %s; not planning", aircraft_id_, goal_error_.c_str());
      return;
    }
    const double t = msg.header.stamp.toSec();
    situation_.time = t;
    // The picture's steady wind for the intent queries (a non-finite one is
    // refused: calm air instead); the cost map's slice of the runway in use.
    const Eigen::Vector2d wind(msg.wind.x, msg.wind.y);
    if (wind.allFinite()) {
      situation_.wind = wind;
    } else {
      ROS_WARN_THROTTLE(10.0, "sorts_planner %d: the picture's wind is not finite; planning in calm air",
                        aircraft_id_);
      situation_.wind = Eigen::Vector2d::Zero();
    }
    situation_.wind_sign = sorts::wind_sign_for_runway(airport_.runways[static_cast<size_t>(traffic_runway_)]);
    situation_.agents.clear();
    bool have_ego = false;
    for (const sorts::AircraftState& a : msg.aircraft) {
      const bool ego = a.id == aircraft_id_;
      if (ego && a.on_runway && departing_) {
        // The take-off roll: the simulator flies it until it is 50 ft up.
        if (!ego_rolling_) ROS_INFO("sorts_planner %d: aircraft %d is on its take-off roll; planning once airborne",
                                    aircraft_id_, aircraft_id_);
        ego_rolling_ = true;
        return;
      }
      if (ego && a.on_runway) {
        // Landed: the simulator rolls it out; nothing to decide until the next episode.
        if (!ego_landed_) ROS_INFO("sorts_planner %d: aircraft %d is on the runway (landed); not planning",
                                   aircraft_id_, aircraft_id_);
        ego_landed_ = true;
        return;
      }
      if (!finite_state(a) || !(a.airspeed > 0.0 || (a.on_runway && a.airspeed >= 0.0))) {
        if (ego) {
          ROS_ERROR_THROTTLE(5.0, "sorts_planner %d: own state is unusable (non-finite or zero airspeed); "
                                  "no command for this picture", aircraft_id_);
          return;
        }
        ROS_WARN_THROTTLE(10.0, "sorts_planner %d: ignoring aircraft %d: non-finite state or zero airspeed",
                          aircraft_id_, a.id);
        continue;
      }
      sorts::AgentInput in;
      in.id = a.id;
      in.pose.position = tracks_.position_at(observed(a), t);
      in.pose.heading = a.heading;
      in.airspeed = a.airspeed;
      in.vertical_rate = a.vertical_rate;
      in.is_ego = ego;
      in.autonomous = a.role == sorts::AircraftState::ROLE_AUTONOMOUS;
      in.goal_runway = ego ? goal_runway_ : traffic_runway_;
      if (ego ? departing_ : departing_ids_.count(a.id) > 0) {
        in.task = sorts::Task::kDeparture;
        in.exit_direction = ego ? exit_direction_ : -1;
      }
      if (a.on_runway) {
        const double since = tracks_.on_runway_since(a.id);
        in.landed_at = std::isnan(since) ? t : since;
      }
      in.history = tracks_.history(a.id, t, in.pose.position);
      have_ego = have_ego || ego;
      situation_.agents.push_back(std::move(in));
    }
    // Aircraft missing from this picture but seen lately (an ADS-B gap): predicted on.
    std::vector<int> present;
    for (const sorts::AircraftState& a : msg.aircraft) present.push_back(a.id);
    coasted_.clear();
    for (sorts::AgentInput& in : tracks_.coast(t, present, aircraft_id_, traffic_runway_)) {
      coasted_.push_back(in.id);
      if (departing_ids_.count(in.id) > 0) in.task = sorts::Task::kDeparture;
      situation_.agents.push_back(std::move(in));
    }
    if (!have_ego) {
      // Normal between episodes: say it once per absence, not per picture.
      if (!ego_absent_) ROS_INFO("sorts_planner %d: aircraft %d is not in the traffic picture; waiting for it",
                                 aircraft_id_, aircraft_id_);
      ego_absent_ = true;
      return;
    }
    if (ego_absent_) ROS_INFO("sorts_planner %d: aircraft %d is in the picture; planning", aircraft_id_, aircraft_id_);
    ego_absent_ = false;
    ego_landed_ = false;
    ego_rolling_ = false;
    take_announced_moves(msg.header.stamp);
    intent_->begin_decision();
    sorts::Decision d;
    try {
      d = planner_kind_ == "baseline" ? baseline_->plan(situation_) : mcts_->plan(situation_);
    } catch (const std::exception& e) {
      ROS_ERROR_THROTTLE(5.0, "sorts_planner %d: no decision for the picture at %.1f s: %s", aircraft_id_, t,
                         e.what());
      return;
    }
    if (intent_->decision_fell_back()) {
      ROS_WARN_THROTTLE(10.0, "sorts_planner %d: intent service fallback (p_theta uniform): %s [%ld decisions so far]",
                        aircraft_id_, intent_->stats().last_error.c_str(), intent_->stats().fallback_decisions);
    }
    sorts::AircraftCommand cmd;
    cmd.header.stamp = ros::Time::now();
    cmd.header.frame_id = "map";
    cmd.decision_stamp = msg.header.stamp;
    cmd.aircraft_id = aircraft_id_;
    cmd.mode = sorts::AircraftCommand::MODE_PRIMITIVE;
    cmd.primitive_id = d.primitive;
    command_pub_.publish(cmd);

    sorts::PlannerDecision tel;
    tel.header.stamp = msg.header.stamp;
    tel.header.frame_id = "map";
    tel.aircraft_id = aircraft_id_;
    tel.planner = planner_kind_;
    tel.primitive_id = d.primitive;
    tel.iterations = d.iterations;
    tel.nodes = d.nodes;
    tel.leaves_evaluated = d.leaves_evaluated;
    tel.intent_calls = d.intent_calls;
    tel.intent_fallbacks = static_cast<int32_t>(intent_->stats().fallback_decisions);
    tel.latency_ms = d.latency_ms;
    tel.wind.x = situation_.wind.x();
    tel.wind.y = situation_.wind.y();
    tel.traffic_runway = airport_.runways[static_cast<size_t>(traffic_runway_)].name;
    tel.cost_map_wind_sign = static_cast<int8_t>(situation_.wind_sign);
    tel.coasted = coasted_;
    tel.cornered = d.separation_unavoidable;
    tel.escape_partner = d.escape_partner;
    tel.announced_by = announced_by_;
    tel.announce_wait_ms = announce_wait_ms_;
    for (const sorts::ActionVisits& a : d.top) {
      tel.top_actions.push_back(a.primitive);
      tel.top_visits.push_back(a.visits);
    }
    decision_pub_.publish(tel);
    if (tree_markers_ && planner_kind_ == "sorts" && markers_pub_.getNumSubscribers() > 0) publish_tree(msg);
  }

  // The ego's explored futures: one line per ego move in the tree, coloured
  // from blue (one visit) to red (as many as the root).
  void publish_tree(const sorts::Traffic& msg) {
    const sorts::SearchTree& tree = mcts_->tree();
    visualization_msgs::MarkerArray arr;
    visualization_msgs::Marker m;
    m.header.frame_id = "map";
    m.header.stamp = msg.header.stamp;
    m.ns = "planner_" + std::to_string(aircraft_id_);
    m.id = 0;
    m.type = visualization_msgs::Marker::LINE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = 15.0;
    const double root_visits = std::max(1, tree.size() > 0 ? tree.node(0).visits : 1);
    int edges = 0;
    for (int i = 1; i < tree.size() && edges < max_marker_edges_; ++i) {
      const sorts::Node& n = tree.node(i);
      if (n.parent < 0 || tree.node(n.parent).mover != 0 || n.visits < 1) continue;
      const sorts::AgentNodeState& from = tree.states(n.parent)[0];
      sorts::Pose start;
      start.position = from.position;
      start.heading = from.heading;
      // The ego's first moves as the tree flew them (root_move).
      const Eigen::Matrix3Xd pts = (n.parent == 0 ? mcts_->root_moves() : *library_).place(n.action, start);
      const double w = std::log1p(n.visits) / std::log1p(root_visits);
      std_msgs::ColorRGBA c;
      c.r = static_cast<float>(w);
      c.g = 0.2f;
      c.b = static_cast<float>(1.0 - w);
      c.a = static_cast<float>(0.3 + 0.7 * w);
      for (int k = 0; k + 1 < pts.cols(); ++k) {
        for (int e = 0; e < 2; ++e) {
          geometry_msgs::Point p;
          p.x = pts(0, k + e);
          p.y = pts(1, k + e);
          p.z = pts(2, k + e);
          m.points.push_back(p);
          m.colors.push_back(c);
        }
      }
      ++edges;
    }
    if (m.points.empty()) m.action = visualization_msgs::Marker::DELETE;
    arr.markers.push_back(m);
    markers_pub_.publish(arr);
  }

  ros::NodeHandle nh_, pnh_;
  int aircraft_id_ = -1;
  std::string planner_kind_;
  sorts::Airport airport_;
  std::unique_ptr<sorts::PrimitiveLibrary> library_;
  sorts::CostMap cost_map_;
  sorts::ReferencePathSet paths_;
  std::unique_ptr<sorts::CostMapValueModel> value_;
  std::unique_ptr<sorts::PathReferenceModel> reference_;
  std::unique_ptr<sorts::ServiceIntentModel> intent_;
  sorts::PlannerConfig config_;
  sorts::BaselineConfig baseline_config_;
  std::unique_ptr<sorts::MctsPlanner> mcts_;
  std::unique_ptr<sorts::BaselinePlanner> baseline_;
  std::unique_ptr<dynamic_reconfigure::Server<sorts::PlannerNodeConfig>> reconfigure_;
  std::string runway_name_, entry_name_, traffic_runway_name_, goal_error_;
  std::string task_name_ = "arrival", exit_name_;
  int goal_runway_ = -1, traffic_runway_ = -1;
  bool departing_ = false;   // the ego's task (~task departure)
  int exit_direction_ = -1;  // its exit (~exit), an index into Airport::entry_directions
  bool ego_rolling_ = false;
  // Ids seen this episode, and those first seen on the runway (departures).
  std::unordered_set<int> seen_, departing_ids_;
  bool ego_absent_ = false;
  bool ego_landed_ = false;
  sorts::TrafficTracks tracks_;
  std::vector<sorts::ObservedAircraft> observed_;  // the last picture's, reused
  std::vector<int32_t> coasted_;  // ids predicted through a gap at the last decision
  double last_picture_time_ = -1.0;
  bool goal_unread_ = true;  // the next decision reads ~runway / ~entry / ~task / ~exit from the master
  bool tree_markers_ = false;
  int max_marker_edges_ = 3000;
  sorts::Situation situation_;
  ros::Publisher command_pub_, decision_pub_, markers_pub_;
  ros::Subscriber traffic_sub_;
  // decision_order: by_id (take_announced_moves).
  struct Announcement {
    ros::Time stamp;  // the picture decided on
    int primitive = -1;
  };
  ros::CallbackQueue announce_queue_;
  ros::Subscriber announce_sub_;
  std::map<int, Announcement> announced_;  // the latest decision heard from each other planner
  std::unordered_set<int> silent_;         // planners that missed a wait, not waited for again this episode
  std::vector<int32_t> announced_by_;      // whose moves the last decision planned with
  double announce_wait_ms_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "sorts_planner");
  ros::NodeHandle nh, pnh("~");
  try {
    PlannerNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("sorts_planner: %s", e.what());
    return 1;
  }
  return 0;
}
