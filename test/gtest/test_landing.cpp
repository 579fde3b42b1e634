// The stabilised-approach landing (sorts/landing.h): real pilots' arrivals
// land by it, cut-ins do not.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sorts/airport.h"
#include "sorts/config_yaml.h"
#include "sorts/landing.h"
#include "sorts/units.h"

namespace u = sorts::units;

namespace {

const std::string kSourceDir = SORTS_SOURCE_DIR;
sorts::Airport kbtp() { return sorts::load_airport(kSourceDir + "/config/airport.yaml"); }

// Landing index of a 1 Hz track (3 x N, map frame), with its course and
// rate of climb from the track itself, as for a recorded track.
int landing_of(const sorts::Airport& a, int runway, const Eigen::Matrix3Xd& track,
               sorts::ApproachProgress* progress = nullptr) {
  Eigen::VectorXd course, climb;
  sorts::track_course_and_climb(track, 1.0, course, climb);
  return sorts::first_landing(a, runway, track, course, climb, progress);
}

// A 1 Hz track through the given (along, cross, height) points of runway 26's
// final-approach frame, flown at `speed` m/s along straight segments.
Eigen::Matrix3Xd through(const sorts::Airport& a, const std::vector<Eigen::Vector3d>& legs, double speed = 45.0) {
  const sorts::Runway& rwy = a.runways[static_cast<size_t>(a.runway_index("26"))];
  const Eigen::Vector2d d = rwy.direction(), left(-d.y(), d.x());
  auto to_map = [&](const Eigen::Vector3d& f) {
    const Eigen::Vector2d xy = rwy.threshold - f.x() * d + f.y() * left;
    return Eigen::Vector3d(xy.x(), xy.y(), a.field_elevation + f.z());
  };
  std::vector<Eigen::Vector3d> pts{to_map(legs.front())};
  double carry = 0.0;  // distance flown into the current leg
  for (size_t i = 1; i < legs.size(); ++i) {
    const Eigen::Vector3d p = to_map(legs[i - 1]), q = to_map(legs[i]);
    const double len = (q - p).head<2>().norm();
    for (double s = speed - carry; s <= len; s += speed) pts.push_back(p + (q - p) * (s / len));
    carry = std::fmod(len - (speed - carry), speed);
  }
  Eigen::Matrix3Xd out(3, pts.size());
  for (size_t k = 0; k < pts.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = pts[k];
  return out;
}

double glide(double along) { return along * std::tan(u::deg(3.0)); }

}  // namespace

TEST(Landing, AStraightInOnTheGlidePathLandsAtTheThreshold) {
  const sorts::Airport a = kbtp();
  const int r26 = a.runway_index("26");
  const Eigen::Matrix3Xd track = through(a, {{4000.0, 0.0, glide(4000.0)}, {0.0, 0.0, 0.0}, {-500.0, 0.0, 0.0}});
  sorts::ApproachProgress p;
  const int k = landing_of(a, r26, track, &p);
  ASSERT_GE(k, 1);
  // The landing is the first sample at or past the gate, the one before it is still short of it.
  EXPECT_LE(sorts::final_coordinates(a, r26, track.col(k), u::kPi).along, 0.0);
  EXPECT_GT(sorts::final_coordinates(a, r26, track.col(k - 1), u::kPi).along, 0.0);
  EXPECT_GT(p.established_since, 3800.0);
  // The other runway's threshold is never crossed that way.
  EXPECT_EQ(landing_of(a, a.runway_index("08"), track), -1);
}

TEST(Landing, CutInsDoNotLand) {
  const sorts::Airport a = kbtp();
  const int r26 = a.runway_index("26");
  // A 30 deg intercept joining the centreline 400 m out, on the glide path.
  const double off = 1500.0 * std::tan(u::deg(30.0));
  EXPECT_EQ(landing_of(a, r26, through(a, {{1900.0, off, glide(1900.0)}, {400.0, 0.0, glide(400.0)},
                                          {-300.0, 0.0, 0.0}})), -1);
  // A base leg turned onto final over the threshold.
  EXPECT_EQ(landing_of(a, r26, through(a, {{0.0, 2000.0, 150.0}, {0.0, 0.0, 20.0}, {-300.0, 0.0, 0.0}})), -1);
  // A pass 250 m above the field along the centreline (inside the old goal box).
  EXPECT_EQ(landing_of(a, r26, through(a, {{5000.0, 0.0, 250.0}, {-300.0, 0.0, 250.0}})), -1);
  // A final of 300 m: aligned, on the glide path, but too short.
  EXPECT_EQ(landing_of(a, r26, through(a, {{300.0, 1500.0, glide(300.0) + 30.0}, {300.0, 0.0, glide(300.0)},
                                          {-300.0, 0.0, 0.0}})), -1);
  // The same with a final of 600 m lands: what fails above is the length.
  EXPECT_GE(landing_of(a, r26, through(a, {{600.0, 1500.0, glide(600.0) + 30.0}, {600.0, 0.0, glide(600.0)},
                                          {-300.0, 0.0, 0.0}})), 0);
  // Climbing away along the centreline (a go-around) does not land.
  EXPECT_EQ(landing_of(a, r26, through(a, {{3000.0, 0.0, glide(3000.0)}, {1000.0, 0.0, glide(1000.0)},
                                          {-300.0, 0.0, glide(1000.0) + 100.0}})), -1);
}

TEST(Landing, ABreakRestartsTheRunAndNaNNeverLands) {
  const sorts::Airport a = kbtp();
  const int r26 = a.runway_index("26");
  const sorts::Runway& rwy = a.runways[static_cast<size_t>(r26)];
  auto at = [&](double along, double cross) {
    const Eigen::Vector2d d = rwy.direction();
    const Eigen::Vector2d xy = rwy.threshold - along * d + cross * Eigen::Vector2d(-d.y(), d.x());
    return Eigen::Vector3d(xy.x(), xy.y(), a.field_elevation + glide(std::max(along, 0.0)));
  };
  sorts::ApproachProgress p;
  for (double s = 2000.0; s > 300.0; s -= 45.0) EXPECT_FALSE(sorts::advance_approach(a, r26, p, at(s, 0.0), u::kPi, -2.0));
  EXPECT_NEAR(p.established_since, 2000.0, 1e-9);
  // 200 m off the centreline at 260 m out: the run breaks ...
  EXPECT_FALSE(sorts::advance_approach(a, r26, p, at(260.0, 200.0), u::kPi, -2.0));
  EXPECT_FALSE(p.established());
  EXPECT_EQ(p.established_length(), 0.0);
  // ... and restarts short of 402 m: crossing the gate does not land.
  EXPECT_FALSE(sorts::advance_approach(a, r26, p, at(220.0, 0.0), u::kPi, -2.0));
  EXPECT_NEAR(p.established_length(), 0.0, 1e-9);
  EXPECT_FALSE(sorts::advance_approach(a, r26, p, at(-20.0, 0.0), u::kPi, -2.0));
  EXPECT_NEAR(p.established_length(), 240.0, 1e-9);
  // NaN breaks a run too, and never lands.
  sorts::ApproachProgress q;
  for (double s = 2000.0; s > 0.0; s -= 45.0) sorts::advance_approach(a, r26, q, at(s, 0.0), u::kPi, -2.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(sorts::advance_approach(a, r26, q, Eigen::Vector3d(nan, 0.0, 400.0), u::kPi, -2.0));
  EXPECT_FALSE(q.established());
  EXPECT_THROW(sorts::final_coordinates(a, 7, at(0.0, 0.0), 0.0), std::out_of_range);
}

TEST(Landing, BadCriteriaAreRefusedWithTheirKey) {
  std::ifstream in(kSourceDir + "/config/airport.yaml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string good = text.str();
  auto with = [&](const std::string& key, const std::string& value) {
    const size_t at = good.find(key + ":");
    const size_t end = good.find('#', at);
    return good.substr(0, at) + key + ": " + value + "   " + good.substr(end);
  };
  EXPECT_NO_THROW(sorts::airport_from_yaml(good, "airport.yaml"));
  for (const auto& [key, value] : std::vector<std::pair<std::string, std::string>>{
           {"min_established_m", "0"}, {"course_tolerance_deg", "95"}, {"glide_path_deg", "-3"},
           {"cross_track_m", "0"}, {"final_max_m", "100"}}) {
    try {
      sorts::airport_from_yaml(with(key, value), "airport.yaml");
      ADD_FAILURE() << key << " = " << value << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("airport.landing." + key), std::string::npos) << e.what();
    }
  }
}

// Every real arrival (TrajAir, ../shared/reference/trajair_paths) lands by the
// definition, replayed at 1 Hz as recorded; the 4 whose ADS-B coverage ends
// short of the threshold are continued to it (continue_to_gate).
TEST(Landing, EveryRealArrivalLands) {
  const char* env = std::getenv("SORTS_REFERENCE_DIR");
  const std::string dir = (env ? std::string(env) : kSourceDir + "/../shared/reference") + "/trajair_paths";
  const sorts::Airport a = kbtp();
  int checked = 0;
  for (const char* from : {"N", "NE", "E", "SE", "S", "SW", "W", "NW"}) {
    for (const char* rwy : {"08", "26"}) {
      const std::string path = dir + "/arrival_from_" + from + "_to_" + rwy + ".csv";
      std::ifstream in(path);
      if (!in) {
        if (checked == 0) GTEST_SKIP() << "real arrivals not found under " << dir << " (set SORTS_REFERENCE_DIR)";
        FAIL() << "missing " << path;
      }
      std::string line;
      std::getline(in, line);  // header x_km,y_km,z_km
      std::vector<double> xyz;
      while (std::getline(in, line)) {
        std::stringstream row(line);
        for (std::string cell; std::getline(row, cell, ',');) xyz.push_back(std::stod(cell) * 1000.0);
      }
      const Eigen::Matrix3Xd track = Eigen::Map<Eigen::Matrix3Xd>(xyz.data(), 3, static_cast<Eigen::Index>(xyz.size() / 3));
      const int runway = a.runway_index(rwy);
      sorts::ApproachProgress p;
      const int k = landing_of(a, runway, sorts::continue_to_gate(a, runway, track, 1.0), &p);
      EXPECT_GE(k, 0) << path << " does not land";
      EXPECT_GE(p.established_since, a.landing.min_established) << path;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 16);
}
