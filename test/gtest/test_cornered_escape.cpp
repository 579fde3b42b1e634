// The cornered escape (sorts/cornered_escape.h). Two aircraft converging at
// 45 degrees corner each other. Each keeping away from the other flying
// straight on, both turn to pass behind the other's straight path, i.e.
// towards each other, and lose separation; flying the coordinated pair of
// moves, which each works out alike from its own picture, they keep it.
// (In self-play this did not help: README, "Self-play results".)
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "planner_fixtures.h"
#include "sorts/cornered_escape.h"
#include "sorts/trajectory.h"

namespace u = sorts::units;

namespace {

const sorts::PrimitiveLibrary& L() { return fixtures::library(); }

sorts::SeparationChecker& checker() {
  static sorts::SeparationChecker c(sorts::SeparationConfig{}, L());
  return c;
}

sorts::AgentInput aircraft(int id, double x, double y, double heading, bool autonomous, double airspeed = 50.0) {
  sorts::AgentInput a = fixtures::straight_agent(id, {x, y, 300.0}, heading, airspeed, 0, false);
  a.autonomous = autonomous;
  return a;
}

// A northbound; B from its right front, south-westbound: 850 m apart, and
// flying straight on they would pass 170 m apart.
const sorts::AgentInput kA = aircraft(1, 0.0, 0.0, u::kPi / 2, true);
const sorts::AgentInput kB = aircraft(2, 300.0, 800.0, -3 * u::kPi / 4, true);

// The picture as `ego`'s planner sees it: itself first and the ego.
sorts::Situation picture(const sorts::AgentInput& ego, std::vector<sorts::AgentInput> others) {
  sorts::Situation s;
  s.agents.push_back(ego);
  s.agents[0].is_ego = true;
  for (auto& o : others) {
    o.is_ego = false;
    s.agents.push_back(o);
  }
  return s;
}

// The single escape of `me` from `other` flying straight on: by the
// straight-on rule (from_start), or the coordinated mode's when it has no partner.
int straight_on_escape(const sorts::AgentInput& me, const sorts::AgentInput& other, bool from_start = true) {
  sorts::SuccessorTrajectories own;
  L().place_all(me.pose, own);
  sorts::ObstacleSet given;
  given.reset(L().samples());
  double* x = given.add_x();
  sorts::constant_velocity_samples(L(), other.pose.position, other.pose.heading, other.airspeed, 0.0, 0.0, x,
                                   given.last_y(), given.last_z());
  given.finish_last();
  return sorts::widest_escape(own, given, from_start).primitive;
}

// Closest horizontal distance of two primitives flown at once, samples 1..S-1.
double flown_apart(const sorts::AgentInput& a, int pa, const sorts::AgentInput& b, int pb) {
  double closest = 1e18;
  for (int k = 1; k < L().samples(); ++k) {
    const double t = L().sample_time(k);
    const Eigen::Vector3d d = sorts::primitive_pose_at(L(), pa, a.pose, t).position -
                              sorts::primitive_pose_at(L(), pb, b.pose, t).position;
    closest = std::min(closest, std::hypot(d.x(), d.y()));
  }
  return closest;
}

}  // namespace

TEST(CorneredEscape, StraightOnEscapesTurnIntoEachOtherAndLoseSeparation) {
  ASSERT_TRUE(sorts::cornered_by(picture(kA, {kB}), 0, 1, L(), checker()));
  ASSERT_TRUE(sorts::cornered_by(picture(kB, {kA}), 0, 1, L(), checker()));
  const int a = straight_on_escape(kA, kB), b = straight_on_escape(kB, kA);
  EXPECT_LT(L().spec(a).bank, 0.0);  // A turns right, behind B's straight path ...
  EXPECT_GT(L().spec(b).bank, 0.0);  // ... and B left, behind A's
  EXPECT_LT(flown_apart(kA, a, kB, b), 500.0);
}

TEST(CorneredEscape, BothPlannersWorkOutTheSamePairAndItKeepsSeparation) {
  const sorts::Situation seen_by_a = picture(kA, {kB}), seen_by_b = picture(kB, {kA});
  ASSERT_EQ(sorts::escape_partner(seen_by_a, 0, L(), checker()), 1);
  ASSERT_EQ(sorts::escape_partner(seen_by_b, 0, L(), checker()), 1);
  const int a = sorts::coordinated_escape(seen_by_a, 0, 1, L());
  const int b = sorts::coordinated_escape(seen_by_b, 0, 1, L());
  // Each one's half of the same pair: what A expects of B is what B flies.
  EXPECT_EQ(b, sorts::coordinated_escape(seen_by_a, 1, 0, L()));
  EXPECT_EQ(a, sorts::coordinated_escape(seen_by_b, 1, 0, L()));
  const double apart = flown_apart(kA, a, kB, b);
  EXPECT_GE(apart, 500.0);
  EXPECT_GT(apart, flown_apart(kA, straight_on_escape(kA, kB), kB, straight_on_escape(kB, kA)) + 150.0);
}

