// The real evaluators on the committed default artefacts: v(s) from
// config/cost_map.bin and p_r from config/reference_paths.csv.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sorts/config_yaml.h"
#include "sorts/landing.h"
#include "sorts/models.h"
#include "sorts/pattern_circuit.h"
#include "sorts/units.h"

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
