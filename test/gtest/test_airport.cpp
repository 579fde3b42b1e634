// The airport model loaded from config/airport.yaml, and its geometry.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sorts/config_yaml.h"
#include "sorts/units.h"

namespace u = sorts::units;

namespace {
const std::string kSourceDir = SORTS_SOURCE_DIR;
sorts::Airport kbtp() { return sorts::load_airport(kSourceDir + "/config/airport.yaml"); }
}  // namespace

TEST(Airport, LoadsKbtpFromTheSharedConfig) {
  const sorts::Airport a = kbtp();
  EXPECT_EQ(a.name, "KBTP");
  ASSERT_EQ(a.runways.size(), 2u);
  EXPECT_EQ(a.runways[a.runway_index("08")].threshold, Eigen::Vector2d(0.0, 0.0));
  EXPECT_NEAR(a.runways[a.runway_index("26")].threshold.x(), 1470.0, 1e-9);
  EXPECT_NEAR(a.runways[a.runway_index("26")].landing_heading, u::kPi, 1e-12);
  EXPECT_EQ(a.runway_index("17"), -1);
  EXPECT_EQ(a.entry_directions.size(), 8u);
  EXPECT_NEAR(a.entry_directions[a.entry_index("N")].bearing, u::kPi / 2.0, 1e-12);
  EXPECT_NEAR(a.pattern_altitude_msl(), 380.0 + 304.8, 1e-9);
}

TEST(Airport, GoalRegionNeedsPositionAltitudeAndAlignment) {
  const sorts::Airport a = kbtp();
  const int r08 = a.runway_index("08"), r26 = a.runway_index("26");
  const double field = a.field_elevation;
  // One km out on the extended centreline of 08, 100 m up, heading down the runway.
  EXPECT_TRUE(a.in_goal(r08, {-1000.0, 0.0, field + 100.0}, 0.0));
  EXPECT_FALSE(a.in_goal(r08, {-1000.0, 0.0, field + 100.0}, u::kPi));        // wrong way
  EXPECT_FALSE(a.in_goal(r08, {-1000.0, 0.0, field + 100.0}, u::deg(45.0)));  // not aligned
  EXPECT_FALSE(a.in_goal(r08, {-1000.0, 0.0, field + 400.0}, 0.0));           // too high
  EXPECT_FALSE(a.in_goal(r08, {-1000.0, 500.0, field + 100.0}, 0.0));         // off the centreline
  EXPECT_FALSE(a.in_goal(r08, {-3000.0, 0.0, field + 100.0}, 0.0));           // too far out
  EXPECT_FALSE(a.in_goal(r26, {-1000.0, 0.0, field + 100.0}, 0.0));           // other runway
  // Runway 26's final lies east of its threshold.
  EXPECT_TRUE(a.in_goal(r26, {2470.0, 50.0, field + 80.0}, u::kPi - 0.1));
  EXPECT_THROW(a.in_goal(5, {0.0, 0.0, field}, 0.0), std::out_of_range);
}

TEST(Airport, TheRunwayStripIsSharedWithItsReciprocal) {
  const sorts::Airport a = kbtp();
  const int r08 = a.runway_index("08"), r26 = a.runway_index("26");
  EXPECT_GT(a.runway_use.occupancy, 0.0);
  for (int r : {r08, r26}) {
    EXPECT_TRUE(a.on_runway(r, {700.0, 20.0}));      // midfield, near the centreline
    EXPECT_TRUE(a.on_runway(r, {1500.0, -50.0}));    // just past the 26 threshold, inside the margin
    EXPECT_FALSE(a.on_runway(r, {700.0, 100.0}));    // beside the runway
    EXPECT_FALSE(a.on_runway(r, {-300.0, 0.0}));     // on 08's final
  }
  EXPECT_TRUE(a.same_strip(r08, r26));
  EXPECT_TRUE(a.same_strip(r26, r26));
  EXPECT_THROW(a.on_runway(7, {0.0, 0.0}), std::out_of_range);
  EXPECT_THROW(a.same_strip(r08, -1), std::out_of_range);
}

TEST(Airport, ABadRunwayIndexIsAnErrorThatNamesItsCaller) {
  const sorts::Airport a = kbtp();
  EXPECT_EQ(&a.runway(1, "test"), &a.runways[1]);
  try {
    a.runway(2, "field crossing");
    FAIL() << "runway 2 of 2 accepted";
  } catch (const std::out_of_range& e) {
    EXPECT_EQ(std::string(e.what()), "field crossing: runway index 2 out of range (KBTP has 2)");
  }
}