TEST(CorneredEscape, TheJointEscapeIsTheBestPairOfMoves) {
  sorts::SuccessorTrajectories fa, fb;
  L().place_all(kA.pose, fa);
  L().place_all(kB.pose, fb);
  // A third aircraft flying straight on, which the pair keeps away from too.
  const sorts::AgentInput c = aircraft(3, -900.0, 900.0, 0.0, false);
  sorts::ObstacleSet given;
  given.reset(L().samples());
  double* x = given.add_x();
  sorts::constant_velocity_samples(L(), c.pose.position, c.pose.heading, c.airspeed, 0.0, 0.0, x, given.last_y(),
                                   given.last_z());
  given.finish_last();
  const sorts::JointEscape j = sorts::joint_escape(fa, fb, given);
  ASSERT_GE(j.first, 0);
  ASSERT_GE(j.second, 0);
  // Brute force, without the search's bounds.
  auto pair_closest = [&](int a, int b) {
    double closest = 1e18;
    for (int k = 1; k < L().samples(); ++k) {
      closest = std::min({closest, std::hypot(fa.x(a, k) - fb.x(b, k), fa.y(a, k) - fb.y(b, k)),
                          std::hypot(fa.x(a, k) - given.x(0)[k], fa.y(a, k) - given.y(0)[k]),
                          std::hypot(fb.x(b, k) - given.x(0)[k], fb.y(b, k) - given.y(0)[k])});
    }
    return closest;
  };
  double best = -1.0;
  for (int a = 0; a < L().size(); ++a) {
    for (int b = 0; b < L().size(); ++b) best = std::max(best, pair_closest(a, b));
  }
  EXPECT_DOUBLE_EQ(j.closest, best);
  EXPECT_DOUBLE_EQ(pair_closest(j.first, j.second), best);
}

TEST(CorneredEscape, NoPartnerUnlessBothAreAutonomousAndCornerEachOther) {
  // A pilot (not autonomous) corners it just the same, but is not counted on.
  EXPECT_EQ(sorts::escape_partner(picture(kA, {aircraft(2, 300.0, 800.0, -3 * u::kPi / 4, false)}), 0, L(), checker()),
            -1);
  // Far apart: nobody is cornered.
  EXPECT_EQ(sorts::escape_partner(picture(kA, {aircraft(2, 3000.0, 8000.0, -3 * u::kPi / 4, true)}), 0, L(), checker()),
            -1);
  // Another autonomous pair, nearer to each other than A to B, is matched first
  // when B corners it: B's partner is then not A.
  const sorts::AgentInput near_b = aircraft(4, 300.0, 1150.0, -u::kPi / 2, true);  // 350 m north of B, southbound
  const sorts::Situation s = picture(kA, {kB, near_b});
  if (sorts::cornered_by(s, 1, 2, L(), checker()) && sorts::cornered_by(s, 2, 1, L(), checker())) {
    EXPECT_EQ(sorts::escape_partner(s, 0, L(), checker()), -1);
  } else {
    ADD_FAILURE() << "the test's B and its neighbour do not corner each other";
  }
}

TEST(CorneredEscape, AlreadyClosestNowTheStraightOnRuleTiesAndTheCoordinatedModesDoesNot) {
  // 300 m apart and diverging (back to back): the distance at the start is
  // the smallest for every move, so the straight-on rule, counting it, finds
  // them all equal and flies primitive 0; the coordinated mode's single
  // escape, from the next sample on, opens the gap fastest.
  const sorts::AgentInput a = aircraft(1, 0.0, 0.0, u::kPi, false), b = aircraft(2, 300.0, 0.0, 0.0, false);
  EXPECT_EQ(straight_on_escape(a, b, true), 0);
  const int ea = straight_on_escape(a, b, false), eb = straight_on_escape(b, a, false);
  EXPECT_NE(ea, 0);
  const int straight = fixtures::primitive_id(50.0, 0.0, 0.0);
  EXPECT_GE(flown_apart(a, ea, b, eb), flown_apart(a, straight, b, straight));
  const double end_apart = (sorts::primitive_pose_at(L(), ea, a.pose, L().duration()).position -
                            sorts::primitive_pose_at(L(), eb, b.pose, L().duration()).position).head<2>().norm();
  EXPECT_GT(end_apart, 300.0 + 2 * 20.0 * 50.0);  // faster than both flying on at 50 m/s
}

TEST(CorneredEscape, WithNothingToKeepAwayFromItIsTheFirstMove) {
  sorts::SuccessorTrajectories own;
  L().place_all(kA.pose, own);
  sorts::ObstacleSet none;
  none.reset(L().samples());
  EXPECT_EQ(sorts::widest_escape(own, none, true).primitive, 0);
  EXPECT_EQ(sorts::widest_escape(own, none, false).primitive, 0);
}
