// SoRTS planner: first values, pruning in the tree, tree-agent selection,
// determinism, batching, bad input, and closed-loop flights with the
// analytic stand-in evaluators.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "planner_fixtures.h"
#include "sorts/departure.h"
#include "sorts/landing_sequence.h"
#include "sorts/mcts_planner.h"
#include "sorts/models.h"
#include "sorts/pattern_circuit.h"
#include "standin_models.h"
#include "sorts/trajectory.h"

namespace u = sorts::units;
using sorts::standin::Polyline;

namespace {

const sorts::Airport& A() { return fixtures::airport(); }
const sorts::PrimitiveLibrary& L() { return fixtures::library(); }

struct Models {
  sorts::standin::AnalyticIntentModel intent{L(), A()};
  sorts::standin::AnalyticValueModel value{A(), 0, 1};
  sorts::standin::PolylineReferenceModel reference;
  Models() {
    for (int r = 0; r < 2; ++r) reference.set_runway_path(r, sorts::standin::approach_path(A(), r));
  }
};

// Ego on the 45-degree entry to runway 08's downwind, 1.5 km before the entry leg starts.
sorts::AgentInput entry_ego(int id = 1) {
  const sorts::PatternLegs legs = A().pattern_legs(0);
  const Eigen::Vector2d dir = (legs.downwind_entry - legs.entry_start).normalized();
  const Eigen::Vector2d p = legs.entry_start - 1500.0 * dir;
  return fixtures::straight_agent(id, {p.x(), p.y(), A().pattern_altitude_msl()}, std::atan2(dir.y(), dir.x()),
                                  u::knots(80), 0, true);
}

sorts::Situation single(const sorts::AgentInput& ego) {
  sorts::Situation s;
  s.agents.push_back(ego);
  return s;
}

// On runway 08's extended centreline `out` m before the threshold, on the
// 3-degree glide path, heading down the runway at 80 kt (established over
// its `history` seconds when they cover 1/4 mile).
sorts::AgentInput on_final_08(int id, double out, bool ego, int history = 11) {
  return fixtures::straight_agent(id, {-out, 0.0, A().field_elevation + out * std::tan(u::deg(3.0))}, 0.0,
                                  u::knots(80), 0, ego, history);
}

double horizontal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return (a.head<2>() - b.head<2>()).norm();
}

// `ego` alone at t = 100 s with aircraft 2 rolling out on runway 08 since
// 95 s: the runway (and 26) is occupied until 95 s + the occupancy time.
sorts::Situation with_runway_occupied(const sorts::AgentInput& ego) {
  sorts::Situation s = single(ego);
  s.time = 100.0;
  sorts::AgentInput rolling = fixtures::straight_agent(2, {200, 0, A().field_elevation}, 0.0, 30.0, 0, false);
  rolling.landed_at = 95.0;
  s.agents.push_back(rolling);
  return s;
}

// The ego's first moves that end in a runway conflict; none may land, and
// the decision is not one of them.
std::vector<int> first_move_conflicts(const sorts::SearchTree& t, const sorts::Decision& d) {
  std::vector<int> conflicts;
  for (int a = 0; a < L().size(); ++a) {
    const int child = t.edges(0)[a].child;
    if (child < 0) continue;
    EXPECT_NE(t.node(child).reason, sorts::TerminalReason::kGoal) << "primitive " << a;
    if (t.node(child).reason == sorts::TerminalReason::kRunwayConflict) conflicts.push_back(a);
  }
  const int chosen = t.edges(0)[d.primitive].child;
  EXPECT_GE(chosen, 0);
  if (chosen >= 0) EXPECT_NE(t.node(chosen).reason, sorts::TerminalReason::kRunwayConflict);
  return conflicts;
}

}  // namespace

// Neutral evaluators: every state worth the same, every successor as near
// its reference; only p_theta tells the actions apart.
struct FlatValue : sorts::ValueModel {
  double value(const Eigen::Vector3d&, double, int) const override { return 0.5; }
};
struct FlatReference : sorts::ReferenceModel {
  void distribution(const sorts::AgentKey&, const sorts::Pose&, const sorts::SuccessorTrajectories&,
                    Eigen::Ref<Eigen::ArrayXd> out) const override {
    out.setOnes();
  }
};
// p_theta favouring the turns of one sign of bank (ten times the mass).
struct TurnIntent : sorts::IntentModel {
  explicit TurnIntent(double sign) : sign(sign) {}
  double sign;
  int history_length() const override { return 10; }
  void predict(const sorts::IntentBatch& batch, Eigen::Ref<sorts::PrimitiveRows> out) override {
    for (int a = 0; a < L().size(); ++a) {
      const double w = sign * L().spec(a).bank > 0.0 ? 10.0 : 1.0;
      for (int n = 0; n < batch.size(); ++n) out(n, a) = w;
    }
  }
};

// A decision follows p_theta when nothing else prefers one action: two
// intent answers that favour opposite turns give decisions turning opposite
// ways (a planner that ignored p_theta would decide alike both times).
TEST(MctsPlanner, TheIntentPriorSteersTheDecision) {
  FlatValue value;
  FlatReference reference;
  sorts::PlannerConfig c;
  c.max_iterations = 400;
  // Level, far from the field and the boundary: no terminal within the horizon.
  const sorts::Situation s = single(fixtures::straight_agent(1, {0.0, -5000.0, A().pattern_altitude_msl()}, 0.0,
                                                             u::knots(80), 0, true));
  double banks[2];
  for (int k = 0; k < 2; ++k) {
    TurnIntent intent(k == 0 ? 1.0 : -1.0);
    sorts::MctsPlanner planner(c, L(), A(), value, reference, intent);
    const sorts::Decision d = planner.plan(s);
    ASSERT_GE(d.primitive, 0);
    banks[k] = L().spec(d.primitive).bank;
    // The visits, too, go to the favoured turns.
    int favoured = 0, total = 0;
    for (int a = 0; a < L().size(); ++a) {
      const int n = planner.tree().edges(0)[a].n;
      total += n;
      if ((k == 0 ? 1.0 : -1.0) * L().spec(a).bank > 0.0) favoured += n;
    }
    EXPECT_GT(favoured, total / 2) << "p_theta favouring bank sign " << (k == 0 ? "+" : "-");
  }
  EXPECT_GT(banks[0], 0.0);
  EXPECT_LT(banks[1], 0.0);
}

TEST(MctsPlanner, ALeafsFirstValueIsItsValueModelValue) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 1;
  c.batch_size = 1;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Situation s = single(entry_ego());
  const sorts::Decision d = planner.plan(s);
  EXPECT_EQ(d.iterations, 1);
  EXPECT_EQ(d.nodes, 2);
  ASSERT_EQ(d.top.front().visits, 1);
  const sorts::SearchTree& t = planner.tree();
  const int a = d.primitive;
  const sorts::Edge& e = t.edges(0)[a];
  ASSERT_EQ(e.child, 1);
  const sorts::Pose end = L().end_pose(a, s.agents[0].pose);
  EXPECT_NEAR(e.q, m.value.value(end.position, end.heading, s.wind_sign), 1e-6);
  EXPECT_NEAR(e.r, e.p_r, 1e-9);  // R is the running mean of the edge's p_r
  EXPECT_EQ(t.node(1).visits, 1);  // N(s) = 1 for a new node
  EXPECT_EQ(t.node(0).visits, 2);
  // Before any visit Q = 0 and R = p_r, so the first pick maximises
  // c1 sqrt(N(s) = 1) / 1 * p_theta + c2 p_r.
  double best = 0.0;
  for (int i = 0; i < L().size(); ++i) {
    best = std::max(best, c.c1 * t.edges(0)[i].p_theta + c.c2 * t.edges(0)[i].p_r);
  }
  EXPECT_NEAR(c.c1 * e.p_theta + c.c2 * e.p_r, best, 1e-6);
}

TEST(MctsPlanner, PrunesExactlyTheBranchesThatLoseSeparation) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 200;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {0, 3000, 700}, 0.0, 40.0, 0, true));
  s.agents.push_back(fixtures::straight_agent(2, {900, 4200, 700}, -u::kPi / 2, 50.0, 0, false));
  const sorts::Decision d = planner.plan(s);
  const sorts::SearchTree& t = planner.tree();
  sorts::SeparationChecker checker(c.separation, L());
  sorts::SuccessorTrajectories succ;
  sorts::ObstacleSet obstacles;
  std::vector<uint8_t> expected(static_cast<size_t>(L().size()));
  const int S = L().samples();

  // Root (the ego moves): against the other aircraft flying straight on.
  L().place_all(s.agents[0].pose, succ);
  obstacles.reset(S);
  double* x = obstacles.add_x();
  sorts::constant_velocity_samples(L(), s.agents[1].pose.position, s.agents[1].pose.heading, 50.0, 0.0, 0.0, x,
                                   obstacles.last_y(), obstacles.last_z());
  obstacles.finish_last();
  const int n = checker.prune(s.agents[0].pose.position, succ, obstacles, expected.data());
  EXPECT_GT(n, 10);
  EXPECT_EQ(d.root_pruned, n);
  for (int a = 0; a < L().size(); ++a) EXPECT_EQ(t.edges(0)[a].pruned, expected[static_cast<size_t>(a)]) << a;
  EXPECT_NE(t.edges(0)[d.primitive].pruned, 1);

  // A child (the other aircraft moves): against the ego's committed primitive.
  const int ego_action = d.primitive;
  const int child = t.edges(0)[ego_action].child;
  ASSERT_GE(child, 0);
  ASSERT_EQ(t.node(child).mover, 1);
  obstacles.reset(S);
  x = obstacles.add_x();
  sorts::place_primitive(L(), ego_action, s.agents[0].pose, x, obstacles.last_y(), obstacles.last_z());
  obstacles.finish_last();
  L().place_all(s.agents[1].pose, succ);
  checker.prune(s.agents[1].pose.position, succ, obstacles, expected.data());
  for (int a = 0; a < L().size(); ++a) EXPECT_EQ(t.edges(child)[a].pruned, expected[static_cast<size_t>(a)]) << a;
  // Pruned branches are never entered.
  for (int a = 0; a < L().size(); ++a) {
    if (t.edges(0)[a].pruned) {
      EXPECT_EQ(t.edges(0)[a].n, 0);
      EXPECT_EQ(t.edges(0)[a].child, -1);
    }
  }
}

