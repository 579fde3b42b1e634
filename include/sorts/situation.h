// The traffic picture a planner decides on: every aircraft's state and
// recent track, which one is the ego, and the wind. Plain data, no ROS types;
// the roscpp node fills it from sorts/Traffic.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sorts/airport.h"
#include "sorts/pose.h"

namespace sorts {

// What an aircraft is doing: landing (arrival) or leaving (departure).
enum class Task : uint8_t { kArrival = 0, kDeparture = 1 };

struct AgentInput {
  int id = 0;
  Pose pose;                  // position [m] map frame (z MSL), heading [rad]
  double airspeed = 0.0;      // [m/s] along the flight path
  double vertical_rate = 0.0; // [m/s], used by constant-velocity predictions
  // Recent track at 1 Hz, oldest first; the last sample is at the decision
  // time (normally equal to pose.position). At least one sample; a shorter
  // track than the intent model reads is extended backwards at constant
  // velocity from the oldest sample.
  std::vector<Eigen::Vector3d> history;
  int goal_runway = 0;        // index into Airport::runways (departures: the runway it took off from)
  Task task = Task::kArrival;
  // Departures: the index into Airport::entry_directions it leaves towards,
  // -1 when not known (other traffic: nobody told us). Arrivals: always -1.
  int exit_direction = -1;
  bool is_ego = false;
  // Flown by a planner of this system (AircraftState ROLE_AUTONOMOUS): a
  // cornered SoRTS counts on it to fly the coordinated escape too
  // (sorts/cornered_escape.h).
  bool autonomous = false;
  // The primitive this aircraft's own planner chose for this very picture
  // and announced before we decide (PlannerConfig::decision_order): flown
  // from its pose now, not predicted. -1: not known (the default; every
  // aircraft but autonomous ones deciding before us). Never the ego's.
  int announced_move = -1;
  // Landed and rolling out (sorts/AircraftState on_runway): the sim time at
  // which it was first seen on the runway, NaN while it flies. Such an
  // aircraft is traffic that takes no commands: it is never a tree agent,
  // it rolls on along the runway, and it occupies the runway (and its
  // reciprocal) until landed_at + Airport::runway_use.occupancy. Its
  // airspeed may be 0.
  double landed_at = std::numeric_limits<double>::quiet_NaN();
  // A departure on its take-off roll is on the runway too (landed_at = when
  // first seen there), and is the same runway traffic until then.
  bool on_runway() const { return !std::isnan(landed_at); }
  bool departing() const { return task == Task::kDeparture; }
};

struct Situation {
  double time = 0.0;  // [s] decision time (sim time); the last history sample is at it
  std::vector<AgentInput> agents;
  Eigen::Vector2d wind = Eigen::Vector2d::Zero();  // air-mass velocity [m/s], for the intent model
  int wind_sign = +1;  // passed to ValueModel::value as is (the cost map's wind layer)

  // Index of the ego agent; throws std::invalid_argument when there is not exactly one.
  int ego_index() const;
};

// Where the agent was `seconds_ago` before the decision time, from its 1 Hz
// track (linear between samples); before the oldest sample it is extended
// backwards at the oldest observed velocity (or, with a single sample, at the
// state's heading, airspeed and vertical rate).
Eigen::Vector3d track_position(const AgentInput& agent, double seconds_ago);

// When runway `runway` (or its reciprocal) is free again: the latest
// landed_at + occupancy of the aircraft on its strip, -infinity when none is.
double runway_free_at(const Situation& situation, const Airport& airport, int runway);

// The goal code of an agent for the intent model (sorts/IntentNode goals):
// an arrival's goal runway (0 = "08", 1 = "26"); a departure with a known
// exit 2 + the index of the exit's name in N, NE, E, SE, S, SW, W, NW (by
// the entry direction's name, not its index; -1 when the name is none of
// them); a departure with an unknown exit -1 (the model's "unknown" slot).
int intent_goal_code(const Airport& airport, const AgentInput& agent);

// Throws std::invalid_argument with a message naming the agent and the
// problem: no agents, not exactly one ego, duplicate ids, non-finite numbers
// (position, heading, airspeed, history), non-positive airspeed of a flying
// aircraft, an empty history, an unknown goal runway, an ego on the runway
// (it has landed: there is nothing to plan), an exit direction outside
// [-1, number of entry directions), an arrival with an exit direction, a
// departing ego without one.
void validate_situation(const Situation& situation, const Airport& airport);

}  // namespace sorts
