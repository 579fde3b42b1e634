// The real evaluators on the committed default artefacts: v(s) from
// config/cost_map.bin and p_r from config/reference_paths.csv.
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sorts/config_yaml.h"
#include "sorts/landing.h"
#include "sorts/mcts_planner.h"
#include "sorts/models.h"
#include "sorts/pattern_circuit.h"
#include "sorts/trajectory.h"
#include "sorts/units.h"
#include "standin_models.h"

namespace {

const std::string kSourceDir = SORTS_SOURCE_DIR;
constexpr double kPi = 3.14159265358979323846;

struct Defaults {
  sorts::Airport airport = sorts::load_airport(kSourceDir + "/config/airport.yaml");
  sorts::PrimitiveLibrary library{sorts::load_primitive_config(kSourceDir + "/config/primitives.yaml")};
  sorts::CostMap cost_map = sorts::CostMap::load(kSourceDir + "/config/cost_map.bin");
  sorts::ReferencePathSet paths = sorts::ReferencePathSet::load(kSourceDir + "/config/reference_paths.csv", airport);
};
const Defaults& defaults() {
  static const Defaults d;
  return d;
}

// A pose on `path` at arc length s, heading along its horizontal tangent.
sorts::Pose pose_on(const sorts::ReferencePath& path, double s) {
  sorts::Pose p;
  p.position = path.at(s);
  const Eigen::Vector3d d = path.at(s + 60.0) - path.at(s - 60.0);
  p.heading = std::atan2(d.y(), d.x());
  return p;
}

// Runway 26's final, for an aircraft from the SE whose arrival path is assigned.
struct Final26 {
  const Defaults& d = defaults();
  const int runway = d.airport.runway_index("26");
  const int path = d.paths.index(sorts::PathKind::kArrival, runway, d.airport.entry_index("SE"));
  const sorts::Runway& rwy = d.airport.runways[static_cast<size_t>(runway)];
  const Eigen::Vector2d left{-rwy.direction().y(), rwy.direction().x()};  // of the landing direction
  const double course = std::atan2(rwy.direction().y(), rwy.direction().x());
  sorts::AgentKey key;
  Final26() {
    key.id = 3;
    key.goal_runway = runway;
  }
  sorts::PathReferenceModel model() const {
    sorts::PathReferenceModel m(d.paths, d.airport);
    m.set_vertical_weight(sorts::PathReferenceModel::kPilotVerticalWeight);
    m.set_circuit_temperature(sorts::PathReferenceModel::kPilotCircuitTemperature);
    m.set_agent_path(key.id, path);
    return m;
  }
  // `along` m before the threshold, `cross` m left of the centreline, `height` m above the field, on the runway heading.
  sorts::Pose pose(double along, double cross, double height) const {
    sorts::Pose s;
    const Eigen::Vector2d p = rwy.threshold - along * rwy.direction() + cross * left;
    s.position = {p.x(), p.y(), d.airport.field_elevation + height};
    s.heading = course;
    return s;
  }
  Eigen::ArrayXd p_r(const sorts::PathReferenceModel& m, const sorts::Pose& s) const {
    sorts::SuccessorTrajectories succ;
    d.library.place_all(s, succ);
    Eigen::ArrayXd pr(d.library.size());
    m.distribution(key, s, succ, pr);
    return pr;
  }
};

}  // namespace

TEST(CostMapValueModel, IsTheCostMapLookup) {
  const Defaults& d = defaults();
  sorts::CostMapValueModel v(d.cost_map);
  const double z = d.cost_map.field_elevation() + 100.0;
  // Short final of 26 westbound in east wind: well-trodden; eastbound: not.
  // Eastbound there only the odd runway-08 departure in a calm climbs out: a small fraction.
  EXPECT_GT(v.value({2300.0, 0.0, z}, kPi, +1), 0.3);
  EXPECT_LT(v.value({2300.0, 0.0, z}, 0.0, +1), 0.25 * v.value({2300.0, 0.0, z}, kPi, +1));
  for (double x : {-5000.0, 0.0, 800.0, 2300.0}) {
    for (double h : {0.0, 1.0, kPi}) {
      EXPECT_DOUBLE_EQ(v.value({x, 300.0, z}, h, -1), d.cost_map.lookup(x, 300.0, z, h, -1.0));
    }
  }
  // Outside the grid and NaN states are worth nothing, never NaN.
  EXPECT_EQ(v.value({1e6, 0.0, z}, 0.0, 1), 0.0);
  EXPECT_EQ(v.value({std::nan(""), 0.0, z}, 0.0, 1), 0.0);
}