TEST(MctsPlanner, AnArrivalLowOverTheGroundIsNeverSentLower) {
  // 40 m over open country (below the 60 m floor), alone: every descending
  // first move is pruned, so the decision levels off or climbs; with the
  // clearance off the same tree may sink.
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  const sorts::AgentInput low = fixtures::straight_agent(1, {-5000.0, 4000.0, A().field_elevation + 40.0},
                                                         -u::kPi / 2, u::knots(80), 0, true);
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision d = planner.plan(single(low));
  for (int a = 0; a < L().size(); ++a) {
    EXPECT_EQ(planner.tree().edges(0)[a].pruned, L().spec(a).vertical_rate < 0.0 ? 1 : 0) << a;
  }
  EXPECT_GE(L().spec(d.primitive).vertical_rate, 0.0);
  c.terrain.height = 0.0;
  sorts::MctsPlanner unguarded(c, L(), A(), m.value, m.reference, m.intent);
  unguarded.plan(single(low));
  int descents_tried = 0;
  for (int a = 0; a < L().size(); ++a) {
    EXPECT_EQ(unguarded.tree().edges(0)[a].pruned, 0) << a;
    if (L().spec(a).vertical_rate < 0.0) descents_tried += unguarded.tree().edges(0)[a].n;
  }
  EXPECT_GT(descents_tried, 0);  // without it the search does send it lower
}

TEST(MctsPlanner, TreeHoldsTheEgoAndTheAircraftClosestByTcpa) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 50;
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(10, {-3000, 3000, 700}, 0.0, 50.0, 0, true));
  s.agents.push_back(fixtures::straight_agent(20, {5000, 3100, 700}, u::kPi, 50.0, 0, false));   // TCPA 80 s
  s.agents.push_back(fixtures::straight_agent(30, {1000, 2900, 900}, u::kPi, 50.0, 0, false));   // TCPA 40 s
  s.agents.push_back(fixtures::straight_agent(40, {-5000, 3000, 700}, u::kPi, 50.0, 0, false));  // diverging
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision d = planner.plan(s);
  EXPECT_EQ(d.tree_agent_ids, (std::vector<int>{10, 30}));
  c.tree_agents = sorts::TreeAgentsRule::kAll;
  sorts::MctsPlanner all(c, L(), A(), m.value, m.reference, m.intent);
  EXPECT_EQ(all.plan(s).tree_agent_ids, (std::vector<int>{10, 20, 30, 40}));
}

TEST(MctsPlanner, SameSeedSameDecision) {
  Models m1, m2;
  sorts::PlannerConfig c;
  c.max_iterations = 400;
  c.seed = 7;
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {-6000, 3000, 700}, 0.0, 50.0, 0, true));
  s.agents.push_back(fixtures::straight_agent(2, {6000, 3000, 700}, u::kPi, 50.0, 1, false));
  s.agents.push_back(fixtures::straight_agent(3, {0, -6000, 800}, u::kPi / 2, 45.0, 0, false));
  sorts::MctsPlanner p1(c, L(), A(), m1.value, m1.reference, m1.intent);
  sorts::MctsPlanner p2(c, L(), A(), m2.value, m2.reference, m2.intent);
  const sorts::Decision a = p1.plan(s), b = p2.plan(s), again = p1.plan(s);
  for (const sorts::Decision* d : {&b, &again}) {
    EXPECT_EQ(d->primitive, a.primitive);
    EXPECT_EQ(d->nodes, a.nodes);
    ASSERT_EQ(d->top.size(), a.top.size());
    for (size_t i = 0; i < a.top.size(); ++i) {
      EXPECT_EQ(d->top[i].primitive, a.top[i].primitive);
      EXPECT_EQ(d->top[i].visits, a.top[i].visits);
    }
  }
}

TEST(MctsPlanner, EvaluatesLeavesInBatches) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 640;
  c.batch_size = 32;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {-6000, 3000, 700}, 0.0, 50.0, 0, true));
  s.agents.push_back(fixtures::straight_agent(2, {6000, 3000, 700}, u::kPi, 50.0, 1, false));
  const sorts::Decision d = planner.plan(s);
  EXPECT_LE(d.iterations, 640);
  EXPECT_GT(d.iterations, 600);
  EXPECT_EQ(d.intent_calls, m.intent.calls());
  EXPECT_EQ(d.leaves_evaluated, m.intent.nodes_seen());
  // Far fewer calls than leaves: most calls carry a full batch.
  EXPECT_LT(d.intent_calls * 4, d.leaves_evaluated);
  EXPECT_GE(d.max_depth, 4);
  // Visits are conserved: the root's N(s) is 1 + the simulations through it.
  const sorts::SearchTree& t = planner.tree();
  int sum = 0;
  for (int a = 0; a < L().size(); ++a) {
    sum += t.edges(0)[a].n;
    EXPECT_EQ(t.edges(0)[a].virtual_loss, 0);
  }
  EXPECT_EQ(sum, d.iterations);
  EXPECT_EQ(t.node(0).visits, d.iterations + 1);
}

TEST(MctsPlanner, WallTimeBudgetStopsTheSearch) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 0;
  c.max_wall_ms = 30.0;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision d = planner.plan(single(entry_ego()));
  EXPECT_GT(d.iterations, 0);
  EXPECT_GE(d.primitive, 0);
}

TEST(MctsPlanner, LandsFromAnEstablishedFinal) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  c.goal_full_final = 0.0;  // the paper's flat terminal value: every landing is worth goal_value
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  // 600 m out on runway 08's centreline on the 3 deg glide path, established
  // over its 11 s of history (410 m): one primitive crosses the threshold.
  const sorts::Decision d = planner.plan(single(on_final_08(1, 600.0, true)));
  const sorts::SearchTree& t = planner.tree();
  const int child = t.edges(0)[d.primitive].child;
  ASSERT_GE(child, 0);
  EXPECT_EQ(t.node(child).reason, sorts::TerminalReason::kGoal);
  EXPECT_NEAR(d.top.front().q, c.goal_value, 1e-6);
  EXPECT_GT(t.states(child)[0].approach.established_since, 1000.0);
  EXPECT_LE(sorts::final_coordinates(A(), 0, t.states(child)[0].position, 0.0).along, 0.0);
}

// goal_full_final: a landing is worth goal_value only after an established
// final of that length, less the shorter the final (#14).
TEST(MctsPlanner, ALandingIsWorthItsEstablishedFinal) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  c.goal_full_final = 3000.0;
  c.goal_short_final_fraction = 0.5;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision d = planner.plan(single(on_final_08(1, 600.0, true)));
  const sorts::SearchTree& t = planner.tree();
  const int child = t.edges(0)[d.primitive].child;
  ASSERT_GE(child, 0);
  ASSERT_EQ(t.node(child).reason, sorts::TerminalReason::kGoal);
  const double run = t.states(child)[0].approach.established_since - A().landing.gate_along;
  const double shortest = A().landing.min_established;
  const double expected = c.goal_value * (0.5 + 0.5 * (run - shortest) / (3000.0 - shortest));
  EXPECT_NEAR(t.values(child)[0], expected, 1e-4);
  EXPECT_LT(t.values(child)[0], c.goal_value);        // a ~1 km final is not a full one
  EXPECT_GT(t.values(child)[0], 0.5 * c.goal_value);
  // Off (0): the paper's terminal value.
  sorts::PlannerConfig plain;
  plain.max_iterations = 300;
  plain.goal_full_final = 0.0;
  sorts::MctsPlanner p2(plain, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision d2 = p2.plan(single(on_final_08(1, 600.0, true)));
  EXPECT_NEAR(d2.top.front().q, plain.goal_value, 1e-6);
  sorts::PlannerConfig bad;
  bad.goal_short_final_fraction = 1.5;
  EXPECT_THROW(sorts::MctsPlanner(bad, L(), A(), m.value, m.reference, m.intent), std::invalid_argument);
}

// goal_established_fraction: a move that keeps the aircraft established on a
// final that can still land is worth that share of the landing it is on
// course for (above every cost-map value for a long final); one that leaves
// the funnel is worth its cost-map value only. Off (0), no move 2.5 km out
// is worth more than the cost map gives.
TEST(MctsPlanner, AMoveThatStaysEstablishedIsWorthItsLanding) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  c.goal_established_fraction = 0.6;
  c.pattern_speed.max_airspeed = 0.0;  // this feature alone (with it, 300 searches find a climb-away and re-join)
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision d = planner.plan(single(on_final_08(1, 2500.0, true)));
  const sorts::SearchTree& t = planner.tree();
  int established = 0, left = 0;
  for (int a = 0; a < L().size(); ++a) {
    const int child = t.edges(0)[a].child;
    if (child < 0 || t.node(child).kind == sorts::NodeKind::kTerminal) continue;
    const sorts::AgentNodeState& st = t.states(child)[0];
    const double cost_map = m.value.value(st.position, st.heading, 0);
    if (st.approach.established()) {
      ++established;
      // Established since ~2.9 km (its history), a full final: 0.6 of goal_value.
      EXPECT_NEAR(t.values(child)[0], std::max(cost_map, 0.6 * c.goal_value), 1e-5) << "primitive " << a;
    } else {
      ++left;
      EXPECT_NEAR(t.values(child)[0], cost_map, 1e-5) << "primitive " << a;
    }
  }
  EXPECT_GT(established, 0);
  EXPECT_GT(left, 0);
  const int chosen = t.edges(0)[d.primitive].child;
  ASSERT_GE(chosen, 0);
  EXPECT_TRUE(t.states(chosen)[0].approach.established()) << "the decision leaves the final";

  sorts::PlannerConfig off;
  off.max_iterations = 300;
  off.goal_established_fraction = 0.0;
  sorts::MctsPlanner p2(off, L(), A(), m.value, m.reference, m.intent);
  p2.plan(single(on_final_08(1, 2500.0, true)));
  for (int a = 0; a < L().size(); ++a) {
    const int child = p2.tree().edges(0)[a].child;
    if (child < 0 || p2.tree().node(child).kind == sorts::NodeKind::kTerminal) continue;
    EXPECT_LE(p2.tree().values(child)[0], 1.0f) << "primitive " << a;
  }
  sorts::PlannerConfig bad;
  bad.goal_established_fraction = 1.0;  // would make staying on final as good as landing
  EXPECT_THROW(sorts::MctsPlanner(bad, L(), A(), m.value, m.reference, m.intent), std::invalid_argument);
}

