#include "sorts/landing_sequence.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sorts/tcpa.h"

namespace sorts {
namespace {
constexpr double kTieMetres = 1.0;     // nearer by less than this: the lower id goes first
constexpr double kSlowestSpeed = 20.0; // [m/s] floor of the ground speed used for expected_at
}  // namespace

bool LandingSequence::ahead(int i, int j) const {
  const double a = to_go[static_cast<size_t>(i)], b = to_go[static_cast<size_t>(j)];
  if (std::isnan(a) || std::isnan(b) || strip[static_cast<size_t>(i)] != strip[static_cast<size_t>(j)]) return false;
  if (std::abs(a - b) > kTieMetres) return a < b;
  return ids[static_cast<size_t>(i)] < ids[static_cast<size_t>(j)];
}

LandingSequence landing_sequence(const Situation& s, const Airport& airport, const std::vector<ReferencePath>& circuits) {
  if (circuits.size() != airport.runways.size()) {
    throw std::invalid_argument("landing_sequence: need one pattern circuit per runway");
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LandingSequence q;
  for (const AgentInput& a : s.agents) {
    int strip = a.goal_runway;
    for (int r = 0; r < a.goal_runway; ++r) {
      if (airport.same_strip(r, a.goal_runway)) {
        strip = r;
        break;
      }
    }
    q.strip.push_back(strip);
    q.ids.push_back(a.id);
    // Aircraft on the runway have landed (or are rolling for take-off), and
    // departures land nowhere: none of them is in the sequence.
    if (a.on_runway() || a.departing()) {
      q.to_go.push_back(nan);
      q.expected_at.push_back(nan);
      continue;
    }
    const ReferencePath& circuit = circuits[static_cast<size_t>(a.goal_runway)];
    const PathProjection p = closest_point(circuit, a.pose.position);
    const double to_go = circuit.length() - p.arc_length + p.distance;
    q.to_go.push_back(to_go);
    q.expected_at.push_back(s.time + to_go / std::max(horizontal_velocity(a).norm(), kSlowestSpeed));
  }
  return q;
}

}  // namespace sorts