TEST(PathReferenceModel, AircraftOnItsArrivalPathPutsMostMassOnPrimitivesThatFollowIt) {
  const Defaults& d = defaults();
  const int r08 = d.airport.runway_index("08");
  int checked = 0;
  for (const char* entry : {"W", "N", "SE"}) {
    const int path_index = d.paths.index(sorts::PathKind::kArrival, r08, d.airport.entry_index(entry));
    ASSERT_GE(path_index, 0) << entry;
    const sorts::ReferencePath& path = d.paths.path(path_index);
    sorts::PathReferenceModel model(d.paths);
    model.set_agent_path(7, path_index);
    sorts::AgentKey key;
    key.id = 7;
    key.goal_runway = r08;
    sorts::SuccessorTrajectories succ;
    Eigen::ArrayXd p(d.library.size());
    // A few points along the first half of the path (entry legs and downwind).
    for (double f : {0.15, 0.3, 0.45}) {
      const sorts::Pose start = pose_on(path, f * path.length());
      d.library.place_all(start, succ);
      model.distribution(key, start, succ, p);
      ASSERT_NEAR(p.sum(), 1.0, 1e-9);
      ASSERT_TRUE((p >= 0.0).all());
      // "Follows the path": every sample within 150 m of the path walked in step.
      double follow_mass = 0.0;
      int best = 0;
      p.maxCoeff(&best);
      for (int i = 0; i < d.library.size(); ++i) {
        if (sorts::mean_aligned_distance(path, succ, i) < 150.0) follow_mass += p(i);
      }
      EXPECT_GT(follow_mass, 0.5) << entry << " at " << f;
      EXPECT_LT(sorts::mean_aligned_distance(path, succ, best), 60.0) << entry << " at " << f;
      // A hard turn away from the path is much less likely than the best.
      const auto& spec = d.library.spec(best);
      const int hard_left = d.library.id(spec.airspeed_index, d.library.config().banks.size() - 1,
                                         spec.vertical_rate_index);
      const int hard_right = d.library.id(spec.airspeed_index, 0, spec.vertical_rate_index);
      EXPECT_LT(std::min(p(hard_left), p(hard_right)), 0.1 * p(best)) << entry << " at " << f;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 9);
}

TEST(PathReferenceModel, FlyingThePathBackwardsIsUnlikely) {
  const Defaults& d = defaults();
  const int r08 = d.airport.runway_index("08");
  const int idx = d.paths.index(sorts::PathKind::kArrival, r08, d.airport.entry_index("W"));
  sorts::PathReferenceModel model(d.paths);
  model.set_agent_path(1, idx);
  sorts::AgentKey key;
  key.id = 1;
  key.goal_runway = r08;
  sorts::Pose start = pose_on(d.paths.path(idx), 0.3 * d.paths.path(idx).length());
  sorts::SuccessorTrajectories succ;
  Eigen::ArrayXd forward(d.library.size()), backward(d.library.size());
  d.library.place_all(start, succ);
  model.distribution(key, start, succ, forward);
  start.heading += kPi;
  d.library.place_all(start, succ);
  model.distribution(key, start, succ, backward);
  // Facing along the path, the best primitive goes straight on; facing
  // backwards, the mass moves to turning primitives (|bank| >= 15 deg).
  auto turning_mass = [&](const Eigen::ArrayXd& p) {
    double m = 0.0;
    for (int i = 0; i < d.library.size(); ++i) {
      if (std::abs(d.library.spec(i).bank) >= sorts::units::deg(14.0)) m += p(i);
    }
    return m;
  };
  EXPECT_GT(turning_mass(backward), turning_mass(forward) + 0.2);
}

TEST(PathReferenceModel, UnassignedAgentsFollowTheNearestArrivalPathOfTheirRunway) {
  const Defaults& d = defaults();
  sorts::PathReferenceModel model(d.paths);
  const int r26 = d.airport.runway_index("26");
  const int idx = d.paths.index(sorts::PathKind::kArrival, r26, d.airport.entry_index("NE"));
  const sorts::ReferencePath& path = d.paths.path(idx);
  sorts::AgentKey key;
  key.id = 42;
  key.goal_runway = r26;
  // At the start of the NE arrival (on the ring, far from the others).
  const int found = model.path_for(key, path.at(0.0));
  ASSERT_GE(found, 0);
  EXPECT_EQ(d.paths.path(found).kind, sorts::PathKind::kArrival);
  EXPECT_EQ(d.paths.path(found).runway, r26);
  EXPECT_LT(sorts::distance_to_path(d.paths.path(found), path.at(0.0)), 1.0);
  // An assignment wins over the nearest path.
  const int other = d.paths.index(sorts::PathKind::kArrival, r26, d.airport.entry_index("SW"));
  model.set_agent_path(42, other);
  EXPECT_EQ(model.path_for(key, path.at(0.0)), other);
}

TEST(PathReferenceModel, BadInputThrowsClearly) {
  const Defaults& d = defaults();
  EXPECT_THROW(sorts::PathReferenceModel(d.paths, 0.0), std::invalid_argument);
  EXPECT_THROW(sorts::PathReferenceModel(d.paths, std::nan("")), std::invalid_argument);
  sorts::PathReferenceModel model(d.paths);
  EXPECT_THROW(model.set_agent_path(1, d.paths.size()), std::out_of_range);
  sorts::AgentKey key;
  key.id = 3;
  key.goal_runway = 99;  // no such runway: no path
  sorts::Pose start;
  start.position = {0.0, 0.0, 700.0};
  sorts::SuccessorTrajectories succ;
  d.library.place_all(start, succ);
  Eigen::ArrayXd p(d.library.size());
  try {
    model.distribution(key, start, succ, p);
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("aircraft 3"), std::string::npos);
  }
}

