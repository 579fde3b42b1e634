// The baseline a = argmax lambda p_r + (1 - lambda) p_theta, and the baseline
// and SoRTS flown through the same situations.
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "planner_fixtures.h"
#include "sorts/baseline_planner.h"
#include "sorts/mcts_planner.h"
#include "standin_models.h"

namespace u = sorts::units;

namespace {

const sorts::Airport& A() { return fixtures::airport(); }
const sorts::PrimitiveLibrary& L() { return fixtures::library(); }

sorts::Situation head_on(double gap) {
  sorts::Situation s;
  s.agents.push_back(fixtures::straight_agent(1, {-gap / 2, 3000, 700}, 0.0, u::knots(100), 0, true));
  s.agents.push_back(fixtures::straight_agent(2, {gap / 2, 3000, 700}, u::kPi, u::knots(100), 0, false));
  return s;
}

struct HeadOnModels {
  sorts::standin::AnalyticIntentModel intent{L(), A(), 11, 500.0, 0.0};
  sorts::standin::ConstantValueModel value{0.5};
  sorts::standin::PolylineReferenceModel reference;
  HeadOnModels() {
    reference.set_agent_path(1, {{-12000, 3000, 700}, {12000, 3000, 700}});
    reference.set_agent_path(2, {{12000, 3000, 700}, {-12000, 3000, 700}});
  }
};

using Planner = std::function<int(const sorts::Situation&)>;

// Both aircraft plan with their own planner and fly 10 s per decision; returns
// the smallest horizontal distance (1 Hz) over `decisions` decisions.
double fly_head_on(const Planner& first, const Planner& second, int decisions) {
  sorts::Situation s = head_on(12000.0);
  std::vector<sorts::AgentInput> ac = s.agents;
  double min_d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < decisions; ++k) {
    s.time = 10.0 * k;
    s.agents = ac;
    s.agents[0].is_ego = true;
    s.agents[1].is_ego = false;
    const int a1 = first(s);
    s.agents[0].is_ego = false;
    s.agents[1].is_ego = true;
    const int a2 = second(s);
    std::vector<Eigen::Vector3d> t1, t2;
    fixtures::fly(ac[0], a1, 10.0, &t1);
    fixtures::fly(ac[1], a2, 10.0, &t2);
    for (size_t i = 0; i < t1.size(); ++i) min_d = std::min(min_d, (t1[i] - t2[i]).head<2>().norm());
  }
  return min_d;
}

}  // namespace

TEST(BaselinePlanner, TakesTheArgmaxOfTheBlendedPriors) {
  HeadOnModels m;
  const sorts::Situation s = head_on(12000.0);
  const sorts::AgentInput& ego = s.agents[0];
  // The priors, computed here independently of the planner.
  sorts::SuccessorTrajectories succ;
  L().place_all(ego.pose, succ);
  Eigen::ArrayXd p_r(L().size());
  m.reference.distribution(sorts::AgentKey{0, 1, 0}, ego.pose, succ, p_r);
  sorts::IntentBatch batch;
  batch.num_agents = 2;
  batch.history_length = 11;
  batch.goals = {0, 0};
  for (const auto& a : s.agents) {
    for (int j = 0; j < 11; ++j) {
      const Eigen::Vector3d& p = a.history[static_cast<size_t>(j)];
      batch.positions.insert(batch.positions.end(), {p.x(), p.y(), p.z()});
    }
  }
  batch.mover = {0};
  sorts::PrimitiveRows p_theta(1, L().size());
  m.intent.predict(batch, p_theta);
  for (double lambda : {0.0, 0.3, 1.0}) {
    sorts::BaselineConfig c;
    c.lambda = lambda;
    sorts::BaselinePlanner planner(c, L(), A(), m.reference, m.intent);
    const sorts::Decision d = planner.plan(s);
    int best = 0;
    (lambda * p_r + (1.0 - lambda) * p_theta.row(0).transpose()).maxCoeff(&best);
    EXPECT_EQ(d.primitive, best) << "lambda " << lambda;
    EXPECT_EQ(d.intent_calls, 1);
  }
  sorts::BaselineConfig bad;
  bad.lambda = 1.5;
  EXPECT_THROW(sorts::BaselinePlanner(bad, L(), A(), m.reference, m.intent), std::invalid_argument);
}

TEST(BaselinePlanner, OptionalPruningAvoidsConflictingActions) {
  HeadOnModels m;
  sorts::BaselineConfig c;
  c.prune_separation = true;
  sorts::BaselinePlanner planner(c, L(), A(), m.reference, m.intent);
  const sorts::Situation s = head_on(2000.0);  // straight on loses separation within 20 s
  const sorts::Decision d = planner.plan(s);
  EXPECT_GT(d.root_pruned, 0);
  EXPECT_FALSE(d.separation_unavoidable);
  sorts::BaselinePlanner plain(sorts::BaselineConfig{}, L(), A(), m.reference, m.intent);
  EXPECT_NE(plain.plan(s).primitive, d.primitive);  // the unpruned choice flies straight on
}

