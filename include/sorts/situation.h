// The traffic picture a planner decides on: every aircraft's state and
// recent track, which one is the ego, and the wind. Plain data, no ROS types;
// the roscpp node fills it from sorts/Traffic.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sorts/airport.h"
#include "sorts/pose.h"

namespace sorts {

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
  int goal_runway = 0;        // index into Airport::runways
  bool is_ego = false;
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

// Throws std::invalid_argument with a message naming the agent and the
// problem: no agents, not exactly one ego, duplicate ids, non-finite numbers
// (position, heading, airspeed, history), non-positive airspeed, an empty
// history, an unknown goal runway.
void validate_situation(const Situation& situation, const Airport& airport);

}  // namespace sorts