// The runway's pattern circuit: a closed rectangle from the threshold,
// downwind on the pattern side at pattern altitude, and a final that the
// stabilised-approach landing accepts all the way from the base turn.
TEST(PatternCircuit, IsTheRectangularPatternWithAStabilisedFinal) {
  const Defaults& d = defaults();
  for (int r = 0; r < static_cast<int>(d.airport.runways.size()); ++r) {
    const sorts::ReferencePath c = sorts::pattern_circuit(d.airport, r);
    const sorts::Runway& rwy = d.airport.runways[static_cast<size_t>(r)];
    EXPECT_LT((c.points.col(0).head<2>() - rwy.threshold).norm(), 1e-9);
    EXPECT_LT((c.points.col(c.size() - 1).head<2>() - rwy.threshold).norm(), 1e-9);
    // Abeam midfield on the pattern side: the downwind, at pattern altitude.
    const Eigen::Vector2d abeam = rwy.threshold + 0.5 * rwy.length * rwy.direction() +
                                  d.airport.pattern.downwind_offset * rwy.pattern_normal();
    const sorts::PathProjection on_downwind = sorts::closest_point(c, {abeam.x(), abeam.y(), d.airport.pattern_altitude_msl()});
    EXPECT_LT(on_downwind.distance, 1.0);
    // Its final, flown at 80 kt (1 Hz samples) and on across the threshold,
    // lands after an established run from the base turn.
    sorts::ApproachProgress progress;
    int landed = -1;
    const double step = sorts::units::knots(80);
    const int n = static_cast<int>(c.length() / step) + 2;
    for (int k = 0; k < n && landed < 0; ++k) {
      const double s = k * step;
      const Eigen::Vector3d p = s <= c.length() ? c.at(s)
                                                : c.at(c.length()) + Eigen::Vector3d((s - c.length()) * rwy.direction().x(),
                                                                                     (s - c.length()) * rwy.direction().y(), 0.0);
      const Eigen::Vector3d q = s + 1.0 <= c.length() ? c.at(s + 1.0) : p + Eigen::Vector3d(rwy.direction().x(), rwy.direction().y(), 0.0);
      const double course = std::atan2(q.y() - p.y(), q.x() - p.x());
      if (sorts::advance_approach(d.airport, r, progress, p, course, (q.z() - p.z()) * step)) landed = k;
    }
    EXPECT_GE(landed, 0) << rwy.name;
    EXPECT_GT(progress.established_since, d.airport.pattern.base_extension - 200.0) << rwy.name;
  }
  EXPECT_THROW(sorts::pattern_circuit(d.airport, 9), std::out_of_range);
}

