// The traffic-pattern circuit of a runway as a reference path: the closed
// rectangle pilots fly after a go-around or a missed landing, and the base
// and final every arrival ends with (AC 90-66C, AIM 4-3-3). It starts at the
// threshold: upwind along the runway, level over the touchdown zone, then climbing to within 300 ft of pattern
// altitude by the crosswind turn past the departure end; crosswind to the
// downwind offset at pattern altitude; downwind, descending from abeam the
// threshold; base; and a final on the stabilised-approach glide path
// (sorts/landing.h) back to the threshold, straight for the airport's base
// extension plus one turn radius. Its turns are arcs of kTurnRadius (about
// 25 deg of bank at 80 kt), as pilots fly them.
// Built from the airport's pattern geometry, not from data, so it exists for
// every runway and is exactly what the landing definition accepts. It is a
// closed path: its last point is its first, the threshold, so the in-step
// walk of p_r goes on from final over the runway (level over the touchdown
// zone) and up the upwind.
#pragma once

#include "sorts/airport.h"
#include "sorts/reference_path.h"

namespace sorts {

constexpr double kTurnRadius = 350.0;  // [m] of the circuit's turns

// Points every `spacing` metres (corners kept). The path's runway is `runway`,
// its direction -1, its kind kArrival. Throws std::out_of_range for a bad
// runway index, std::invalid_argument for a non-positive spacing.
ReferencePath pattern_circuit(const Airport& airport, int runway, double spacing = 50.0);

// Where the circuit's legs lie along it, for callers that treat the final
// apart (the reference model's kernel on final): the straight final it ends
// with [m] (base extension plus one turn radius, to the threshold), and the
// level touchdown zone it starts with [m] (past the threshold).
double circuit_final_length(const Airport& airport);
double circuit_touchdown_length(const Airport& airport, int runway);

}  // namespace sorts
