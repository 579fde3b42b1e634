// Crossing the field (sorts/field_crossing.h): which steps cross it low, and
// that the planner's own arrival does not plan to, unless nothing else stays
// clear.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "planner_fixtures.h"
#include "sorts/field_crossing.h"
#include "sorts/mcts_planner.h"
#include "standin_models.h"

namespace u = sorts::units;

namespace {

const sorts::Airport& A() { return fixtures::airport(); }
const sorts::PrimitiveLibrary& L() { return fixtures::library(); }

sorts::FieldCrossing above_500ft() {
  sorts::FieldCrossing c;
  c.min_height = u::feet(500.0);
  return c;
}

const int k26 = 1;  // runway 26: threshold at x = 1470 m, landing towards -x

// Does the 1 s step from (x, y) to (x + dx, y + dy) at `height` above pattern altitude cross 26's field low?
bool low(double x, double y, double dx, double dy, double height) {
  const double z = A().pattern_altitude_msl() + height;
  return sorts::crosses_field_low(A(), k26, above_500ft(), x, y, z, x + dx, y + dy, z);
}

// Rows of `s` with a step that crosses the field low.
std::vector<int> crossing_rows(const sorts::SuccessorTrajectories& s) {
  std::vector<int> rows;
  for (int a = 0; a < static_cast<int>(s.x.rows()); ++a) {
    for (int k = 1; k < static_cast<int>(s.x.cols()); ++k) {
      if (sorts::crosses_field_low(A(), k26, above_500ft(), s.x(a, k - 1), s.y(a, k - 1), s.z(a, k - 1), s.x(a, k),
                                   s.y(a, k), s.z(a, k))) {
        rows.push_back(a);
        break;
      }
    }
  }
  return rows;
}

// At pattern altitude `south` m south of the runway midpoint, heading north at 80 kt.
sorts::AgentInput northbound(double south, bool ego = true) {
  return fixtures::straight_agent(1, {A().reference_point.x(), -south, A().pattern_altitude_msl()}, u::kPi / 2,
                                  u::knots(80), 0, ego);
}

}  // namespace

TEST(FieldCrossing, LowSteepStepsOverTheFieldCross) {
  EXPECT_TRUE(low(735.0, -20.0, 0.0, 40.0, 0.0));          // midfield, north, at pattern altitude
  EXPECT_TRUE(low(1470.0 + 400.0, 20.0, 10.0, -40.0, 100.0));  // before the 26 threshold, southbound, 100 m above
  EXPECT_TRUE(low(-400.0, -20.0, 20.0, 40.0, -200.0));     // past the far end (08's threshold), low
  EXPECT_FALSE(low(735.0, -20.0, 0.0, 40.0, 160.0));       // 525 ft above pattern altitude: high enough
  EXPECT_FALSE(low(1470.0 + 600.0, -20.0, 0.0, 40.0, 0.0));  // 600 m before the threshold: off the field
  EXPECT_FALSE(low(-600.0, -20.0, 0.0, 40.0, 0.0));        // 600 m past the far end
  EXPECT_FALSE(low(735.0, -5.0, -40.0, 10.0, 0.0));        // 14 deg to the axis: a drift, not a crossing
  EXPECT_FALSE(low(735.0, -100.0, 0.0, 40.0, 0.0));        // does not reach the centreline
  const double z = A().pattern_altitude_msl();
  EXPECT_FALSE(sorts::crosses_field_low(A(), k26, sorts::FieldCrossing{}, 735.0, -20.0, z, 735.0, 20.0, z));  // off
  EXPECT_THROW(sorts::crosses_field_low(A(), 7, above_500ft(), 0, 0, 0, 1, 1, 1), std::out_of_range);
}