// Past the end of its arrival path without having landed (over the runway
// after a missed landing), an aircraft is led around the pattern: with the
// circuit its most likely primitive climbs along the runway heading; the
// arrival path alone would turn it back to the path's last point.
TEST(PathReferenceModel, AMissedLandingIsLedAroundTheCircuit) {
  const Defaults& d = defaults();
  const int r26 = d.airport.runway_index("26");
  const int idx = d.paths.index(sorts::PathKind::kArrival, r26, d.airport.entry_index("SW"));
  ASSERT_GE(idx, 0);
  sorts::PathReferenceModel phased(d.paths, d.airport), plain(d.paths);
  phased.set_agent_path(3, idx);
  plain.set_agent_path(3, idx);
  sorts::AgentKey key;
  key.id = 3;
  key.goal_runway = r26;
  // 600 m past the 26 threshold, westbound at 60 m above the runway.
  sorts::Pose start;
  start.position = {870.0, 0.0, d.airport.field_elevation + 60.0};
  start.heading = kPi;
  EXPECT_EQ(phased.guiding_path(key, start.position)->direction, -1);  // the circuit
  EXPECT_EQ(plain.guiding_path(key, start.position), &d.paths.path(idx));
  sorts::SuccessorTrajectories succ;
  d.library.place_all(start, succ);
  Eigen::ArrayXd p(d.library.size()), q(d.library.size());
  phased.distribution(key, start, succ, p);
  plain.distribution(key, start, succ, q);
  int best = 0, best_plain = 0;
  p.maxCoeff(&best);
  q.maxCoeff(&best_plain);
  EXPECT_GT(d.library.spec(best).vertical_rate, 0.0);            // climbing out
  EXPECT_LT(std::abs(d.library.spec(best).bank), 0.05);          // on the runway heading
  EXPECT_GT(std::abs(d.library.spec(best_plain).bank), 0.2);     // turning back
  // Far out, on its entry, the arrival path guides as before.
  const sorts::Pose far = pose_on(d.paths.path(idx), 0.2 * d.paths.path(idx).length());
  EXPECT_EQ(phased.guiding_path(key, far.position), &d.paths.path(idx));
  EXPECT_THROW(phased.set_vertical_weight(0.0), std::invalid_argument);
  EXPECT_THROW(sorts::PathReferenceModel(d.paths, d.airport, 100.0, -1.0), std::invalid_argument);
}