TEST(BaselinePlanner, BadInputGetsAClearError) {
  HeadOnModels m;
  sorts::BaselinePlanner planner(sorts::BaselineConfig{}, L(), A(), m.reference, m.intent);
  sorts::Situation s = head_on(12000.0);
  s.agents[1].history.clear();
  try {
    planner.plan(s);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("has no history"), std::string::npos);
  }
  s = head_on(12000.0);
  s.agents[0].pose.heading = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(planner.plan(s), std::invalid_argument);
}

TEST(BaselineAndSorts, FlyTheSameHeadOnEncounter) {
  HeadOnModels m;
  sorts::BaselinePlanner b1(sorts::BaselineConfig{}, L(), A(), m.reference, m.intent);
  sorts::BaselinePlanner b2(sorts::BaselineConfig{}, L(), A(), m.reference, m.intent);
  sorts::PlannerConfig c;
  c.max_iterations = 400;
  sorts::MctsPlanner s1(c, L(), A(), m.value, m.reference, m.intent);
  sorts::MctsPlanner s2(c, L(), A(), m.value, m.reference, m.intent);
  const double baseline = fly_head_on([&](const sorts::Situation& s) { return b1.plan(s).primitive; },
                                      [&](const sorts::Situation& s) { return b2.plan(s).primitive; }, 20);
  const double sorts_min = fly_head_on([&](const sorts::Situation& s) { return s1.plan(s).primitive; },
                                       [&](const sorts::Situation& s) { return s2.plan(s).primitive; }, 20);
  // The greedy baseline follows its reference straight into the other
  // aircraft; the search keeps the two apart.
  EXPECT_LT(baseline, 500.0);
  EXPECT_GT(sorts_min, 500.0);
}

TEST(BaselineAndSorts, BothLandASingleAircraftFromTheEntry) {
  sorts::standin::AnalyticIntentModel intent(L(), A());
  sorts::standin::AnalyticValueModel value(A(), 0, 1);
  sorts::standin::PolylineReferenceModel reference;
  reference.set_runway_path(0, sorts::standin::approach_path(A(), 0));
  sorts::BaselinePlanner baseline(sorts::BaselineConfig{}, L(), A(), reference, intent);
  sorts::PlannerConfig c;
  c.max_iterations = 300;
  sorts::MctsPlanner search(c, L(), A(), value, reference, intent);
  const sorts::PatternLegs legs = A().pattern_legs(0);
  const Eigen::Vector2d dir = (legs.downwind_entry - legs.entry_start).normalized();
  const Eigen::Vector2d p = legs.entry_start - 1500.0 * dir;
  for (int which = 0; which < 2; ++which) {
    sorts::Situation s;
    s.agents.push_back(fixtures::straight_agent(1, {p.x(), p.y(), A().pattern_altitude_msl()},
                                                std::atan2(dir.y(), dir.x()), u::knots(80), 0, true));
    bool landed = false;
    for (int k = 0; k < 60 && !landed; ++k) {
      const int a = which == 0 ? baseline.plan(s).primitive : search.plan(s).primitive;
      std::vector<Eigen::Vector3d> trace;
      std::vector<double> headings;
      fixtures::fly(s.agents[0], a, 10.0, &trace, &headings);
      s.time += 10.0;
      for (size_t i = 0; i < trace.size() && !landed; ++i) landed = A().in_goal(0, trace[i], headings[i]);
    }
    EXPECT_TRUE(landed) << (which == 0 ? "baseline" : "sorts") << " did not land";
  }
}

// A departing ego: the baseline asks the reference model about a departure
// (AgentKey::kind) and gives the intent model the departures' goal codes.
TEST(BaselinePlanner, ADepartureIsGuidedAsADeparture) {
  struct Recording : sorts::ReferenceModel, sorts::IntentModel {
    std::vector<sorts::PathKind> kinds;
    std::vector<int> goals;
    void distribution(const sorts::AgentKey& key, const sorts::Pose&, const sorts::SuccessorTrajectories&,
                      Eigen::Ref<Eigen::ArrayXd> out) const override {
      const_cast<Recording*>(this)->kinds.push_back(key.kind);
      out.setOnes();
    }
    int history_length() const override { return 5; }
    void predict(const sorts::IntentBatch& batch, Eigen::Ref<sorts::PrimitiveRows> out) override {
      goals = batch.goals;
      out.setOnes();
    }
  } rec;
  sorts::BaselinePlanner planner(sorts::BaselineConfig{}, L(), A(), rec, rec);
  sorts::Situation s = head_on(12000.0);
  s.agents[0].task = sorts::Task::kDeparture;
  s.agents[0].exit_direction = A().entry_index("E");
  s.agents[1].task = sorts::Task::kDeparture;  // exit unknown
  EXPECT_GE(planner.plan(s).primitive, 0);
  EXPECT_EQ(rec.kinds, std::vector<sorts::PathKind>{sorts::PathKind::kDeparture});
  EXPECT_EQ(rec.goals, (std::vector<int>{2 + 2, -1}));  // E, unknown
  s.agents[0] = fixtures::straight_agent(1, {-6000, 3000, 700}, 0.0, u::knots(100), 1, true);
  planner.plan(s);
  EXPECT_EQ(rec.kinds.back(), sorts::PathKind::kArrival);
  EXPECT_EQ(rec.goals, (std::vector<int>{1, -1}));
}