// An aircraft rolling out on runway 08 (landed 5 s ago) keeps it occupied
// for the airport's occupancy time: the ego 600 m out, whose first move
// would land, finds every landing in that time a runway conflict (worth
// collision_value) and lands in no first-ply move; with the runway clear
// the same search lands (LandsFromAnEstablishedFinal).
TEST(MctsPlanner, LandingOnAnOccupiedRunwayIsARunwayConflict) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Situation s = with_runway_occupied(on_final_08(1, 600.0, true));
  EXPECT_NEAR(sorts::runway_free_at(s, A(), 0), 95.0 + A().runway_use.occupancy, 1e-9);
  EXPECT_NEAR(sorts::runway_free_at(s, A(), 1), 95.0 + A().runway_use.occupancy, 1e-9);  // its reciprocal
  const sorts::Decision d = planner.plan(s);
  ASSERT_EQ(d.tree_agent_ids.size(), 1u);  // never a tree agent
  const sorts::SearchTree& t = planner.tree();
  const std::vector<int> conflicts = first_move_conflicts(t, d);
  EXPECT_FALSE(conflicts.empty());
  for (int a : conflicts) {
    const int child = t.edges(0)[a].child;
    EXPECT_EQ(t.values(child)[0], static_cast<float>(c.collision_value));
    EXPECT_LT(t.states(child)[0].landed_at, 95.0 + A().runway_use.occupancy);
  }
}

// runway_margin_s: the tree keeps the runway occupied that much longer than
// the occupancy time; landings in between become runway conflicts.
TEST(MctsPlanner, TheRunwayMarginKeepsTheRunwayOccupiedLongerInTheTree) {
  Models m;
  const sorts::Situation s = with_runway_occupied(on_final_08(1, 1800.0, true, 30));
  const double free_at = 95.0 + A().runway_use.occupancy, margin = 20.0;
  auto landings = [&](double runway_margin, int* early_landed, int* late_conflicts) {
    sorts::PlannerConfig c;
    c.max_iterations = 600;
    c.runway_margin_s = runway_margin;
    sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
    planner.plan(s);
    const sorts::SearchTree& t = planner.tree();
    *early_landed = *late_conflicts = 0;
    for (int i = 1; i < t.size(); ++i) {
      const sorts::AgentNodeState& st = t.states(i)[0];
      const bool in_margin = st.landed_at >= free_at && st.landed_at < free_at + margin;
      if (st.status == sorts::AgentStatus::kReachedGoal) {
        EXPECT_GE(st.landed_at, free_at + runway_margin);
        *early_landed += in_margin;
      }
      if (st.status == sorts::AgentStatus::kRunwayConflict) *late_conflicts += in_margin;
    }
  };
  int landed = 0, conflicts = 0;
  landings(0.0, &landed, &conflicts);
  EXPECT_GT(landed, 0);         // without a margin, landings soon after the runway is free count
  EXPECT_EQ(conflicts, 0);
  landings(margin, &landed, &conflicts);
  EXPECT_EQ(landed, 0);         // with it they are runway conflicts
  EXPECT_GT(conflicts, 0);
}

// The same occupied runway with an ego that cannot land by the definition
// (established over its one sample of history, 390 m out: short of 1/4 mile
// at the threshold) but would cross it low and descending: that is a runway
// conflict too (the flown track may still land, as the judge sees it), so
// the search climbs away instead.
TEST(MctsPlanner, DescendingLowOverAnOccupiedRunwayIsARunwayConflict) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  sorts::Situation s = with_runway_occupied(on_final_08(1, 390.0, true, 1));
  const sorts::Decision d = planner.plan(s);
  const std::vector<int> conflicts = first_move_conflicts(planner.tree(), d);
  EXPECT_FALSE(conflicts.empty());
  for (int a : conflicts) EXPECT_LE(L().spec(a).vertical_rate, A().landing.max_climb) << "primitive " << a;
  // With the runway clear nothing is a conflict, and nothing lands either.
  s.agents.pop_back();
  planner.plan(s);
  for (int a = 0; a < L().size(); ++a) {
    const int child = planner.tree().edges(0)[a].child;
    if (child >= 0) EXPECT_EQ(planner.tree().node(child).reason, sorts::TerminalReason::kNone) << "primitive " << a;
  }
}

// A tree aircraft that lands first occupies the runway for the ego behind
// it: on every path where it landed, an ego landing within the occupancy
// time after it is a runway conflict, and one after it is a landing.
TEST(MctsPlanner, ATreeAircraftThatLandedOccupiesTheRunway) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 600;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  sorts::Situation s;
  // Leader 600 m out, ego 2.4 km out (about 45 s behind at 80 kt): both established on 08's final.
  // (From 1.8 km the terrain floor leaves no path that loses height late enough to land after it.)
  s.agents.push_back(on_final_08(1, 2400.0, true, 30));
  s.agents.push_back(on_final_08(2, 600.0, false, 30));
  const sorts::Decision d = planner.plan(s);
  ASSERT_EQ(d.tree_agent_ids.size(), 2u);
  const sorts::SearchTree& t = planner.tree();
  int after = 0, conflicts = 0;
  for (int i = 1; i < t.size(); ++i) {
    const sorts::AgentNodeState* st = t.states(i);
    if (st[1].status != sorts::AgentStatus::kReachedGoal) continue;
    if (st[0].status == sorts::AgentStatus::kRunwayConflict) {
      ++conflicts;
      EXPECT_LT(st[0].landed_at, st[1].landed_at + A().runway_use.occupancy);
    } else if (st[0].status == sorts::AgentStatus::kReachedGoal) {
      ++after;
      EXPECT_GE(st[0].landed_at, st[1].landed_at + A().runway_use.occupancy);
    }
  }
  EXPECT_GT(conflicts, 0);  // flying on down the final lands too soon behind it
  EXPECT_GT(after, 0);      // a path that extends lands after it has cleared
}

// The landing sequence: the nearer to touchdown along the pattern circuit
// goes first (ties: the lower id), aircraft on the runway are out of it,
// and every planner computes the same order from the same picture.
TEST(LandingSequence, NearerToTouchdownGoesFirst) {
  std::vector<sorts::ReferencePath> circuits;
  for (int r = 0; r < 2; ++r) circuits.push_back(sorts::pattern_circuit(A(), r));
  const double gp = std::tan(u::deg(3.0));
  sorts::Situation s;
  s.time = 50.0;
  s.agents.push_back(fixtures::straight_agent(4, {-3000, 0, A().field_elevation + 3000 * gp}, 0.0, 40.0, 0, true));
  s.agents.push_back(fixtures::straight_agent(2, {-1500, 0, A().field_elevation + 1500 * gp}, 0.0, 40.0, 0, false));
  s.agents.push_back(fixtures::straight_agent(9, {-1500, 0, A().field_elevation + 1500 * gp}, 0.0, 40.0, 0, false));
  sorts::AgentInput rolling = fixtures::straight_agent(5, {300, 0, A().field_elevation}, 0.0, 30.0, 0, false);
  rolling.landed_at = 45.0;
  s.agents.push_back(rolling);
  const sorts::LandingSequence q = sorts::landing_sequence(s, A(), circuits);
  EXPECT_NEAR(q.to_go[1], 1500.0, 60.0);  // 30 m below the circuit's final (glide path + 30 m)
  EXPECT_NEAR(q.expected_at[1], 50.0 + q.to_go[1] / 40.0, 1e-9);
  EXPECT_TRUE(q.ahead(1, 0) && !q.ahead(0, 1));  // 1.5 km out before 3 km out
  EXPECT_TRUE(q.ahead(1, 2) && !q.ahead(2, 1));  // a tie: id 2 before id 9
  EXPECT_TRUE(std::isnan(q.to_go[3]));
  EXPECT_FALSE(q.ahead(3, 0) || q.ahead(0, 3));  // landed: out of the sequence
  // Runway 26 is the same strip as 08: one sequence for both.
  s.agents[2].goal_runway = 1;
  EXPECT_EQ(sorts::landing_sequence(s, A(), circuits).strip[2], 0);
  EXPECT_THROW(sorts::landing_sequence(s, A(), {}), std::invalid_argument);
}

// Two aircraft on one final, 900 m apart: the one behind keeps the runway
// free for the one ahead until it is expected to have landed and cleared it
// (every landing of the follower before that is a runway conflict), and the
// one ahead lands without waiting for the follower: the two planners agree.
TEST(MctsPlanner, TheAircraftBehindGivesWayToTheOneAhead) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 600;
  const sorts::AgentInput ahead = on_final_08(1, 700.0, false, 30), behind = on_final_08(2, 1600.0, false, 30);
  for (int ego : {0, 1}) {
    sorts::Situation s;
    s.time = 10.0;
    s.agents = {ahead, behind};
    s.agents[static_cast<size_t>(ego)].is_ego = true;
    sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
    planner.plan(s);
    const sorts::SearchTree& t = planner.tree();
    const double cleared = 10.0 + 700.0 / u::knots(80) + A().runway_use.occupancy;  // about 67 s
    int ego_landings = 0, ego_conflicts = 0;
    for (int i = 1; i < t.size(); ++i) {
      const sorts::AgentNodeState& st = t.states(i)[0];
      if (st.status == sorts::AgentStatus::kReachedGoal) ++ego_landings;
      if (st.status == sorts::AgentStatus::kRunwayConflict) ++ego_conflicts;
      if (ego == 1 && st.status == sorts::AgentStatus::kReachedGoal) EXPECT_GE(st.landed_at, cleared - 1.0);
      if (ego == 1 && st.status == sorts::AgentStatus::kRunwayConflict) EXPECT_LT(st.landed_at, cleared);
    }
    if (ego == 0) {
      EXPECT_GT(ego_landings, 0);  // the leader's first move lands, follower or not
      EXPECT_EQ(ego_conflicts, 0);
    } else {
      EXPECT_GT(ego_conflicts, 0);  // flying on down the final lands too early
    }
  }
}

// What the old goal box took for a landing (a sample within 200 m of the
// centreline, 30 deg of the heading, 1.5 km out) is a cut-in: no move of the
// first ply lands, whichever the planner tries.
TEST(MctsPlanner, ACutInIsNoLanding) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const Eigen::Vector3d start(-600.0, 150.0, A().field_elevation + 40.0);
  ASSERT_TRUE(A().in_goal(0, start, u::deg(-25.0)));
  planner.plan(single(fixtures::straight_agent(1, start, u::deg(-25.0), u::knots(80), 0, true)));
  const sorts::SearchTree& t = planner.tree();
  for (int a = 0; a < L().size(); ++a) {
    const int child = t.edges(0)[a].child;
    if (child >= 0) EXPECT_NE(t.node(child).reason, sorts::TerminalReason::kGoal) << "primitive " << a;
  }
}