// On short final the circuit leads on over the runway (it is a loop), so the
// primitive p_r likes best from inside 700 m, on the glide path, flies on down
// the centreline: wings level when lined up, a gentle correction (at most 7
// deg of bank) from 30 m or 8 deg off. Held at the threshold point (the
// circuit as an open path, as before #14's fix), p_r's walk waited there, and
// from 150 m out and 30 m off it liked best a steep turn back towards that
// point: aircraft broke their established run on short final and went round.
TEST(PatternCircuit, OnShortFinalItLeadsOnDownTheRunway) {
  const Defaults& d = defaults();
  const int r26 = d.airport.runway_index("26");
  const sorts::Runway& rwy = d.airport.runways[static_cast<size_t>(r26)];
  const sorts::ReferencePath loop = sorts::pattern_circuit(d.airport, r26);
  ASSERT_TRUE(loop.closed);
  Eigen::Matrix3Xd pts = loop.points;
  pts(2, pts.cols() - 1) += 0.01;  // 1 cm: an open path ending at the threshold
  const auto held = sorts::ReferencePath::from_points(loop.kind, loop.runway, loop.direction, pts);
  ASSERT_FALSE(held.closed);
  const double course = std::atan2(rwy.direction().y(), rwy.direction().x());
  const double w = sorts::PathReferenceModel::kPilotVerticalWeight;
  auto best_of = [&](const sorts::ReferencePath& path, double along, double cross, double course_error_deg) {
    sorts::Pose s;
    const Eigen::Vector2d p = rwy.threshold - along * rwy.direction() + cross * rwy.pattern_normal();
    s.position = {p.x(), p.y(), d.airport.field_elevation + 30.0 + along * std::tan(d.airport.landing.glide_path)};
    s.heading = course + course_error_deg * kPi / 180.0;
    sorts::SuccessorTrajectories fan;
    d.library.place_all(s, fan);
    Eigen::ArrayXd dist(d.library.size());
    sorts::mean_aligned_distances(path, fan, dist, w);
    int best = 0;
    dist.minCoeff(&best);
    return d.library.spec(best);
  };
  const double deg = kPi / 180.0;
  for (double along : {700.0, 500.0, 300.0, 150.0}) {
    EXPECT_LT(std::abs(best_of(loop, along, 0.0, 0.0).bank), 0.1 * deg) << along << " m out";
    for (double cross : {0.0, 30.0, -30.0}) {
      for (double ce : {0.0, 8.0, -8.0}) {
        EXPECT_LT(std::abs(best_of(loop, along, cross, ce).bank), 7.5 * deg) << along << " m out, " << cross << " m off, " << ce << " deg";
      }
    }
  }
  EXPECT_GT(std::abs(best_of(held, 150.0, 30.0, 0.0).bank), 14.0 * deg);
}

// While the circuit guides, p_r scores each primitive as it is flown: for the
// decision period (10 s), then rolled out wings level. 785 m out, 89 m to the
// right of the centreline of 26 and parallel to it, the aircraft must be in
// the funnel (50 m) by 402 m out: whole 20 s primitives make the gentle 2 deg
// bank (on the centreline at their end) the best, the one that gets there too
// late once only 10 s of it are flown; rolled out, p_r prefers the firm 7 deg
// correction. Away from the runway (the arrival path guides) the roll-out
// changes nothing.
TEST(PathReferenceModel, NearTheRunwayPrimitivesAreScoredAsFlownThenRolledOut) {
  const Final26 f;
  ASSERT_GE(f.path, 0);
  sorts::PathReferenceModel whole = f.model(), flown = f.model();
  flown.set_circuit_rollout(sorts::PathReferenceModel::kPilotCircuitRollout);
  EXPECT_DOUBLE_EQ(flown.circuit_rollout(), 10.0);
  EXPECT_DOUBLE_EQ(whole.circuit_rollout(), 0.0);  // the model's default: whole primitives
  auto best_bank_deg = [&](const sorts::PathReferenceModel& m, const sorts::Pose& s) {
    int best = 0;
    f.p_r(m, s).maxCoeff(&best);
    return f.d.library.spec(best).bank * 180.0 / kPi;
  };
  const sorts::Pose s = f.pose(785.0, -89.0, 74.0);
  ASSERT_EQ(flown.guiding_path(f.key, s.position)->direction, -1);  // the circuit
  EXPECT_NEAR(best_bank_deg(whole, s), 2.0, 0.1);  // left, towards the centreline
  EXPECT_NEAR(best_bank_deg(flown, s), 7.0, 0.1);
  // On the arrival path far out: the same distribution either way.
  const sorts::Pose far = pose_on(f.d.paths.path(f.path), 0.3 * f.d.paths.path(f.path).length());
  ASSERT_EQ(flown.guiding_path(f.key, far.position), &f.d.paths.path(f.path));
  EXPECT_LT((f.p_r(whole, far) - f.p_r(flown, far)).abs().maxCoeff(), 1e-15);
  EXPECT_THROW(whole.set_circuit_rollout(-1.0), std::invalid_argument);
  EXPECT_THROW(whole.set_circuit_rollout(std::nan("")), std::invalid_argument);
}

