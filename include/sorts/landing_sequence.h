// Who lands first. Aircraft approaching one runway land in the order they
// are in the pattern (FAR 91.113(g): the aircraft on final, or nearer to
// landing, has the right of way, and the others may not cut in front of it;
// AIM 4-3-3: follow the aircraft ahead). Every planner computes the same
// order from the same traffic picture, so two aircraft never both expect the
// other to give way: without it a pair converging on one final went around
// together, again and again, until they timed out.
//
// How far an aircraft is from touchdown: along its runway's pattern circuit
// (sorts/pattern_circuit.h) from its closest point to the threshold, plus
// how far it is from the circuit. Aircraft on the runway have landed and are
// not in the sequence; nor are departures (AgentInput::departing), which are
// neither ahead of nor behind anyone.
#pragma once

#include <vector>

#include "sorts/airport.h"
#include "sorts/reference_path.h"
#include "sorts/situation.h"

namespace sorts {

struct LandingSequence {
  std::vector<double> to_go;        // per situation agent: [m] to touchdown; NaN on the runway or departing
  std::vector<double> expected_at;  // [s] sim time it would land flying on at its airspeed (horizontal share:
                                    // its ground speed in calm air); NaN on the runway or departing
  std::vector<int> strip;           // its goal runway's strip: the lowest runway index sharing it
  std::vector<int> ids;
  // Does agent i land before agent j (both in the sequence, same strip)?
  // The nearer to touchdown goes first; within a metre, the lower id.
  bool ahead(int i, int j) const;
};

// `circuits[r]` is runway r's pattern circuit (one per airport runway).
// Throws std::invalid_argument when there is not one circuit per runway.
LandingSequence landing_sequence(const Situation& situation, const Airport& airport,
                                 const std::vector<ReferencePath>& circuits);

}  // namespace sorts