TEST(Airport, RingAndBoundary) {
  const sorts::Airport a = kbtp();
  for (const auto& entry : a.entry_directions) {
    const Eigen::Vector2d p = a.spawn_point(entry.bearing);
    EXPECT_NEAR((p - a.reference_point).norm(), 10000.0, 1e-6);
    EXPECT_FALSE(a.outside_boundary({p.x(), p.y(), 700.0}));
  }
  EXPECT_TRUE(a.outside_boundary({a.reference_point.x() + 12100.0, 0.0, 700.0}));
}

TEST(Airport, LeftTrafficPatternsLieOnTheLeftOfEachLandingDirection) {
  const sorts::Airport a = kbtp();
  // Landing 08 (towards +x) with left traffic: the pattern is north (+y); 26: south.
  const sorts::PatternLegs p08 = a.pattern_legs(a.runway_index("08"));
  const sorts::PatternLegs p26 = a.pattern_legs(a.runway_index("26"));
  EXPECT_NEAR(p08.downwind_entry.y(), 1400.0, 1e-9);
  EXPECT_NEAR(p26.downwind_entry.y(), -1400.0, 1e-9);
  EXPECT_NEAR(p08.downwind_entry.x(), 735.0, 1e-9);
  // Base turn past the threshold, final on the centreline at least min_final long.
  EXPECT_LT(p08.base_start.x(), 0.0);
  EXPECT_GT(p26.base_start.x(), 1470.0);
  EXPECT_NEAR(p08.final_start.y(), 0.0, 1e-9);
  EXPECT_GE((p08.final_start - p08.threshold).norm(), a.pattern.min_final);
  // The 45-degree entry arrives from outside the pattern.
  EXPECT_GT(p08.entry_start.y(), p08.downwind_entry.y());
  const Eigen::Vector2d leg = p08.downwind_entry - p08.entry_start;
  const Eigen::Vector2d downwind = p08.base_start - p08.crosswind_end;
  const double angle = std::acos(leg.normalized().dot(downwind.normalized()));
  EXPECT_NEAR(u::to_deg(angle), 45.0, 1e-9);
}

TEST(Airport, MalformedConfigNamesTheSourceAndKey) {
  try {
    sorts::airport_from_yaml("airport:\n  name: X\n  field_elevation_m: abc\n", "bad.yaml");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("field_elevation_m"), std::string::npos) << what;
  }
  EXPECT_THROW(sorts::airport_from_yaml("[1, 2", "broken.yaml"), std::runtime_error);
  EXPECT_THROW(sorts::load_airport("/nonexistent/airport.yaml"), std::runtime_error);
}

// The runway in use: the one most nearly into a wind of 5 kt or more (JO
// 7110.65 3-5-1, AC 90-66C), the calm-wind runway below that.
TEST(Airport, TheRunwayInUseIsTheHeadwindRunwayOutsideCalmAir) {
  namespace u = sorts::units;
  const sorts::Airport a = kbtp();
  const int r08 = a.runway_index("08"), r26 = a.runway_index("26");
  EXPECT_NEAR(a.runway_use.calm_wind, u::knots(5.0), 1e-9);
  // Calm air, and a 4 kt tailwind on the calm runway: the calm-wind runway stays.
  for (int calm : {r08, r26}) {
    EXPECT_EQ(a.runway_in_use(Eigen::Vector2d::Zero(), calm), calm);
    const sorts::Runway& rc = a.runways[static_cast<size_t>(calm)];
    EXPECT_EQ(a.runway_in_use(u::knots(4.0) * rc.direction(), calm), calm);
  }
  // 10 kt from 260 (air moving towards 080: +x, 10 deg north): 26 has the headwind.
  const Eigen::Vector2d from260 = u::knots(10.0) * Eigen::Vector2d(std::cos(u::deg(10.0)), std::sin(u::deg(10.0)));
  EXPECT_GT(a.runways[static_cast<size_t>(r26)].headwind(from260), u::knots(9.8));
  EXPECT_EQ(a.runway_in_use(from260, r08), r26);
  EXPECT_EQ(a.runway_in_use(from260, r26), r26);
  // 10 kt from 080: 08. A direct crosswind from the north (tie) keeps neither preference but the lower index.
  EXPECT_EQ(a.runway_in_use(-from260, r26), r08);
  EXPECT_EQ(a.runway_in_use(Eigen::Vector2d(1e-3, -u::knots(12.0)), r08), r26);
  // Bad input: a clear error, not a runway.
  EXPECT_THROW(a.runway_in_use(Eigen::Vector2d(std::nan(""), 0.0), r26), std::invalid_argument);
  EXPECT_THROW(a.runway_in_use(Eigen::Vector2d::Zero(), 7), std::out_of_range);
}