TEST(MctsPlanner, BadInputGetsAClearError) {
  Models m;
  sorts::MctsPlanner planner(sorts::PlannerConfig{}, L(), A(), m.value, m.reference, m.intent);
  auto expect_error = [&](const sorts::Situation& s, const std::string& words) {
    try {
      planner.plan(s);
      ADD_FAILURE() << "no error for: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  sorts::Situation s = single(entry_ego());
  s.agents.push_back(fixtures::straight_agent(2, {0, 0, 700}, 0.0, 50.0, 0, false));
  sorts::Situation nan = s;
  nan.agents[1].pose.position.x() = std::numeric_limits<double>::quiet_NaN();
  expect_error(nan, "agent 1 (id 2) has a non-finite position");
  sorts::Situation nan_history = s;
  nan_history.agents[0].history[3].z() = std::numeric_limits<double>::infinity();
  expect_error(nan_history, "non-finite history sample 3");
  sorts::Situation no_history = s;
  no_history.agents[1].history.clear();
  expect_error(no_history, "has no history");
  sorts::Situation runway = s;
  runway.agents[1].goal_runway = 5;
  expect_error(runway, "unknown goal runway index 5");
  sorts::Situation no_ego = s;
  no_ego.agents[0].is_ego = false;
  expect_error(no_ego, "no agent is marked as ego");
  sorts::Situation empty;
  expect_error(empty, "no agents");
  sorts::Situation still = s;
  still.agents[0].airspeed = 0.0;
  expect_error(still, "positive airspeed");
  // The planner still works after refusing bad input.
  EXPECT_GE(planner.plan(s).primitive, 0);

  sorts::PlannerConfig bad;
  bad.batch_size = 0;
  EXPECT_THROW(sorts::MctsPlanner(bad, L(), A(), m.value, m.reference, m.intent), std::invalid_argument);
  bad = sorts::PlannerConfig{};
  bad.max_iterations = 0;
  EXPECT_THROW(sorts::MctsPlanner(bad, L(), A(), m.value, m.reference, m.intent), std::invalid_argument);
  bad = sorts::PlannerConfig{};
  bad.tree_agents = sorts::TreeAgentsRule::kAll;
  sorts::MctsPlanner all(bad, L(), A(), m.value, m.reference, m.intent);
  sorts::Situation crowd = single(entry_ego());
  for (int i = 0; i < sorts::kMaxTreeAgents; ++i) {
    crowd.agents.push_back(fixtures::straight_agent(100 + i, {-8000.0 + 2000 * i, -5000, 700}, 0.0, 50.0, 0, false));
  }
  EXPECT_THROW(all.plan(crowd), std::invalid_argument);
}

// Closed loop: plan, fly the chosen primitive for the decision interval (10 s), repeat.
TEST(MctsPlanner, ClosedLoopSingleAircraftFollowsItsReferenceToTheGoal) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  sorts::Situation s = single(entry_ego());
  // The reference: from where the aircraft starts, along the approach path.
  Polyline path = sorts::standin::approach_path(A(), 0);
  path.insert(path.begin(), s.agents[0].pose.position);
  m.reference.set_runway_path(0, path);
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  std::vector<Eigen::Vector3d> trace;
  std::vector<double> headings;
  sorts::ApproachProgress approach;
  bool landed = false;
  int decisions = 0;
  for (; decisions < 60 && !landed; ++decisions) {
    const sorts::Decision d = planner.plan(s);
    ASSERT_GE(d.primitive, 0);
    const size_t from = trace.size();
    fixtures::fly(s.agents[0], d.primitive, 10.0, &trace, &headings);
    s.time += 10.0;
    for (size_t k = from; k < trace.size() && !landed; ++k) {
      landed = sorts::advance_approach(A(), 0, approach, trace[k], headings[k], L().spec(d.primitive).vertical_rate);
    }
  }
  std::ostringstream flown;  // every 10 s: position, heading
  for (size_t k = 0; k < trace.size(); k += 10) flown << "  " << trace[k].transpose() << "  " << headings[k] << "\n";
  EXPECT_TRUE(landed) << "not landed on runway 08 after " << decisions << " decisions, at "
                      << s.agents[0].pose.position.transpose() << "; flew:\n" << flown.str();
  double worst = 0.0;
  for (const auto& p : trace) worst = std::max(worst, sorts::standin::closest_point(path, p, 0.0).distance);
  EXPECT_LT(worst, 1000.0) << "strayed from the reference path:\n" << flown.str();
}

TEST(MctsPlanner, ClosedLoopHeadOnAircraftKeepSeparation) {
  Models m;
  sorts::standin::AnalyticIntentModel intent(L(), A(), 11, 500.0, 0.0);  // no runway pull
  sorts::standin::ConstantValueModel value(0.5);
  sorts::standin::PolylineReferenceModel reference;
  reference.set_agent_path(1, {{-12000, 3000, 700}, {12000, 3000, 700}});
  reference.set_agent_path(2, {{12000, 3000, 700}, {-12000, 3000, 700}});
  sorts::PlannerConfig c;
  c.max_iterations = 400;
  sorts::MctsPlanner p1(c, L(), A(), value, reference, intent), p2(c, L(), A(), value, reference, intent);
  std::vector<sorts::AgentInput> ac = {
      fixtures::straight_agent(1, {-6000, 3000, 700}, 0.0, u::knots(100), 0, true),
      fixtures::straight_agent(2, {6000, 3000, 700}, u::kPi, u::knots(100), 0, false)};
  std::vector<Eigen::Vector3d> t1, t2;
  double min_d = horizontal_distance(ac[0].pose.position, ac[1].pose.position);
  for (int step = 0; step < 24; ++step) {
    sorts::Situation s;
    s.time = 10.0 * step;
    s.agents = ac;
    s.agents[0].is_ego = true;
    s.agents[1].is_ego = false;
    const sorts::Decision d1 = p1.plan(s);
    s.agents[0].is_ego = false;
    s.agents[1].is_ego = true;
    const sorts::Decision d2 = p2.plan(s);
    fixtures::fly(ac[0], d1.primitive, 10.0, &t1);
    fixtures::fly(ac[1], d2.primitive, 10.0, &t2);
  }
  for (size_t k = 0; k < t1.size(); ++k) min_d = std::min(min_d, horizontal_distance(t1[k], t2[k]));
  EXPECT_GT(min_d, 500.0);
  // They pass each other rather than turning back.
  EXPECT_GT(ac[0].pose.position.x(), ac[1].pose.position.x());
}

TEST(MctsPlanner, AircraftOutsideTheTreeConstrainThroughTheirPredictedMotion) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 50;
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {0, 3000, 700}, 0.0, 40.0, 0, true));
  // Parallel traffic 670 m off: closest approach now, the tree's second aircraft.
  s.agents.push_back(fixtures::straight_agent(2, {600, 2700, 700}, 0.0, 40.0, 0, false));
  // A crosser from the north with a later closest approach: outside the tree.
  s.agents.push_back(fixtures::straight_agent(3, {900, 4200, 700}, -u::kPi / 2, 50.0, 0, false));
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision d = planner.plan(s);
  ASSERT_EQ(d.tree_agent_ids, (std::vector<int>{1, 2}));
  // Expected root pruning: against both aircraft flying straight on.
  sorts::SeparationChecker checker(c.separation, L());
  sorts::SuccessorTrajectories succ;
  L().place_all(s.agents[0].pose, succ);
  sorts::ObstacleSet obstacles;
  obstacles.reset(L().samples());
  for (int i : {1, 2}) {
    const auto& a = s.agents[static_cast<size_t>(i)];
    double* x = obstacles.add_x();
    sorts::constant_velocity_samples(L(), a.pose.position, a.pose.heading, a.airspeed, 0.0, 0.0, x,
                                     obstacles.last_y(), obstacles.last_z());
    obstacles.finish_last();
  }
  std::vector<uint8_t> expected(static_cast<size_t>(L().size()));
  const int n = checker.prune(s.agents[0].pose.position, succ, obstacles, expected.data());
  EXPECT_EQ(d.root_pruned, n);
  for (int a = 0; a < L().size(); ++a) EXPECT_EQ(planner.tree().edges(0)[a].pruned, expected[static_cast<size_t>(a)]);
  // Without the crosser fewer branches go.
  sorts::Situation two = s;
  two.agents.pop_back();
  EXPECT_LT(planner.plan(two).root_pruned, n);
  // The most-likely-intent prediction asks the intent model for the crosser's moves.
  c.other_prediction = sorts::OtherAgentsPrediction::kMostLikelyIntent;
  sorts::MctsPlanner intent_planner(c, L(), A(), m.value, m.reference, m.intent);
  const long calls_before = m.intent.calls();
  const sorts::Decision di = intent_planner.plan(s);
  EXPECT_EQ(di.intent_calls, m.intent.calls() - calls_before);
  EXPECT_GE(di.intent_calls, 6 + 1);  // one per predicted step, then the search's
  EXPECT_GE(di.primitive, 0);
}

TEST(MctsPlanner, ReusesTheSubtreeWhenTheNextPictureMatches) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  c.reuse_tree = true;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {-6000, 3000, 700}, 0.0, 50.0, 0, true));
  s.agents.push_back(fixtures::straight_agent(2, {6000, 3000, 700}, u::kPi, 50.0, 1, false));
  const sorts::Decision first = planner.plan(s);
  EXPECT_FALSE(first.reused_tree);
  // Both fly a whole primitive: the ego its decision, the other its most
  // explored reply in the tree.
  const sorts::SearchTree& t = planner.tree();
  const int after_ego = t.edges(0)[first.primitive].child;
  ASSERT_GE(after_ego, 0);
  int reply = -1, most = -1;
  for (int a = 0; a < L().size(); ++a) {
    if (t.edges(after_ego)[a].n > most) {
      most = t.edges(after_ego)[a].n;
      reply = a;
    }
  }
  const int carried = t.node(t.edges(after_ego)[reply].child).visits;
  ASSERT_GT(carried, 1);
  sorts::Situation next = s;
  fixtures::fly(next.agents[0], first.primitive, 20.0, nullptr);
  fixtures::fly(next.agents[1], reply, 20.0, nullptr);
  next.time = 20.0;
  const sorts::Decision second = planner.plan(next);
  EXPECT_TRUE(second.reused_tree);
  EXPECT_EQ(planner.tree().node(0).visits, carried + second.iterations);
  EXPECT_GE(second.primitive, 0);
  for (int i = 0; i < planner.tree().size(); ++i) EXPECT_GE(planner.tree().states(i)[0].steps, 0);
  // A picture 10 s on (half a primitive) matches nothing: a fresh tree.
  sorts::Situation half = next;
  half.time = 30.0;
  EXPECT_FALSE(planner.plan(half).reused_tree);
  // Reuse off: always fresh.
  c.reuse_tree = false;
  sorts::MctsPlanner fresh(c, L(), A(), m.value, m.reference, m.intent);
  fresh.plan(s);
  EXPECT_FALSE(fresh.plan(next).reused_tree);
}

