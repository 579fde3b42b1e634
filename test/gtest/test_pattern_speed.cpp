// Pattern speed (sorts/pattern_speed.h): which moves are too fast near the
// field, and that the planner flies its own arrival there no faster, leaving
// speed free when only a fast move stays clear, for departures and for the
// other tree aircraft.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "planner_fixtures.h"
#include "sorts/mcts_planner.h"
#include "sorts/pattern_speed.h"
#include "standin_models.h"

namespace u = sorts::units;

namespace {

const sorts::Airport& A() { return fixtures::airport(); }
const sorts::PrimitiveLibrary& L() { return fixtures::library(); }

sorts::PatternSpeed limit_85kt() {
  sorts::PatternSpeed s;
  s.max_airspeed = u::knots(85.0);
  return s;
}

sorts::PatternSpeed off() {
  sorts::PatternSpeed s;
  s.max_airspeed = 0.0;
  return s;
}

// `from_midpoint` m south of the runway midpoint (the reference point), at pattern altitude.
Eigen::Vector3d south_of_field(double from_midpoint) {
  return {A().reference_point.x(), A().reference_point.y() - from_midpoint, A().pattern_altitude_msl()};
}

// The analytic stand-in evaluators, with each runway's approach as the reference.
struct Evaluators {
  sorts::standin::AnalyticIntentModel intent{L(), A()};
  sorts::standin::AnalyticValueModel value{A(), 0, 1};
  sorts::standin::PolylineReferenceModel reference;
  Evaluators() {
    for (int r = 0; r < 2; ++r) reference.set_runway_path(r, sorts::standin::approach_path(A(), r));
  }
};

int fast_primitives(double max_airspeed) {
  int n = 0;
  for (int a = 0; a < L().size(); ++a) n += L().spec(a).airspeed > max_airspeed;
  return n;
}

}  // namespace

TEST(PatternSpeed, OffByDefault) {
  EXPECT_FALSE(sorts::PatternSpeed{}.enabled());
  EXPECT_FALSE(sorts::PlannerConfig{}.pattern_speed.enabled());
}

TEST(PatternSpeed, NearTheFieldTheFastMovesAreMarked) {
  const sorts::PatternSpeed s = limit_85kt();
  std::vector<uint8_t> conflict(static_cast<size_t>(L().size()), 0);
  const int marked = sorts::prune_pattern_speed(A(), s, L(), south_of_field(1400.0), conflict.data());
  EXPECT_EQ(marked, fast_primitives(s.max_airspeed));
  EXPECT_EQ(marked, L().size() / 2);  // the 100 and 120 kt halves of the library
  for (int a = 0; a < L().size(); ++a) {
    EXPECT_EQ(conflict[static_cast<size_t>(a)], L().spec(a).airspeed > s.max_airspeed ? 1 : 0) << a;
  }
}

TEST(PatternSpeed, AwayFromTheFieldOrOffNothingIsMarked) {
  std::vector<uint8_t> conflict(static_cast<size_t>(L().size()), 0);
  EXPECT_FALSE(sorts::in_pattern_speed_zone(A(), limit_85kt(), south_of_field(3500.0)));
  EXPECT_EQ(sorts::prune_pattern_speed(A(), limit_85kt(), L(), south_of_field(3500.0), conflict.data()), 0);
  EXPECT_EQ(sorts::prune_pattern_speed(A(), off(), L(), south_of_field(1400.0), conflict.data()), 0);
  for (uint8_t c : conflict) EXPECT_EQ(c, 0);
}

TEST(PatternSpeed, OnlyFastMovesStayingClearLeavesSpeedFree) {
  // Every move at 60 and 80 kt already pruned (say, for separation): the
  // fast ones are all that is left, and stay.
  const sorts::PatternSpeed s = limit_85kt();
  std::vector<uint8_t> conflict(static_cast<size_t>(L().size()), 0);
  for (int a = 0; a < L().size(); ++a) conflict[static_cast<size_t>(a)] = L().spec(a).airspeed <= s.max_airspeed;
  EXPECT_EQ(sorts::prune_pattern_speed(A(), s, L(), south_of_field(1400.0), conflict.data()), 0);
  for (int a = 0; a < L().size(); ++a) {
    EXPECT_EQ(conflict[static_cast<size_t>(a)], L().spec(a).airspeed <= s.max_airspeed ? 1 : 0) << a;
  }
  // One slow move left clear is enough for the limit to hold.
  conflict[0] = 0;
  EXPECT_EQ(sorts::prune_pattern_speed(A(), s, L(), south_of_field(1400.0), conflict.data()),
            fast_primitives(s.max_airspeed));
}

TEST(PatternSpeed, ThePlannerFliesAnArrivalOnDownwindAtPatternSpeed) {
  // On runway 08's downwind at 100 kt, alone: with the limit every root move
  // faster than 85 kt is pruned and the decision is one of the others; the
  // same search without it keeps the fast moves open.
  Evaluators m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  c.pattern_speed = limit_85kt();
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, south_of_field(1400.0), u::kPi, u::knots(100), 0, true));
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision d = planner.plan(s);
  EXPECT_LE(L().spec(d.primitive).airspeed, c.pattern_speed.max_airspeed);
  EXPECT_EQ(d.root_pruned, fast_primitives(c.pattern_speed.max_airspeed));
  for (int a = 0; a < L().size(); ++a) {
    if (L().spec(a).airspeed > c.pattern_speed.max_airspeed) {
      EXPECT_EQ(planner.tree().edges(0)[a].n, 0) << a;
    }
  }
  c.pattern_speed = off();
  sorts::MctsPlanner free(c, L(), A(), m.value, m.reference, m.intent);
  EXPECT_EQ(free.plan(s).root_pruned, 0);
  // Farther out the limit does not apply.
  c.pattern_speed = limit_85kt();
  sorts::MctsPlanner limited(c, L(), A(), m.value, m.reference, m.intent);
  s.agents[0] = fixtures::straight_agent(1, south_of_field(5000.0), u::kPi, u::knots(100), 0, true);
  EXPECT_EQ(limited.plan(s).root_pruned, 0);
}