// On final (within 250 m of the circuit's straight final) p_r's kernel is the
// final temperature; on base, before the turn onto final, the circuit's.
TEST(PathReferenceModel, OnFinalTheKernelIsSharper) {
  const Final26 f;
  ASSERT_GE(f.path, 0);
  sorts::PathReferenceModel plain = f.model(), sharp = f.model();
  EXPECT_DOUBLE_EQ(plain.final_temperature(), plain.circuit_temperature());  // unset: the circuit's
  sharp.set_final_temperature(25.0);
  EXPECT_DOUBLE_EQ(sharp.final_temperature(), 25.0);
  const sorts::Pose on_final = f.pose(1000.0, 40.0, 30.0 + 1000.0 * std::tan(f.d.airport.landing.glide_path));
  const Eigen::Vector2d b = f.rwy.threshold - 2100.0 * f.rwy.direction() + 900.0 * f.rwy.pattern_normal();
  sorts::Pose on_base;
  on_base.position = {b.x(), b.y(), f.d.airport.field_elevation + 200.0};
  on_base.heading = std::atan2(-f.rwy.pattern_normal().y(), -f.rwy.pattern_normal().x());  // towards the centreline
  ASSERT_EQ(sharp.guiding_path(f.key, on_base.position)->direction, -1);  // the circuit guides both
  ASSERT_EQ(sharp.guiding_path(f.key, on_final.position)->direction, -1);
  const Eigen::ArrayXd a = f.p_r(plain, on_final), c = f.p_r(sharp, on_final);
  int best = 0;
  a.maxCoeff(&best);
  EXPECT_GT(c(best), 1.5 * a(best));  // the same best primitive, far likelier
  EXPECT_LT((f.p_r(plain, on_base) - f.p_r(sharp, on_base)).abs().maxCoeff(), 1e-15);
  EXPECT_THROW(sharp.set_final_temperature(0.0), std::invalid_argument);
}

namespace {

struct CaptureFlight {
  int decisions = -1;  // until the landing; -1: none
  int passes = 0;      // crossings of the threshold before it that did not land
  std::string flown;   // each decision: primitive, then along / cross / height / course error at its end
};

// A SoRTS aircraft alone, flown closed loop by the planner with the real
// evaluators (cost map, reference paths with the pilot settings the planner
// node uses) and the analytic stand-in for p_theta: decisions every 10 s,
// each flown as the simulator flies it (its primitive for 10 s).
CaptureFlight fly_to_runway_26(const sorts::PlannerConfig& config, const sorts::Pose& start, double airspeed,
                               int max_decisions) {
  const Final26 f;
  const sorts::CostMapValueModel value(f.d.cost_map);
  sorts::PathReferenceModel reference = f.model();
  reference.set_circuit_rollout(sorts::PathReferenceModel::kPilotCircuitRollout);
  reference.set_final_temperature(sorts::PathReferenceModel::kPilotFinalTemperature);
  sorts::standin::AnalyticIntentModel intent(f.d.library, f.d.airport);
  sorts::MctsPlanner planner(config, f.d.library, f.d.airport, value, reference, intent);
  sorts::AgentInput a;
  a.id = f.key.id;
  a.is_ego = true;
  a.goal_runway = f.runway;
  a.pose = start;
  a.airspeed = airspeed;
  const Eigen::Vector3d v(airspeed * std::cos(start.heading), airspeed * std::sin(start.heading), 0.0);
  for (int k = 10; k >= 0; --k) a.history.push_back(start.position - k * v);
  sorts::Situation s;
  s.agents.push_back(a);
  sorts::ApproachProgress approach;
  CaptureFlight out;
  std::ostringstream flown;
  for (int n = 0; n < max_decisions; ++n) {
    const sorts::Decision d = planner.plan(s);
    if (d.primitive < 0) break;
    sorts::AgentInput& ego = s.agents[0];
    const sorts::Pose from = ego.pose;
    const double rate = f.d.library.spec(d.primitive).vertical_rate;
    for (int k = 1; k <= 10; ++k) {
      const sorts::Pose p = sorts::primitive_pose_at(f.d.library, d.primitive, from, k);
      ego.history.push_back(p.position);
      const double before = approach.last_along;
      if (sorts::advance_approach(f.d.airport, f.runway, approach, p.position, p.heading, rate)) {
        out.decisions = n + 1;
        out.flown = flown.str();
        return out;
      }
      if (before > 0.0 && approach.last_along <= 0.0) ++out.passes;
    }
    while (ego.history.size() > 30) ego.history.erase(ego.history.begin());
    ego.pose = sorts::primitive_pose_at(f.d.library, d.primitive, from, 10.0);
    ego.airspeed = f.d.library.spec(d.primitive).airspeed;
    ego.vertical_rate = rate;
    s.time += 10.0;
    const sorts::FinalCoordinates c = sorts::final_coordinates(f.d.airport, f.runway, ego.pose.position, ego.pose.heading);
    flown << "  p" << d.primitive << " (bank " << sorts::units::to_deg(f.d.library.spec(d.primitive).bank)
          << "): along " << c.along << " cross " << c.cross << " height " << c.height << " course error "
          << sorts::units::to_deg(c.course_error) << "\n";
  }
  out.flown = flown.str();
  return out;
}

}  // namespace