TEST(MctsPlanner, AReusedRootKeepsTheApproachFlownSoFar) {
  // Established on final 08 for 30 s, 2.6 km out: after one primitive flown
  // (one that keeps it established) the reused root must still know it (a
  // reset approach could not land for 1/4 mile).
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 200;
  c.reuse_tree = true;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  sorts::Situation s = single(on_final_08(1, 2600.0, true, 30));
  const sorts::Decision first = planner.plan(s);
  ASSERT_TRUE(planner.tree().states(0)[0].approach.established());
  sorts::Situation next = s;
  fixtures::fly(next.agents[0], first.primitive, 20.0, nullptr);
  next.time = 20.0;
  const sorts::Decision second = planner.plan(next);
  ASSERT_TRUE(second.reused_tree);
  const sorts::ApproachProgress& root = planner.tree().states(0)[0].approach;
  sorts::MctsPlanner fresh(c, L(), A(), m.value, m.reference, m.intent);
  fresh.plan(next);
  const sorts::ApproachProgress& expected = fresh.tree().states(0)[0].approach;
  ASSERT_TRUE(expected.established());
  EXPECT_DOUBLE_EQ(root.established_since, expected.established_since);
  EXPECT_DOUBLE_EQ(root.last_along, expected.last_along);
}

TEST(MctsPlanner, WhenEveryActionLosesSeparationItFliesTheLeastBadOne) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 100;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {0, 3000, 700}, 0.0, 50.0, 0, true));
  s.agents.push_back(fixtures::straight_agent(2, {300, 3000, 700}, u::kPi, 50.0, 0, false));  // 300 m ahead
  const sorts::Decision d = planner.plan(s);
  EXPECT_TRUE(d.separation_unavoidable);
  EXPECT_EQ(d.root_pruned, L().size());
  EXPECT_EQ(d.iterations, 0);
  ASSERT_GE(d.primitive, 0);
  // It is the straight-on escape (sorts/cornered_escape.h, the default): the
  // primitive that keeps the largest minimum distance to the other flying straight on.
  EXPECT_EQ(d.escape_partner, -1);
  auto closest = [&](int id) {
    double best = 1e18;
    for (int k = 0; k < L().samples(); ++k) {
      const sorts::Pose p = sorts::primitive_pose_at(L(), id, s.agents[0].pose, L().sample_time(k));
      const Eigen::Vector3d q = s.agents[1].pose.position + L().sample_time(k) * Eigen::Vector3d(-50.0, 0.0, 0.0);
      best = std::min(best, horizontal_distance(p.position, q));
    }
    return best;
  };
  const double chosen = closest(d.primitive);
  for (int a = 0; a < L().size(); ++a) EXPECT_LE(closest(a), chosen + 1e-6);
}

TEST(MctsPlanner, YieldRiskCountsTheRepliesThatNeedTheEgosMoveKnown) {
  // Traffic 1.5 km ahead and 700 m north of the ego's track, northbound: clear of
  // the ego flying straight on, so its own planner would not give way to an
  // ego that turns north towards it, as it would to one that keeps its course.
  Models m;
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {0, 3000, 700}, 0.0, 50.0, 0, true));
  s.agents.push_back(fixtures::straight_agent(2, {1500, 3700, 700}, u::kPi / 2, 50.0, 0, false));
  sorts::PlannerConfig c;
  c.max_iterations = 2000;
  c.yield_risk_weight = 1.0;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  planner.plan(s);
  ASSERT_EQ(planner.tree_agents().size(), 2u);
  const sorts::SearchTree& tree = planner.tree();
  double most_towards = 0.0;
  int away = 0;
  for (int a = 0; a < L().size(); ++a) {
    const int child = tree.edges(0)[a].child;
    if (child < 0) continue;
    const float risk = tree.node(child).yield_risk;
    EXPECT_GE(risk, 0.0f);
    EXPECT_LE(risk, 1.0f);
    const double bank = L().spec(a).bank;
    if (bank > 0.0) most_towards = std::max(most_towards, static_cast<double>(risk));  // left, towards it
    if (bank < 0.0) {  // right, away from it: nothing it would have to give way to
      EXPECT_EQ(risk, 0.0f) << "primitive " << a;
      ++away;
    }
  }
  EXPECT_GT(most_towards, 0.0);
  EXPECT_GT(away, 0);
  // Off (the default): no risk anywhere.
  c.yield_risk_weight = 0.0;
  sorts::MctsPlanner off(c, L(), A(), m.value, m.reference, m.intent);
  off.plan(s);
  for (int i = 0; i < off.tree().size(); ++i) ASSERT_EQ(off.tree().node(i).yield_risk, 0.0f);
}

namespace {

// p_theta that puts nearly all its mass on one primitive, for every aircraft.
struct FavouredMove : sorts::IntentModel {
  explicit FavouredMove(int move) : move(move) {}
  int move;
  int history_length() const override { return 10; }
  void predict(const sorts::IntentBatch& batch, Eigen::Ref<sorts::PrimitiveRows> out) override {
    for (int n = 0; n < batch.size(); ++n) {
      for (int a = 0; a < L().size(); ++a) out(n, a) = a == move ? 500.0 : 1.0;
    }
  }
};

// The closest two primitives flown from two poses come at equal sample
// times [m]: a move the planner leaves open against another aircraft's
// known move keeps separation so (its check is stricter, between swept
// segments).
double closest_at_equal_times(int pa, const sorts::Pose& a, int pb, const sorts::Pose& b) {
  double closest = 1e18;
  for (int k = 0; k < L().samples(); ++k) {
    const double t = L().sample_time(k);
    closest = std::min(closest, horizontal_distance(sorts::primitive_pose_at(L(), pa, a, t).position,
                                                    sorts::primitive_pose_at(L(), pb, b, t).position));
  }
  return closest;
}

// Two autonomous aircraft eastbound side by side, 1.5 km apart, each
// planner's prior turning its aircraft hard towards the other (120 kt,
// 30 deg of bank): one such turn is clear of the other flying straight on,
// both together are not. Each planner decides every 10 s and flies 10 s of
// its move; with by_id the second decides with the first's move announced
// (as the planner node does with decision_order: by_id). Their closest
// approach over `steps` decisions [m], and the cornered decisions.
double closest_of_two_turning_in(bool by_id, int steps, int* cornered) {
  FlatValue value;
  FlatReference reference;
  FavouredMove right(fixtures::primitive_id(u::knots(120), u::deg(-30.0), 0.0));
  FavouredMove left(fixtures::primitive_id(u::knots(120), u::deg(30.0), 0.0));
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  sorts::MctsPlanner north(c, L(), A(), value, reference, right), south(c, L(), A(), value, reference, left);
  std::vector<sorts::AgentInput> ac = {fixtures::straight_agent(1, {-3000, 4750, 700}, 0.0, u::knots(120), 0, false),
                                       fixtures::straight_agent(2, {-3000, 3250, 700}, 0.0, u::knots(120), 0, false)};
  for (sorts::AgentInput& a : ac) a.autonomous = true;
  std::vector<Eigen::Vector3d> t1, t2;
  *cornered = 0;
  for (int step = 0; step < steps; ++step) {
    sorts::Situation s;
    s.time = 10.0 * step;
    s.agents = ac;
    s.agents[0].is_ego = true;
    const sorts::Decision d1 = north.plan(s);
    s.agents[0].is_ego = false;
    s.agents[1].is_ego = true;
    if (by_id) s.agents[0].announced_move = d1.primitive;
    const sorts::Decision d2 = south.plan(s);
    *cornered += d1.separation_unavoidable + d2.separation_unavoidable;
    fixtures::fly(ac[0], d1.primitive, 10.0, &t1);
    fixtures::fly(ac[1], d2.primitive, 10.0, &t2);
  }
  double closest = 1e18;
  for (size_t k = 0; k < t1.size(); ++k) closest = std::min(closest, horizontal_distance(t1[k], t2[k]));
  return closest;
}

}  // namespace

TEST(MctsPlanner, DecidingByIdTheSecondPlansWithTheFirstsMoveAndTheyKeepSeparation) {
  int cornered = 0;
  // Independently each turns in (its move clear of the other flying straight
  // on); 10 s later both are cornered and they lose separation (447 m), as
  // the pairs of the table at HEAD did.
  EXPECT_LT(closest_of_two_turning_in(false, 6, &cornered), 500.0);
  EXPECT_GT(cornered, 0);
  // The second, knowing the first's move, turns away from it (1355 m).
  EXPECT_GT(closest_of_two_turning_in(true, 6, &cornered), 500.0);
  EXPECT_EQ(cornered, 0);
}

TEST(MctsPlanner, AnAnnouncedMoveIsTheOnlyFirstReplyAndConstrainsTheRoot) {
  // Aircraft 2 announced a hard left turn towards the ego's track: the ego's
  // moves that lose separation with that turn are pruned at the root
  // (flying straight on, aircraft 2 would not have pruned them), and in the
  // tree aircraft 2's first reply is that move and no other.
  Models m;
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {0, 3000, 700}, 0.0, 50.0, 0, true));
  s.agents.push_back(fixtures::straight_agent(2, {1500, 2200, 700}, u::kPi / 2, 50.0, 0, false));
  s.agents[1].autonomous = true;
  sorts::PlannerConfig c;
  c.max_iterations = 500;
  sorts::MctsPlanner unknown(c, L(), A(), m.value, m.reference, m.intent);
  unknown.plan(s);
  const int turn = fixtures::primitive_id(u::knots(100), u::deg(30.0), 0.0);
  s.agents[1].announced_move = turn;
  sorts::MctsPlanner known(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision d = known.plan(s);
  ASSERT_EQ(known.tree_agents().size(), 2u);
  int newly_pruned = 0;
  for (int a = 0; a < L().size(); ++a) {
    if (known.tree().edges(0)[a].pruned && !unknown.tree().edges(0)[a].pruned) ++newly_pruned;
    if (known.tree().edges(0)[a].pruned) continue;
    EXPECT_GE(closest_at_equal_times(a, s.agents[0].pose, turn, s.agents[1].pose), c.separation.horizontal)
        << "primitive " << a;
  }
  EXPECT_GT(newly_pruned, 0);
  EXPECT_FALSE(known.tree().edges(0)[d.primitive].pruned);
  int replies_seen = 0;
  for (int a = 0; a < L().size(); ++a) {
    const int child = known.tree().edges(0)[a].child;
    if (child < 0 || known.tree().node(child).first_edge < 0) continue;
    ++replies_seen;
    for (int r = 0; r < L().size(); ++r) {
      EXPECT_EQ(known.tree().edges(child)[r].pruned, r != turn) << "ego move " << a << ", reply " << r;
    }
  }
  EXPECT_GT(replies_seen, 0);
  // Out of the library or below -1, on the ego, or on an aircraft on the runway: refused.
  auto refused = [&](const sorts::Situation& bad) {
    try {
      known.plan(bad);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find("announced move") != std::string::npos;
    }
    return false;
  };
  s.agents[1].announced_move = L().size();
  EXPECT_TRUE(refused(s));
  s.agents[1].announced_move = -2;
  EXPECT_TRUE(refused(s));
  s.agents[1].announced_move = -1;
  s.agents[0].announced_move = turn;
  EXPECT_TRUE(refused(s));
  s.agents[0].announced_move = -1;
  s.agents[1].landed_at = 0.0;
  s.agents[1].announced_move = turn;
  EXPECT_TRUE(refused(s));
}

