// Closest approach and the rule that picks the tree's second aircraft.
#include <gtest/gtest.h>

#include "planner_fixtures.h"
#include "sorts/tcpa.h"

namespace u = sorts::units;

TEST(Tcpa, HeadOnAndDiverging) {
  // Head-on, 10 km apart, closing at 100 m/s: closest approach at 100 s, 200 m aside.
  const auto ca = sorts::closest_approach({0, 0}, {50, 0}, {10000, 200}, {-50, 0});
  EXPECT_NEAR(ca.tcpa, 100.0, 1e-9);
  EXPECT_NEAR(ca.dcpa, 200.0, 1e-9);
  // Diverging: the closest approach is now.
  const auto away = sorts::closest_approach({0, 0}, {-50, 0}, {1000, 0}, {50, 0});
  EXPECT_EQ(away.tcpa, 0.0);
  EXPECT_NEAR(away.dcpa, 1000.0, 1e-9);
  // Same velocity: distance constant.
  EXPECT_EQ(sorts::closest_approach({0, 0}, {50, 0}, {0, 800}, {50, 0}).tcpa, 0.0);
}

TEST(Tcpa, PicksTheThreatWithTheEarliestClosestApproach) {
  sorts::Situation s;
  const double v = 50.0;
  s.agents.push_back(fixtures::straight_agent(1, {0, 0, 700}, 0.0, v, 0, true));
  // Converging head-on, closest approach in 60 s.
  s.agents.push_back(fixtures::straight_agent(2, {6000, 60, 700}, u::kPi, v, 0, false));
  // Converging head-on, closest approach in 30 s: the one to pick.
  s.agents.push_back(fixtures::straight_agent(3, {3000, -100, 700}, u::kPi, v, 0, false));
  // Closer now but flying away (closest approach is now, 2.5 km off): no threat.
  s.agents.push_back(fixtures::straight_agent(4, {-2500, 0, 700}, u::kPi, v, 0, false));
  EXPECT_EQ(sorts::closest_by_tcpa(s, 1000.0), 2);
  // No threat within 50 m: the smallest miss distance (60 m) wins.
  EXPECT_EQ(sorts::closest_by_tcpa(s, 50.0), 1);
  s.agents.resize(1);
  EXPECT_EQ(sorts::closest_by_tcpa(s, 1000.0), -1);
}

TEST(Tcpa, TheEgoIsThreatenedOnlyByAClosestApproachInsideTheHorizon) {
  sorts::Situation s;
  const double v = 50.0;
  s.agents.push_back(fixtures::straight_agent(1, {0, 0, 700}, 0.0, v, 0, true));
  // Head-on 6 km out, 300 m aside: closest approach in 60 s, 300 m.
  s.agents.push_back(fixtures::straight_agent(2, {6000, 300, 700}, u::kPi, v, 0, false));
  EXPECT_TRUE(sorts::ego_threatened(s, 1000.0, 120.0));
  EXPECT_FALSE(sorts::ego_threatened(s, 1000.0, 59.0));   // beyond the horizon
  EXPECT_FALSE(sorts::ego_threatened(s, 250.0, 120.0));   // passes wider than the threat distance
  // An aircraft on the runway under the ego's nose threatens nobody in the air.
  s.agents[1] = fixtures::straight_agent(2, {200, 0, 380}, u::kPi, 0.0, 0, false);
  s.agents[1].landed_at = 0.0;
  EXPECT_FALSE(sorts::ego_threatened(s, 1000.0, 120.0));
  s.agents.resize(1);
  EXPECT_FALSE(sorts::ego_threatened(s, 1000.0, 120.0));  // alone
}