// root_move: as_flown, with the real evaluators. Aircraft 1.1-1.8 km out
// on runway 26's final, 100-150 m to either side of the centreline, up to 30
// deg off the runway heading, 20 m above the glide path at 60 kt: where SoRTS
// aircraft turned onto final late or early and went round (in the M = 4
// table's episode 2 for 20 minutes). "Bank for 10 s, then straight" lines up
// from most of them, but a tree of whole 20 s moves cannot say it (15 deg for
// 20 s at 60 kt turns 98 deg, 7 deg 44 deg, both still turning at the end),
// so such a tree more often chooses between moves that all miss the landing
// funnel. Flown for 60 s each, with the first move as flown nine in ten of
// them land, none after passing over the threshold first, and more than with
// whole first moves (75 against 67 of the 80 when measured).
TEST(MctsPlanner, AFirstMoveAsFlownLinesUpOnFinalsThatWholeMovesMiss) {
  const Final26 f;
  int landed[2] = {0, 0}, went_round[2] = {0, 0}, cases = 0;
  std::ostringstream missed;
  for (double along : {1100.0, 1300.0, 1500.0, 1800.0}) {
    for (double cross : {-150.0, -100.0, 100.0, 150.0}) {
      for (double course : {-30.0, -10.0, 0.0, 10.0, 30.0}) {
        sorts::Pose start = f.pose(along, cross, along * std::tan(sorts::units::deg(3.0)) + 20.0);
        start.heading = f.course + sorts::units::deg(course);
        ++cases;
        for (int as_flown = 1; as_flown >= 0; --as_flown) {
          sorts::PlannerConfig c;
          c.root_move = as_flown ? sorts::RootMove::kAsFlown : sorts::RootMove::kWhole;
          const CaptureFlight flight = fly_to_runway_26(c, start, sorts::units::knots(60), 6);
          landed[as_flown] += flight.decisions > 0;
          went_round[as_flown] += flight.decisions > 0 && flight.passes > 0;
          if (as_flown && flight.decisions < 0) {
            missed << "  " << along << " m out, " << cross << " m, " << course << " deg:\n" << flight.flown;
          }
        }
      }
    }
  }
  std::cout << "landed from " << landed[1] << " of " << cases << " as flown, " << landed[0] << " with whole moves\n";
  EXPECT_GE(landed[1], 9 * cases / 10) << "as flown missed:\n" << missed.str();
  EXPECT_GT(landed[1], landed[0]);
  EXPECT_EQ(went_round[1], 0) << "landings after a pass over the threshold";
}