TEST(MctsPlanner, AnAnnouncedMoveOfAnAircraftOutsideTheTreeConstrainsTheRoot) {
  // Aircraft 3, 1.05 km south of the ego's track and westbound, is no threat
  // flying straight on (aircraft 2, head-on 6 km ahead, is the tree's), but
  // it announced a right turn north across the ego's track: the ego flying
  // straight on would meet it there, and that move is pruned, whichever way
  // aircraft outside the tree are predicted after the first span.
  for (const auto prediction :
       {sorts::OtherAgentsPrediction::kConstantVelocity, sorts::OtherAgentsPrediction::kMostLikelyIntent}) {
    Models m;
    sorts::Situation s;
    s.agents.push_back(fixtures::straight_agent(1, {0, 3000, 700}, 0.0, u::knots(100), 0, true));
    s.agents.push_back(fixtures::straight_agent(2, {6000, 3100, 700}, u::kPi, u::knots(100), 0, false));
    s.agents.push_back(fixtures::straight_agent(3, {1500, 1950, 700}, u::kPi, u::knots(100), 0, false));
    s.agents[2].autonomous = true;
    sorts::PlannerConfig c;
    c.max_iterations = 200;
    c.other_prediction = prediction;
    const int straight = fixtures::primitive_id(u::knots(100), 0.0, 0.0);
    const int turn = fixtures::primitive_id(u::knots(100), u::deg(-30.0), 0.0);
    sorts::MctsPlanner unknown(c, L(), A(), m.value, m.reference, m.intent);
    unknown.plan(s);
    ASSERT_EQ(unknown.tree_agents(), (std::vector<int>{0, 1}));
    EXPECT_FALSE(unknown.tree().edges(0)[straight].pruned);
    s.agents[2].announced_move = turn;
    sorts::MctsPlanner known(c, L(), A(), m.value, m.reference, m.intent);
    known.plan(s);
    ASSERT_EQ(known.tree_agents(), (std::vector<int>{0, 1}));
    EXPECT_TRUE(known.tree().edges(0)[straight].pruned);
    for (int a = 0; a < L().size(); ++a) {
      if (known.tree().edges(0)[a].pruned) continue;
      EXPECT_GE(closest_at_equal_times(a, s.agents[0].pose, turn, s.agents[2].pose), c.separation.horizontal)
          << "primitive " << a;
    }
  }
}

TEST(MctsPlanner, TwoCorneredAutonomousAircraftFlyTheCoordinatedEscapeAndKeepSeparation) {
  // Converging at 45 degrees, each cornered by the other: each planner, with
  // its own picture, flies its half of the same pair of moves, which keeps
  // them 500 m apart; each flying its straight-on escape they lose it.
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 100;
  c.cornered_escape = sorts::CorneredEscape::kCoordinated;
  sorts::AgentInput a = fixtures::straight_agent(1, {0, 2000, 700}, u::kPi / 2, 50.0, 0, true);
  sorts::AgentInput b = fixtures::straight_agent(2, {300, 2800, 700}, -3 * u::kPi / 4, 50.0, 0, false);
  a.autonomous = b.autonomous = true;
  sorts::Situation seen_by_a, seen_by_b;
  seen_by_a.agents = {a, b};
  seen_by_b.agents = {b, a};  // its own picture: itself the ego, listed first
  seen_by_b.agents[0].is_ego = true;
  seen_by_b.agents[1].is_ego = false;
  auto apart = [&](int pa, int pb) {
    double closest = 1e18;
    for (int k = 1; k < L().samples(); ++k) {
      const double t = L().sample_time(k);
      closest = std::min(closest, horizontal_distance(sorts::primitive_pose_at(L(), pa, a.pose, t).position,
                                                      sorts::primitive_pose_at(L(), pb, b.pose, t).position));
    }
    return closest;
  };
  sorts::MctsPlanner planner_a(c, L(), A(), m.value, m.reference, m.intent);
  sorts::MctsPlanner planner_b(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision da = planner_a.plan(seen_by_a), db = planner_b.plan(seen_by_b);
  ASSERT_TRUE(da.separation_unavoidable);
  ASSERT_TRUE(db.separation_unavoidable);
  EXPECT_EQ(da.escape_partner, 2);
  EXPECT_EQ(db.escape_partner, 1);
  EXPECT_GE(apart(da.primitive, db.primitive), 500.0);

  c.cornered_escape = sorts::CorneredEscape::kStraightOn;
  sorts::MctsPlanner straight_a(c, L(), A(), m.value, m.reference, m.intent);
  sorts::MctsPlanner straight_b(c, L(), A(), m.value, m.reference, m.intent);
  const sorts::Decision sa = straight_a.plan(seen_by_a), sb = straight_b.plan(seen_by_b);
  EXPECT_EQ(sa.escape_partner, -1);
  EXPECT_EQ(sb.escape_partner, -1);
  EXPECT_LT(apart(sa.primitive, sb.primitive), 500.0);
}

namespace {

// Wraps the stand-in and keeps a copy of every node it was asked about.
class RecordingIntent : public sorts::IntentModel {
 public:
  explicit RecordingIntent(sorts::IntentModel& inner) : inner_(inner) {}
  int history_length() const override { return inner_.history_length(); }
  void predict(const sorts::IntentBatch& batch, Eigen::Ref<sorts::PrimitiveRows> out) override {
    batches.push_back(batch);
    inner_.predict(batch, out);
  }
  std::vector<sorts::IntentBatch> batches;

 private:
  sorts::IntentModel& inner_;
};

class NanIntent : public sorts::IntentModel {
 public:
  int history_length() const override { return 11; }
  void predict(const sorts::IntentBatch&, Eigen::Ref<sorts::PrimitiveRows> out) override {
    out.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
};

}  // namespace

TEST(MctsPlanner, IntentHistoriesAreTheTrackThenTheTreePath) {
  Models m;
  RecordingIntent intent(m.intent);
  sorts::PlannerConfig c;
  c.max_iterations = 3;
  c.batch_size = 1;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, intent);
  sorts::Situation s;
  s.time = 100.0;
  s.agents.push_back(fixtures::straight_agent(1, {-6000, 3000, 700}, 0.0, 50.0, 0, true, 15));
  s.agents.push_back(fixtures::straight_agent(2, {6000, 3000, 700}, u::kPi, 50.0, 1, false, 4));
  planner.plan(s);
  ASSERT_GE(intent.batches.size(), 3u);
  const int T = m.intent.history_length();
  // Root: the ego moves; both tracks are the real ones (the short one
  // extended backwards at its observed velocity).
  const sorts::IntentBatch& root = intent.batches[0];
  ASSERT_EQ(root.size(), 1);
  EXPECT_EQ(root.mover[0], 0);
  EXPECT_EQ(root.goals, (std::vector<int>{0, 1}));
  for (int j = 0; j < T; ++j) {
    const Eigen::Vector3d ego = s.agents[0].history[static_cast<size_t>(15 - T + j)];
    const Eigen::Vector3d other = s.agents[1].pose.position - (T - 1 - j) * Eigen::Vector3d(-50.0, 0.0, 0.0);
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(root.sample(0, 0, j)[d], ego[d], 1e-9);
      EXPECT_NEAR(root.sample(0, 1, j)[d], other[d], 1e-9);
    }
  }
  // Depth 2: the ego moves again, 20 s later; its track ends with the
  // primitive it flew in the tree, sampled at 1 Hz.
  const sorts::SearchTree& t = planner.tree();
  int depth2 = -1;
  for (int i = 0; i < t.size(); ++i) {
    if (t.node(i).depth == 2) depth2 = i;
  }
  ASSERT_GE(depth2, 0);
  const int depth1 = t.node(depth2).parent;
  const int ego_move = t.node(depth1).action;
  const sorts::IntentBatch& b2 = intent.batches[2];
  EXPECT_EQ(b2.mover[0], 0);
  for (int j = 0; j < T; ++j) {
    const double at = 20.0 - (T - 1 - j);
    const Eigen::Vector3d p = sorts::primitive_pose_at(L(), ego_move, s.agents[0].pose, at).position;
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(b2.sample(0, 0, j)[d], p[d], 1e-6);
  }
}

TEST(MctsPlanner, AnotherTreeAircraftThatLandsStopsMoving) {
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  c.goal_full_final = 0.0;  // a landing's value is then exactly goal_value
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, m.intent);
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {-2000, 3000, 700}, 0.0, 50.0, 0, true));
  // Established on 08's final, 600 m out on the glide path: its first move lands.
  s.agents.push_back(on_final_08(2, 600.0, false));
  planner.plan(s);
  const sorts::SearchTree& t = planner.tree();
  int landed = 0;
  for (int i = 1; i < t.size(); ++i) {
    if (t.states(i)[1].status != sorts::AgentStatus::kReachedGoal) continue;
    ++landed;
    EXPECT_EQ(t.values(i)[1], static_cast<float>(c.goal_value));
    if (t.node(i).kind == sorts::NodeKind::kOpen) EXPECT_EQ(t.node(i).mover, 0);  // only the ego moves on
  }
  EXPECT_GT(landed, 0);
}

TEST(MctsPlanner, EvaluatorFailuresAreReported) {
  Models m;
  NanIntent nan;
  sorts::MctsPlanner planner(sorts::PlannerConfig{}, L(), A(), m.value, m.reference, nan);
  try {
    planner.plan(single(entry_ego()));
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("intent model returned"), std::string::npos) << e.what();
  }
  sorts::standin::PolylineReferenceModel empty;  // no path for anyone
  sorts::MctsPlanner no_paths(sorts::PlannerConfig{}, L(), A(), m.value, empty, m.intent);
  EXPECT_THROW(no_paths.plan(single(entry_ego())), std::out_of_range);
}