TEST(FieldCrossing, PrunesTheMovesThatCrossLowAndOnlyThem) {
  const sorts::AgentInput a = northbound(300.0);
  sorts::SuccessorTrajectories s;
  L().place_all(a.pose, s);
  const std::vector<int> crossing = crossing_rows(s);
  ASSERT_GT(crossing.size(), 0u);                      // straight on crosses within 20 s
  ASSERT_LT(crossing.size(), static_cast<size_t>(L().size()));  // hard turns do not
  std::vector<uint8_t> conflict(static_cast<size_t>(L().size()), 0);
  EXPECT_EQ(sorts::prune_low_field_crossings(A(), k26, above_500ft(), s, conflict.data()),
            static_cast<int>(crossing.size()));
  std::vector<int> marked;
  for (int r = 0; r < L().size(); ++r) {
    if (conflict[static_cast<size_t>(r)]) marked.push_back(r);
  }
  EXPECT_EQ(marked, crossing);
  std::vector<uint8_t> none(static_cast<size_t>(L().size()), 0);
  EXPECT_EQ(sorts::prune_low_field_crossings(A(), k26, sorts::FieldCrossing{}, s, none.data()), 0);
}

TEST(FieldCrossing, WhenOnlyLowCrossingsStayClearTheyStayOpen) {
  const sorts::AgentInput a = northbound(300.0);
  sorts::SuccessorTrajectories s;
  L().place_all(a.pose, s);
  const std::vector<int> crossing = crossing_rows(s);
  std::vector<uint8_t> conflict(static_cast<size_t>(L().size()), 1);
  for (int r : crossing) conflict[static_cast<size_t>(r)] = 0;  // the rest pruned already (say, for separation)
  EXPECT_EQ(sorts::prune_low_field_crossings(A(), k26, above_500ft(), s, conflict.data()), 0);
  for (int r : crossing) EXPECT_EQ(conflict[static_cast<size_t>(r)], 0) << r;
  for (int r = 0; r < L().size(); ++r) EXPECT_LE(conflict[static_cast<size_t>(r)], 1) << r;  // nothing left half-marked
}

TEST(FieldCrossing, ThePlannerDoesNotSendItsArrivalLowAcrossTheField) {
  // Heading north at pattern altitude 300 m south of runway 26, alone: with
  // the rule its crossing moves are pruned at the root and the decision is
  // another; without it they are open.
  sorts::standin::AnalyticIntentModel intent{L(), A()};
  sorts::standin::AnalyticValueModel value{A(), 0, 1};
  sorts::standin::PolylineReferenceModel reference;
  for (int r = 0; r < 2; ++r) reference.set_runway_path(r, sorts::standin::approach_path(A(), r));
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  c.pattern_speed.max_airspeed = 0.0;  // only this rule prunes
  c.field_crossing = above_500ft();
  sorts::Situation s;
  sorts::AgentInput ego = northbound(300.0);
  ego.goal_runway = k26;
  s.agents.push_back(ego);
  sorts::SuccessorTrajectories succ;
  L().place_all(ego.pose, succ);
  const std::vector<int> crossing = crossing_rows(succ);
  sorts::MctsPlanner planner(c, L(), A(), value, reference, intent);
  const sorts::Decision d = planner.plan(s);
  EXPECT_EQ(d.root_pruned, static_cast<int>(crossing.size()));
  for (int r : crossing) EXPECT_NE(d.primitive, r);
  c.field_crossing = sorts::FieldCrossing{};
  sorts::MctsPlanner free(c, L(), A(), value, reference, intent);
  EXPECT_EQ(free.plan(s).root_pruned, 0);
  // Another aircraft's moves are its own business: as a non-ego tree aircraft it is not held to it.
  c.field_crossing = above_500ft();
  sorts::MctsPlanner limited(c, L(), A(), value, reference, intent);
  sorts::Situation two;
  two.agents.push_back(fixtures::straight_agent(2, {A().reference_point.x(), -7000.0, A().pattern_altitude_msl()},
                                                u::kPi / 2, u::knots(80), 0, true));
  sorts::AgentInput other = northbound(300.0, false);
  other.goal_runway = k26;
  two.agents.push_back(other);
  limited.plan(two);
  const sorts::SearchTree& t = limited.tree();
  int other_nodes = 0, open_crossings = 0;
  for (int i = 0; i < t.size(); ++i) {
    if (t.node(i).mover != 1 || t.node(i).first_edge < 0 || t.node(i).depth != 1) continue;
    ++other_nodes;
    for (int r : crossing) open_crossings += !t.edges(i)[r].pruned;
  }
  ASSERT_GT(other_nodes, 0);
  EXPECT_GT(open_crossings, 0);
}
