// The cornered escape: the move an aircraft flies when every move it has
// loses separation (MctsPlanner's Decision::separation_unavoidable).
//
// Straight on (the default). The escape keeps the largest distance to the
// others *flying straight on*. That is the best a pilot can do against
// traffic that holds its course, but two converging aircraft are usually
// cornered at the same decision, and each then passes behind the other's
// straight path, i.e. turns towards where the other is going, while the
// other does the same (test_cornered_escape.cpp has such a pair). All seven
// pairs that lost separation in the 600-episode table at b86ea7d were
// cornered at the same decision 1-4 s before (README, "Self-play results").
//
// Coordinated. Two autonomous aircraft that corner each other (every move of
// each loses separation with the other flying straight on) fly the pair of
// moves that keeps them furthest apart, and away from everyone else flying
// straight on: each planner works out the same pair from the same picture
// (pairs matched closest first, every number computed in the lower id's
// order), so each can count on the other's half, as TCAS's coordinated
// resolution advisories do. Against every other aircraft (pilots, replays,
// or autonomous ones it does not corner in turn) the escape stays the
// straight-on one. It assumes that every autonomous aircraft (AgentInput::
// autonomous) flies this rule: SoRTS with cornered_escape: coordinated.
// Off by default: at M = 3 the six pairs were coordinated and lost
// separation all the same, cornered too late for any pair of moves that
// the aircraft could fly in time (README).
//
// Distance is horizontal (the separation metric), at equal sample times.
// The coordinated escape counts from the first sample after the start (at
// the start every move is at the same place, so it separates none), and
// breaks ties between single escapes by the distance at the end; the
// straight-on rule, the default, is the one every table so far was flown
// with: from the start, the first best move (so when the pair is closest
// now, every move ties and primitive 0 is flown).
#pragma once

#include <vector>

#include "sorts/primitive_library.h"
#include "sorts/separation.h"
#include "sorts/situation.h"

namespace sorts {

enum class CorneredEscape {
  kStraightOn,   // keep away from everyone flying straight on (the default, as every table so far)
  kCoordinated,  // a pair that corners each other flies the best pair of moves (off: no better, README)
};

struct EscapeChoice {
  int primitive = -1;
  double closest = 0.0;  // closest horizontal distance to the given motions over the primitive [m]
};

// The move of `own` (every primitive from the aircraft's pose, place_all)
// that keeps the largest distance to the `given` motions (same time grid).
// from_start: over every sample, the first such move (the straight-on
// rule); else from the first sample after the start, ties to the larger
// distance at the primitive's end. With nothing given, primitive 0.
EscapeChoice widest_escape(const SuccessorTrajectories& own, const ObstacleSet& given, bool from_start);

struct JointEscape {
  int first = -1, second = -1;  // the moves of the pair's first and second aircraft
  double closest = 0.0;         // closest horizontal distance of the two, or of either to a given motion [m]
};

// The pair of moves, one from each fan, that keeps the two aircraft furthest
// apart and away from the `given` motions. Deterministic: the same inputs in
// the same order give the same pair, bit for bit.
JointEscape joint_escape(const SuccessorTrajectories& first, const SuccessorTrajectories& second,
                         const ObstacleSet& given);

// Does every move of situation agent i lose separation with agent j flying
// straight on (as `checker` judges it)?
bool cornered_by(const Situation& s, int i, int j, const PrimitiveLibrary& library, SeparationChecker& checker);

// Situation agent `ego`'s partner for a coordinated escape, or -1: among the
// flying autonomous aircraft (the ego counts as one), the pairs that corner
// each other, matched closest first (ties by ids).
int escape_partner(const Situation& s, int ego, const PrimitiveLibrary& library, SeparationChecker& checker);

// Situation agent `ego`'s move in the coordinated escape with `partner`:
// its half of joint_escape over the two fans, the lower id's first, away
// from every other aircraft flying straight on (the same numbers in both
// aircraft's planners).
int coordinated_escape(const Situation& s, int ego, int partner, const PrimitiveLibrary& library);

}  // namespace sorts