namespace {

// Three SoRTS planners, each flying one of three aircraft 6 km from a common
// point 3 km north of the field, 120 degrees apart, all heading for it and
// beyond, for 240 s: their closest pair [m].
double closest_pair_of_three_converging(const sorts::PlannerConfig& c) {
  sorts::standin::AnalyticIntentModel intent(L(), A(), 11, 500.0, 0.0);
  sorts::standin::ConstantValueModel value(0.5);
  sorts::standin::PolylineReferenceModel reference;
  const Eigen::Vector3d centre(0.0, 3000.0, 700.0);
  std::vector<sorts::AgentInput> ac;
  std::vector<std::unique_ptr<sorts::MctsPlanner>> planners;
  for (int i = 0; i < 3; ++i) {
    // Three aircraft 6 km from a common point, 120 degrees apart, all heading for it and beyond.
    const double bearing = u::deg(90.0 + 120.0 * i);
    const Eigen::Vector3d dir(std::cos(bearing), std::sin(bearing), 0.0);
    ac.push_back(fixtures::straight_agent(i + 1, centre + 6000.0 * dir, bearing + u::kPi, u::knots(100), 0, false));
    reference.set_agent_path(i + 1, {centre + 12000.0 * dir, centre - 12000.0 * dir});
    planners.push_back(std::make_unique<sorts::MctsPlanner>(c, L(), A(), value, reference, intent));
  }
  std::vector<std::vector<Eigen::Vector3d>> traces(3);
  for (int step = 0; step < 24; ++step) {
    std::vector<int> choice(3);
    for (int i = 0; i < 3; ++i) {
      sorts::Situation s;
      s.time = 10.0 * step;
      s.agents = ac;
      s.agents[static_cast<size_t>(i)].is_ego = true;
      choice[static_cast<size_t>(i)] = planners[static_cast<size_t>(i)]->plan(s).primitive;
    }
    for (int i = 0; i < 3; ++i) fixtures::fly(ac[static_cast<size_t>(i)], choice[static_cast<size_t>(i)], 10.0, &traces[static_cast<size_t>(i)]);
  }
  double min_d = 1e18;
  for (size_t k = 0; k < traces[0].size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      for (int j = i + 1; j < 3; ++j) {
        min_d = std::min(min_d, horizontal_distance(traces[static_cast<size_t>(i)][k], traces[static_cast<size_t>(j)][k]));
      }
    }
  }
  return min_d;
}

}  // namespace

TEST(MctsPlanner, ClosedLoopThreeConvergingAircraftKeepSeparation) {
  sorts::PlannerConfig c;
  c.max_iterations = 400;
  EXPECT_GT(closest_pair_of_three_converging(c), 500.0);
}

TEST(MctsPlanner, ClosedLoopThreeConvergingAircraftKeepSeparationAtPatternSpeed) {
  // Held to 85 kt near the field even while converging, they came within
  // 383 m: under threat each keeps the speed it has (sorts/pattern_speed.h).
  sorts::PlannerConfig c;
  c.max_iterations = 400;
  c.pattern_speed.max_airspeed = u::knots(85);
  EXPECT_GT(closest_pair_of_three_converging(c), 500.0);
}

// ---- Departures ------------------------------------------------------------------------

namespace {

// Climbing out of runway 26, just past its departure end (x = 0), on runway
// heading at ~field + 100 m, climbing 500 ft/min at 80 kt, towards `exit`.
sorts::AgentInput departing_ego_26(const std::string& exit, int id = 1) {
  sorts::AgentInput a;
  a.id = id;
  a.is_ego = true;
  a.task = sorts::Task::kDeparture;
  a.goal_runway = A().runway_index("26");
  a.exit_direction = A().entry_index(exit);
  a.pose.heading = A().runways[static_cast<size_t>(a.goal_runway)].landing_heading;
  a.airspeed = u::knots(80);
  a.vertical_rate = u::fpm(500);
  a.pose.position = Eigen::Vector3d(-300.0, 0.0, A().field_elevation + 100.0);
  const Eigen::Vector3d v(a.airspeed * std::cos(a.pose.heading), a.airspeed * std::sin(a.pose.heading), a.vertical_rate);
  for (int k = 10; k >= 0; --k) a.history.push_back(a.pose.position - k * v);
  return a;
}

// Hand-built departure paths from runway 26 (the test's own, not the
// committed artefact): climb out on runway heading to pattern altitude, then
// turn towards the exit and straight out past the ring. W is ahead; E is
// behind: a left turn (26 is left traffic: the pattern lies south) and back
// east along y = -1500. An arrival path to 26 along the same climb-out line,
// to show that departures are guided by departure paths only.
sorts::ReferencePathSet departure_paths() {
  const double field = A().field_elevation, pattern = A().pattern_altitude_msl();
  std::ostringstream csv;
  csv << "kind,runway,direction,index,x_m,y_m,z_m\n";
  auto path = [&](const char* kind, const char* dir, const std::vector<Eigen::Vector3d>& pts) {
    for (size_t i = 0; i < pts.size(); ++i) {
      csv << kind << ",26," << dir << "," << i << "," << pts[i].x() << "," << pts[i].y() << "," << pts[i].z() << "\n";
    }
  };
  path("departure", "W", {{0, 0, field + 30}, {-3000, 0, pattern}, {-11500, 0, pattern + 150}});
  path("departure", "E", {{0, 0, field + 30}, {-3000, 0, pattern}, {-3000, -1500, pattern}, {11500, -1500, pattern + 150}});
  path("arrival", "W", {{-9000, 0, pattern}, {0, 0, field + 50}, {1470, 0, field}});
  return sorts::ReferencePathSet::parse(csv.str(), "departure_paths (test)", A());
}

// A value model that counts its calls (departures must never ask it).
struct CountingValue : sorts::ValueModel {
  mutable long calls = 0;
  double value(const Eigen::Vector3d&, double, int) const override {
    ++calls;
    return 0.5;
  }
};

// Uniform p_theta, recording the goal codes it is given.
struct UniformIntent : sorts::IntentModel {
  std::vector<int> goals;
  int history_length() const override { return 10; }
  void predict(const sorts::IntentBatch& batch, Eigen::Ref<sorts::PrimitiveRows> out) override {
    goals = batch.goals;
    out.setOnes();
  }
};

// Flat p_r that records the kinds it is asked about; progress() a fixed
// number (NaN: "cannot tell").
struct RecordingReference : sorts::ReferenceModel {
  explicit RecordingReference(double progress_value) : progress_value(progress_value) {}
  double progress_value;
  mutable std::vector<sorts::PathKind> kinds;
  mutable long progress_calls = 0;
  void distribution(const sorts::AgentKey& key, const sorts::Pose&, const sorts::SuccessorTrajectories&,
                    Eigen::Ref<Eigen::ArrayXd> out) const override {
    kinds.push_back(key.kind);
    out.setOnes();
  }
  double progress(const sorts::AgentKey& key, const Eigen::Vector3d&) const override {
    kinds.push_back(key.kind);
    ++progress_calls;
    return progress_value;
  }
};

// What the judge says of one primitive flown from `start`: the first ring
// crossing over its samples (kNone when it does not cross).
sorts::DepartureCrossing judged_crossing(int exit, int primitive, const sorts::Pose& start) {
  const Eigen::Matrix3Xd x = L().place(primitive, start);
  for (Eigen::Index k = 1; k < x.cols(); ++k) {
    const sorts::DepartureCrossing c = sorts::departure_crossing(A(), exit, x.col(k - 1), x.col(k));
    if (c != sorts::DepartureCrossing::kNone) return c;
  }
  return sorts::DepartureCrossing::kNone;
}

// Closed loop for a departing ego: plan, fly the decision for the decision
// interval, until its 1 Hz track crosses the exit ring (or max_decisions).
struct DepartureFlight {
  sorts::DepartureCrossing crossing = sorts::DepartureCrossing::kNone;
  Eigen::Vector3d at = Eigen::Vector3d::Zero();
  Eigen::Vector3d min_xyz = Eigen::Vector3d::Constant(1e18);  // over the track flown
  int decisions = 0;
  std::string flown;
};
DepartureFlight fly_departure(sorts::MctsPlanner& planner, sorts::Situation s, int max_decisions) {
  DepartureFlight f;
  std::vector<Eigen::Vector3d> trace{s.agents[0].pose.position};
  std::ostringstream flown;
  const int exit = s.agents[0].exit_direction;
  while (f.decisions < max_decisions && f.crossing == sorts::DepartureCrossing::kNone) {
    const sorts::Decision d = planner.plan(s);
    ++f.decisions;
    if (d.primitive < 0) break;
    const size_t from = trace.size();
    fixtures::fly(s.agents[0], d.primitive, planner.config().decision_interval_s, &trace);
    s.time += planner.config().decision_interval_s;
    flown << "  t " << s.time << ": " << s.agents[0].pose.position.transpose() << "  hdg "
          << u::to_deg(s.agents[0].pose.heading) << "\n";
    for (size_t k = from; k < trace.size() && f.crossing == sorts::DepartureCrossing::kNone; ++k) {
      f.crossing = sorts::departure_crossing(A(), exit, trace[k - 1], trace[k]);
      f.at = trace[k];
      f.min_xyz = f.min_xyz.cwiseMin(trace[k]);
    }
  }
  f.flown = flown.str();
  return f;
}

}  // namespace

