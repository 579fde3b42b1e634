// Time and distance of closest approach between aircraft flying straight at
// constant velocity, and the rule that picks which aircraft the search tree
// expands (the paper's footnote: with more than two aircraft the tree holds
// the ego and the aircraft closest to it by time of closest approach).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "sorts/situation.h"

namespace sorts {

struct ClosestApproach {
  double tcpa = 0.0;  // [s] >= 0; 0 when the aircraft are already diverging
  double dcpa = 0.0;  // [m] horizontal distance at tcpa
};

// Horizontal closest approach of b relative to a (positions [m], velocities [m/s]).
ClosestApproach closest_approach(const Eigen::Vector2d& pa, const Eigen::Vector2d& va,
                                 const Eigen::Vector2d& pb, const Eigen::Vector2d& vb);

// Ground velocity of an agent at constant heading and airspeed (horizontal share).
Eigen::Vector2d horizontal_velocity(const AgentInput& agent);

// Index (into situation.agents) of the non-ego aircraft closest to the ego
// by time of closest approach, or -1 when the ego is alone. Aircraft whose
// closest approach comes within `threat_distance` are threats; the threat
// with the smallest TCPA wins (ties: smaller DCPA). When none is a threat,
// the aircraft with the smallest DCPA is taken, so a diverging aircraft far
// away never beats a converging one. Aircraft on the runway (landed, rolling
// out) are never picked: they take no decisions.
int closest_by_tcpa(const Situation& situation, double threat_distance);

// Whether the ego is threatened: some flying aircraft's closest approach to
// it (as closest_by_tcpa judges a threat) comes within `threat_distance`
// no later than `horizon_s` from now.
bool ego_threatened(const Situation& situation, double threat_distance, double horizon_s);

}  // namespace sorts