TEST(PatternSpeed, ADepartureIsNotLimited) {
  Evaluators m;
  sorts::PlannerConfig c;
  c.max_iterations = 100;
  c.pattern_speed = limit_85kt();
  // Climbing out of runway 26 over the field towards the south.
  sorts::AgentInput dep;
  dep.id = 1;
  dep.is_ego = true;
  dep.task = sorts::Task::kDeparture;
  dep.goal_runway = A().runway_index("26");
  dep.exit_direction = A().entry_index("S");
  dep.pose.heading = A().runways[static_cast<size_t>(dep.goal_runway)].landing_heading;
  dep.airspeed = u::knots(80);
  dep.vertical_rate = u::fpm(500);
  dep.pose.position = Eigen::Vector3d(-300.0, 0.0, A().field_elevation + 100.0);
  const Eigen::Vector3d v(dep.airspeed * std::cos(dep.pose.heading), dep.airspeed * std::sin(dep.pose.heading),
                          dep.vertical_rate);
  for (int k = 10; k >= 0; --k) dep.history.push_back(dep.pose.position - k * v);
  ASSERT_TRUE(sorts::in_pattern_speed_zone(A(), c.pattern_speed, dep.pose.position));
  sorts::Situation s;
  s.agents.push_back(dep);
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  EXPECT_EQ(planner.plan(s).root_pruned, 0);
}

TEST(PatternSpeed, OtherTreeAircraftAreNotHeldToIt) {
  // The ego 6 km out, another arrival on downwind at 100 kt: the ego's moves
  // are all open, and so are the other's fast ones where it moves in the tree.
  Evaluators m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  c.pattern_speed = limit_85kt();
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, south_of_field(6000.0), u::kPi / 2, u::knots(100), 0, true));
  s.agents.push_back(fixtures::straight_agent(2, south_of_field(1400.0), u::kPi, u::knots(100), 0, false));
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  EXPECT_EQ(planner.plan(s).root_pruned, 0);
  const sorts::SearchTree& t = planner.tree();
  int other_nodes = 0, open_fast_edges = 0;
  for (int i = 0; i < t.size(); ++i) {
    if (t.node(i).mover != 1 || t.node(i).first_edge < 0) continue;
    ++other_nodes;
    for (int a = 0; a < L().size(); ++a) {
      open_fast_edges += L().spec(a).airspeed > c.pattern_speed.max_airspeed && !t.edges(i)[a].pruned;
    }
  }
  ASSERT_GT(other_nodes, 0);
  EXPECT_GT(open_fast_edges, 0);
}

TEST(PatternSpeed, TheKeptLimitIsTheOwnSpeedWhenFasterAndOtherwiseUnchanged) {
  sorts::PatternSpeed s;
  EXPECT_FALSE(sorts::kept_speed_limit(s, u::knots(120)).enabled());  // off stays off
  s.max_airspeed = u::knots(85);
  EXPECT_DOUBLE_EQ(sorts::kept_speed_limit(s, u::knots(60)).max_airspeed, u::knots(85));
  EXPECT_DOUBLE_EQ(sorts::kept_speed_limit(s, u::knots(100)).max_airspeed, u::knots(100) + sorts::kKeptSpeedTolerance);
  EXPECT_DOUBLE_EQ(sorts::kept_speed_limit(s, u::knots(100)).radius, s.radius);
}

TEST(PatternSpeed, TrafficThreateningTheEgoLetsItKeepItsSpeedButNotSpeedUp) {
  // The same downwind at 100 kt, with another aircraft 3 km ahead head-on
  // (closest approach 0 m in 32 s, no move losing separation within its
  // 20 s): the ego need not slow down into the conflict, so the moves up to
  // its own 100 kt stay open, but the faster ones are still pruned; with the
  // other ahead going the same way (closing only in 5 min), the limit is back.
  Evaluators m;
  sorts::PlannerConfig c;
  c.max_iterations = 200;
  c.pattern_speed = limit_85kt();
  const Eigen::Vector3d at = south_of_field(1400.0);
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, at, u::kPi, u::knots(100), 0, true));
  s.agents.push_back(fixtures::straight_agent(2, at - Eigen::Vector3d(3000.0, 0.0, 0.0), 0.0, u::knots(80), 0, false));
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const int faster_than_100kt = fast_primitives(u::knots(100) + sorts::kKeptSpeedTolerance);
  ASSERT_GT(faster_than_100kt, 0);
  ASSERT_LT(faster_than_100kt, fast_primitives(c.pattern_speed.max_airspeed));
  EXPECT_EQ(planner.plan(s).root_pruned, faster_than_100kt);
  // Threatened while at 80 kt, below the limit: the limit itself holds.
  s.agents[0].airspeed = u::knots(80);
  EXPECT_EQ(planner.plan(s).root_pruned, fast_primitives(c.pattern_speed.max_airspeed));
  s.agents[0].airspeed = u::knots(100);
  s.agents[1] = fixtures::straight_agent(2, at - Eigen::Vector3d(3000.0, 0.0, 0.0), u::kPi, u::knots(80), 0, false);
  EXPECT_EQ(planner.plan(s).root_pruned, fast_primitives(c.pattern_speed.max_airspeed));  // ahead, the same way: 5 min to close
}