// The tree's terminal test for a departure is the judge's: a move that
// crosses the exit ring through the exit sector high enough reaches the goal
// (goal_value), one that crosses it too low or in another sector fails
// (boundary_value); every other move flies on, worth its departure value
// (here, without a reference path: half its share of the way out); the
// cost map is never asked.
TEST(MctsPlanner, ADepartureLeavesThroughItsSectorHighEnough) {
  CountingValue value;
  RecordingReference reference(std::numeric_limits<double>::quiet_NaN());
  UniformIntent intent;
  sorts::PlannerConfig c;
  c.max_iterations = 1500;
  sorts::MctsPlanner planner(c, L(), A(), value, reference, intent);
  const double half = A().departure.sector_half_width;
  struct Case {
    double bearing;  // of the ego from the reference point, and its heading (straight out)
    double agl;
    const char* exit;
  };
  for (const Case& k : {Case{u::kPi, 330.0, "W"}, Case{u::kPi + 0.8 * half, 330.0, "W"},
                        Case{u::kPi / 2, 330.0, "W"}, Case{u::kPi / 2, 330.0, "N"}}) {
    sorts::AgentInput ego = departing_ego_26(k.exit);
    const Eigen::Vector2d xy = A().reference_point + 9400.0 * Eigen::Vector2d(std::cos(k.bearing), std::sin(k.bearing));
    ego.pose = sorts::Pose{Eigen::Vector3d(xy.x(), xy.y(), A().field_elevation + k.agl), k.bearing};
    ego.vertical_rate = 0.0;
    ego.history.assign(1, ego.pose.position);
    planner.plan(single(ego));
    const sorts::SearchTree& t = planner.tree();
    int goals = 0, failures = 0, flying = 0;
    for (int a = 0; a < L().size(); ++a) {
      const int child = t.edges(0)[a].child;
      if (child < 0) continue;
      const sorts::DepartureCrossing judged = judged_crossing(ego.exit_direction, a, ego.pose);
      const sorts::AgentNodeState& st = t.states(child)[0];
      if (judged == sorts::DepartureCrossing::kExit) {
        ++goals;
        EXPECT_EQ(t.node(child).reason, sorts::TerminalReason::kGoal) << "primitive " << a;
        EXPECT_EQ(st.status, sorts::AgentStatus::kReachedGoal);
        EXPECT_FLOAT_EQ(t.values(child)[0], static_cast<float>(c.goal_value));
        // It stops at the crossing sample, like a landing, at that time.
        EXPECT_NEAR((st.position.head<2>() - A().reference_point).norm(), A().departure.exit_radius, 60.0);
        EXPECT_GT(st.landed_at, 0.0);
        EXPECT_LE(st.landed_at, L().duration());
      } else if (judged != sorts::DepartureCrossing::kNone) {
        ++failures;
        EXPECT_EQ(t.node(child).reason, sorts::TerminalReason::kBoundary) << "primitive " << a;
        EXPECT_FLOAT_EQ(t.values(child)[0], static_cast<float>(c.boundary_value));
      } else {
        ++flying;
        EXPECT_EQ(t.node(child).reason, sorts::TerminalReason::kNone) << "primitive " << a;
        const double r = (st.position.head<2>() - A().reference_point).norm();
        EXPECT_NEAR(t.values(child)[0], 0.5 * std::min(r / A().departure.exit_radius, 1.0), 1e-5);
      }
    }
    const bool in_sector = std::string(k.exit) == "N" || k.bearing > 3.0;
    EXPECT_GT(in_sector ? goals : failures, 0) << "bearing " << k.bearing << " exit " << k.exit;
    if (in_sector) {
      EXPECT_GT(failures, 0) << "descending moves cross too low";  // 330 m AGL, -1000 ft/min
      // The decision is a move that leaves.
      EXPECT_EQ(judged_crossing(ego.exit_direction, planner.plan(single(ego)).primitive, ego.pose),
                sorts::DepartureCrossing::kExit);
    } else {
      EXPECT_EQ(goals, 0);
    }
    EXPECT_GT(flying, 0);
  }
  EXPECT_EQ(value.calls, 0) << "a departure was valued by the cost map";
  EXPECT_GT(reference.progress_calls, 0);
  for (sorts::PathKind kind : reference.kinds) EXPECT_EQ(kind, sorts::PathKind::kDeparture);
  // Its goal code for the intent model: 2 + the exit's compass index (N = 0).
  ASSERT_EQ(intent.goals.size(), 1u);
  EXPECT_EQ(intent.goals[0], 2 + 0);
}

// A flying departure is worth the reference model's progress when it can
// tell; an arrival keeps its cost-map value and arrival paths.
TEST(MctsPlanner, AFlyingDepartureIsWorthItsProgress) {
  CountingValue value;
  RecordingReference reference(0.3);
  UniformIntent intent;
  sorts::PlannerConfig c;
  c.max_iterations = 200;
  sorts::MctsPlanner planner(c, L(), A(), value, reference, intent);
  planner.plan(single(departing_ego_26("W")));
  const sorts::SearchTree& t = planner.tree();
  for (int i = 0; i < t.size(); ++i) {
    if (t.states(i)[0].status == sorts::AgentStatus::kFlying) EXPECT_FLOAT_EQ(t.values(i)[0], 0.3f) << "node " << i;
  }
  EXPECT_EQ(value.calls, 0);
  EXPECT_EQ(intent.goals, std::vector<int>{2 + 6});  // W
  reference.kinds.clear();
  planner.plan(single(entry_ego()));
  EXPECT_GT(value.calls, 0);
  ASSERT_FALSE(reference.kinds.empty());
  for (sorts::PathKind kind : reference.kinds) EXPECT_EQ(kind, sorts::PathKind::kArrival);
  EXPECT_EQ(intent.goals, std::vector<int>{0});
}

// Another tree aircraft that departs (nobody knows where to: exit -1) is gone
// once it crosses the ring, whatever the sector: it stops moving.
TEST(MctsPlanner, AnotherTreeAircraftThatDepartsIsGone) {
  Models m;
  UniformIntent intent;
  sorts::PlannerConfig c;
  c.max_iterations = 600;
  c.tree_agents = sorts::TreeAgentsRule::kAll;
  sorts::MctsPlanner planner(c, L(), A(), m.value, m.reference, intent);
  sorts::Situation s = single(entry_ego());
  sorts::AgentInput other = fixtures::straight_agent(2, {A().reference_point.x(), -9500.0, A().field_elevation + 450.0},
                                                     -u::kPi / 2, u::knots(100), 1, false);
  other.task = sorts::Task::kDeparture;  // exit_direction stays -1
  s.agents.push_back(other);
  // Its reference: straight on, out across the ring.
  m.reference.set_agent_path(2, {other.pose.position, other.pose.position + Eigen::Vector3d(0.0, -5000.0, 0.0)});
  planner.plan(s);
  ASSERT_EQ(planner.tree_agents().size(), 2u);
  EXPECT_EQ(intent.goals, (std::vector<int>{0, -1}));
  const sorts::SearchTree& t = planner.tree();
  int gone = 0;
  for (int i = 1; i < t.size(); ++i) {
    const sorts::AgentNodeState& st = t.states(i)[1];
    EXPECT_NE(st.status, sorts::AgentStatus::kLeftBoundary) << "node " << i;  // any sector will do
    if (st.status != sorts::AgentStatus::kReachedGoal) continue;
    ++gone;
    EXPECT_FLOAT_EQ(t.values(i)[1], static_cast<float>(c.goal_value));
    EXPECT_NEAR((st.position.head<2>() - A().reference_point).norm(), A().departure.exit_radius, 60.0);
    if (t.node(i).kind == sorts::NodeKind::kOpen) EXPECT_EQ(t.node(i).mover, 0);  // only the ego moves on
  }
  EXPECT_GT(gone, 0);
  int movers1 = 0, flying1 = 0;
  for (int i = 1; i < t.size(); ++i) { if (t.node(i).mover == 1) ++movers1; if (t.states(i)[1].steps > 0) ++flying1; }
}

// Departures land nowhere: they are neither ahead of nor behind anyone.
TEST(LandingSequence, DeparturesAreNotInIt) {
  std::vector<sorts::ReferencePath> circuits;
  for (int r = 0; r < 2; ++r) circuits.push_back(sorts::pattern_circuit(A(), r));
  sorts::Situation s;
  s.agents.push_back(on_final_08(1, 3000.0, true));
  // Climbing out over 08's threshold: nearer to "touchdown" than anyone, were it in the sequence.
  sorts::AgentInput dep = fixtures::straight_agent(2, {-200, 0, A().field_elevation + 80}, u::kPi, 40.0, 1, false);
  dep.task = sorts::Task::kDeparture;
  s.agents.push_back(dep);
  const sorts::LandingSequence q = sorts::landing_sequence(s, A(), circuits);
  EXPECT_FALSE(std::isnan(q.to_go[0]));
  EXPECT_TRUE(std::isnan(q.to_go[1]));
  EXPECT_TRUE(std::isnan(q.expected_at[1]));
  EXPECT_FALSE(q.ahead(1, 0) || q.ahead(0, 1));
}

// Closed loop, departing runway 26 towards W (ahead): guided by its departure
// path (the real PathReferenceModel on hand-built paths, the analytic
// stand-in intent), it climbs out and leaves through the W sector above
// pattern altitude.
TEST(MctsPlanner, ClosedLoopDepartureLeavesAheadThroughItsSector) {
  const sorts::ReferencePathSet paths = departure_paths();
  sorts::PathReferenceModel reference(paths, A());
  sorts::AgentInput ego = departing_ego_26("W");
  reference.set_agent_path(ego.id, paths.index(sorts::PathKind::kDeparture, ego.goal_runway, ego.exit_direction));
  Models m;
  CountingValue value;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  sorts::MctsPlanner planner(c, L(), A(), value, reference, m.intent);
  const DepartureFlight f = fly_departure(planner, single(ego), 40);
  EXPECT_EQ(f.crossing, sorts::DepartureCrossing::kExit)
      << "crossing " << static_cast<int>(f.crossing) << " at " << f.at.transpose() << " after " << f.decisions
      << " decisions; flew:\n" << f.flown;
  EXPECT_GE(f.at.z() - A().field_elevation, A().departure.min_height);
  // 9.3 km straight ahead at 80-120 kt: 13-23 decisions of 10 s; no detours.
  EXPECT_LE(f.decisions, 25) << f.flown;
  EXPECT_EQ(value.calls, 0);
}

// And towards E, behind the runway: it must turn back (its path turns left
// into the pattern side and runs east) and leave through the E sector.
TEST(MctsPlanner, ClosedLoopDepartureTurnsBackForAnExitBehind) {
  const sorts::ReferencePathSet paths = departure_paths();
  sorts::PathReferenceModel reference(paths, A());
  sorts::AgentInput ego = departing_ego_26("E");
  reference.set_agent_path(ego.id, paths.index(sorts::PathKind::kDeparture, ego.goal_runway, ego.exit_direction));
  Models m;
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  sorts::MctsPlanner planner(c, L(), A(), m.value, reference, m.intent);
  const DepartureFlight f = fly_departure(planner, single(ego), 60);
  EXPECT_EQ(f.crossing, sorts::DepartureCrossing::kExit)
      << "crossing " << static_cast<int>(f.crossing) << " at " << f.at.transpose() << " after " << f.decisions
      << " decisions; flew:\n" << f.flown;
  const Eigen::Vector2d r = f.at.head<2>() - A().reference_point;
  EXPECT_LE(std::abs(std::atan2(r.y(), r.x())), A().departure.sector_half_width);
  EXPECT_GE(f.at.z() - A().field_elevation, A().departure.min_height);
  // It turned back on the pattern side (south of 26), soon: not far west of
  // its path's turn (3 km out), and out in about 3 km of climb-out and turn
  // plus 11 km east at 80-120 kt (at most ~40 decisions).
  EXPECT_LT(f.min_xyz.y(), -1000.0) << f.flown;
  EXPECT_GT(f.min_xyz.x(), -4500.0) << f.flown;
  EXPECT_LE(f.decisions, 45) << f.flown;
}
