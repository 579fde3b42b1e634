// Departures: when one has left (sorts/departure.h), its criteria in
// config/airport.yaml, its intent goal code and the situation checks.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "sorts/config_yaml.h"
#include "sorts/departure.h"
#include "sorts/models.h"
#include "sorts/reference_path.h"
#include "sorts/situation.h"
#include "sorts/units.h"

namespace u = sorts::units;
using sorts::DepartureCrossing;

namespace {

const std::string kSourceDir = SORTS_SOURCE_DIR;
const sorts::Airport& A() {
  static const sorts::Airport a = sorts::load_airport(kSourceDir + "/config/airport.yaml");
  return a;
}

// A point at `bearing` [rad] and `radius` [m] from the reference point, `agl` above the field.
Eigen::Vector3d polar(double bearing, double radius, double agl) {
  const Eigen::Vector2d p = A().reference_point + radius * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  return {p.x(), p.y(), A().field_elevation + agl};
}

DepartureCrossing cross(int exit, double bearing, double agl, double r0 = 9900.0, double r1 = 10100.0) {
  return sorts::departure_crossing(A(), exit, polar(bearing, r0, agl), polar(bearing, r1, agl));
}

sorts::AgentInput agent(int id, bool ego) {
  sorts::AgentInput a;
  a.id = id;
  a.pose.position = Eigen::Vector3d(-500.0, 0.0, A().field_elevation + 150.0);
  a.pose.heading = u::kPi;
  a.airspeed = 40.0;
  a.goal_runway = A().runway_index("26");
  a.is_ego = ego;
  a.history.push_back(a.pose.position);
  return a;
}

void expect_rejected(const sorts::Situation& s, const std::string& words) {
  try {
    sorts::validate_situation(s, A());
    ADD_FAILURE() << "accepted; expected an error with: " << words;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Departure, CriteriaLoadFromTheSharedConfig) {
  const sorts::DepartureCriteria& d = A().departure;
  EXPECT_NEAR(d.exit_radius, A().spawn_ring_radius, 1e-9);  // the ring where arrivals appear
  EXPECT_LT(d.exit_radius, A().boundary_radius);
  EXPECT_NEAR(d.sector_half_width, u::deg(30.0), 1e-12);
  EXPECT_NEAR(d.min_height, A().pattern_altitude_agl, 1e-9);
}

TEST(Departure, BadCriteriaAreRefusedWithTheirKey) {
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
           {"exit_radius_m", "0"}, {"exit_radius_m", "13000"}, {"exit_radius_m", ".nan"},
           {"sector_half_width_deg", "0"}, {"sector_half_width_deg", "-10"}, {"min_height_agl_m", "0"},
           {"min_height_agl_m", "abc"}}) {
    try {
      sorts::airport_from_yaml(with(key, value), "airport.yaml");
      ADD_FAILURE() << key << " = " << value << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("airport.departure." + key), std::string::npos) << e.what();
    }
  }
  // The section itself is required, like the others.
  const size_t at = good.find("  departure:");
  const size_t end = good.find("  runways:");
  ASSERT_NE(at, std::string::npos);
  try {
    sorts::airport_from_yaml(good.substr(0, at) + good.substr(end), "airport.yaml");
    ADD_FAILURE() << "an airport without a departure section was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("airport.departure is missing"), std::string::npos) << e.what();
  }
}

TEST(Departure, OutwardThroughTheSectorHighEnoughHasLeft) {
  const int west = A().entry_index("W"), east = A().entry_index("E");
  const double agl = 400.0;
  EXPECT_EQ(cross(west, u::kPi, agl), DepartureCrossing::kExit);
  EXPECT_EQ(cross(east, 0.0, agl), DepartureCrossing::kExit);
  // Inward, or staying on one side of the ring: nothing.
  EXPECT_EQ(cross(west, u::kPi, agl, 10100.0, 9900.0), DepartureCrossing::kNone);
  EXPECT_EQ(cross(west, u::kPi, agl, 9000.0, 9990.0), DepartureCrossing::kNone);
  EXPECT_EQ(cross(west, u::kPi, agl, 10001.0, 11000.0), DepartureCrossing::kNone);
  // Ending exactly on the ring counts (|after| >= exit_radius).
  EXPECT_EQ(cross(west, u::kPi, agl, 9990.0, 10000.0), DepartureCrossing::kExit);
}

TEST(Departure, JustOutsideTheSectorIsTheWrongSector) {
  const int west = A().entry_index("W");
  const double half = A().departure.sector_half_width;
  EXPECT_EQ(cross(west, u::kPi - half + u::deg(0.5), 400.0), DepartureCrossing::kExit);
  EXPECT_EQ(cross(west, -u::kPi + half - u::deg(0.5), 400.0), DepartureCrossing::kExit);  // across +-pi
  EXPECT_EQ(cross(west, u::kPi - half - u::deg(0.5), 400.0), DepartureCrossing::kWrongSector);
  EXPECT_EQ(cross(west, -u::kPi + half + u::deg(0.5), 400.0), DepartureCrossing::kWrongSector);
  EXPECT_EQ(cross(west, 0.0, 400.0), DepartureCrossing::kWrongSector);  // the opposite side
  // The sector is judged at the crossing point, not at the segment's ends:
  // a chord from inside the W sector to outside it, crossing inside it.
  const Eigen::Vector3d before = polar(u::kPi, 9990.0, 400.0);
  const Eigen::Vector3d after = before + Eigen::Vector3d(0.0, -8000.0, 0.0);  // out of the sector at its end
  ASSERT_GT(std::abs(u::wrap_angle(std::atan2(after.y(), after.x() - A().reference_point.x()) - u::kPi)), half);
  EXPECT_EQ(sorts::departure_crossing(A(), west, before, after), DepartureCrossing::kExit);
}

TEST(Departure, TooLowAtTheCrossingIsTooLow) {
  const int west = A().entry_index("W");
  const double h = A().departure.min_height;
  EXPECT_EQ(cross(west, u::kPi, h - 1.0), DepartureCrossing::kTooLow);
  EXPECT_EQ(cross(west, u::kPi, h + 1.0), DepartureCrossing::kExit);
  // Too low beats the wrong sector (either way it fails; low is reported).
  EXPECT_EQ(cross(west, 0.0, h - 1.0), DepartureCrossing::kTooLow);
  // The height is interpolated to the crossing point: climbing from 200 m
  // to 400 m AGL over a segment centred on the ring crosses at 300 m (too low),
  // over one that reaches the ring three quarters along at 350 m.
  EXPECT_EQ(sorts::departure_crossing(A(), west, polar(u::kPi, 9900.0, 200.0), polar(u::kPi, 10100.0, 400.0)),
            DepartureCrossing::kTooLow);
  EXPECT_EQ(sorts::departure_crossing(A(), west, polar(u::kPi, 9850.0, 200.0), polar(u::kPi, 10050.0, 400.0)),
            DepartureCrossing::kExit);
}

TEST(Departure, AnUnknownExitAcceptsAnySector) {
  for (double deg = -180.0; deg < 180.0; deg += 15.0) {
    EXPECT_EQ(cross(-1, u::deg(deg), 400.0), DepartureCrossing::kExit) << deg;
    EXPECT_EQ(cross(-1, u::deg(deg), 100.0), DepartureCrossing::kTooLow) << deg;
  }
}

TEST(Departure, NonFiniteInputIsNoCrossingAndABadExitThrows) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d in = polar(u::kPi, 9900.0, 400.0), out = polar(u::kPi, 10100.0, 400.0);
  EXPECT_EQ(sorts::departure_crossing(A(), 6, Eigen::Vector3d(nan, 0.0, 700.0), out), DepartureCrossing::kNone);
  EXPECT_EQ(sorts::departure_crossing(A(), 6, in, Eigen::Vector3d(out.x(), out.y(), nan)), DepartureCrossing::kNone);
  EXPECT_EQ(sorts::departure_crossing(A(), 6, in, Eigen::Vector3d(-inf, 0.0, 700.0)), DepartureCrossing::kNone);
  const int n = static_cast<int>(A().entry_directions.size());
  EXPECT_THROW(sorts::departure_crossing(A(), n, in, out), std::out_of_range);
  EXPECT_THROW(sorts::departure_crossing(A(), -2, in, out), std::out_of_range);
  EXPECT_NO_THROW(sorts::departure_crossing(A(), n - 1, in, out));
}

TEST(Departure, IntentGoalCodes) {
  sorts::AgentInput a = agent(1, true);
  a.goal_runway = A().runway_index("08");
  EXPECT_EQ(sorts::intent_goal_code(A(), a), 0);
  a.goal_runway = A().runway_index("26");
  EXPECT_EQ(sorts::intent_goal_code(A(), a), 1);
  a.task = sorts::Task::kDeparture;
  a.exit_direction = -1;
  EXPECT_EQ(sorts::intent_goal_code(A(), a), -1);  // unknown exit
  const char* names[] = {"N", "NE", "E", "SE", "S", "SW", "W", "NW"};
  for (int k = 0; k < 8; ++k) {
    a.exit_direction = A().entry_index(names[k]);
    ASSERT_GE(a.exit_direction, 0);
    EXPECT_EQ(sorts::intent_goal_code(A(), a), 2 + k) << names[k];
  }
  // By the direction's name, not its index in the airport's list.
  sorts::Airport other = A();
  std::swap(other.entry_directions[0], other.entry_directions[6]);  // W first, N at 6
  a.exit_direction = 0;
  EXPECT_EQ(sorts::intent_goal_code(other, a), 2 + 6);
  other.entry_directions[0].name = "WNW";
  EXPECT_EQ(sorts::intent_goal_code(other, a), -1);
  a.exit_direction = 42;  // out of range (validate_situation refuses it): unknown
  EXPECT_EQ(sorts::intent_goal_code(A(), a), -1);
}

TEST(Departure, SituationChecksOfTheTaskAndExit) {
  sorts::Situation s;
  s.agents.push_back(agent(1, true));
  s.agents.push_back(agent(2, false));
  s.agents[1].pose.position.y() = 3000.0;
  s.agents[1].history[0] = s.agents[1].pose.position;
  EXPECT_NO_THROW(sorts::validate_situation(s, A()));

  sorts::Situation bad = s;
  bad.agents[0].task = sorts::Task::kDeparture;
  expect_rejected(bad, "agent 0 (id 1) is the ego and departing without an exit direction");
  bad.agents[0].exit_direction = A().entry_index("W");
  EXPECT_NO_THROW(sorts::validate_situation(bad, A()));
  bad.agents[0].exit_direction = 8;
  expect_rejected(bad, "agent 0 (id 1) has an unknown exit direction index 8");
  bad.agents[0].exit_direction = -2;
  expect_rejected(bad, "unknown exit direction index -2");

  // Other traffic may depart without anyone knowing where to.
  bad = s;
  bad.agents[1].task = sorts::Task::kDeparture;
  EXPECT_NO_THROW(sorts::validate_situation(bad, A()));
  // An arrival has no exit.
  bad = s;
  bad.agents[1].exit_direction = 2;
  expect_rejected(bad, "agent 1 (id 2) is an arrival with an exit direction (2)");
}

// The reference model guides a departure by departure paths (AgentKey::kind)
// and tells how far along its path it is (progress).
TEST(Departure, ReferencePathsOfTheAgentsKindAndProgressAlongThem) {
  // An arrival path and a departure path of runway 26, the arrival the nearer to the probe.
  const std::string csv =
      "kind,runway,direction,index,x_m,y_m,z_m\n"
      "arrival,26,W,0,-8000,100,700\narrival,26,W,1,0,100,700\n"
      "departure,26,W,0,0,0,700\ndeparture,26,W,1,-8000,0,700\n";
  const sorts::ReferencePathSet paths = sorts::ReferencePathSet::parse(csv, "test", A());
  const int r26 = A().runway_index("26"), west = A().entry_index("W");
  const int arrival = paths.index(sorts::PathKind::kArrival, r26, west);
  const int departure = paths.index(sorts::PathKind::kDeparture, r26, west);
  ASSERT_GE(arrival, 0);
  ASSERT_GE(departure, 0);
  sorts::PathReferenceModel model(paths, A());
  sorts::AgentKey key{0, 7, r26, sorts::PathKind::kDeparture};
  const Eigen::Vector3d probe(-2000.0, 90.0, 700.0);
  EXPECT_EQ(model.path_for(key, probe), departure);
  EXPECT_EQ(model.guiding_path(key, probe), &paths.path(departure));
  sorts::AgentKey arriving = key;
  arriving.kind = sorts::PathKind::kArrival;
  EXPECT_EQ(model.path_for(arriving, probe), arrival);

  // Progress: the share of the path flown, discounted by the distance from it.
  EXPECT_NEAR(model.progress(key, {0.0, 0.0, 700.0}), 0.0, 1e-12);
  EXPECT_NEAR(model.progress(key, {-2000.0, 0.0, 700.0}), 0.25, 1e-12);
  EXPECT_NEAR(model.progress(key, {-8000.0, 0.0, 700.0}), 1.0, 1e-12);
  EXPECT_NEAR(model.progress(key, {-9000.0, 0.0, 700.0}), std::exp(-1000.0 / 2000.0), 1e-12);  // past its end
  const double d = 1000.0;
  EXPECT_NEAR(model.progress(key, {-4000.0, d, 700.0}),
              0.5 * std::exp(-d / sorts::PathReferenceModel::kProgressDistanceScale), 1e-12);
  EXPECT_LT(model.progress(key, {-4000.0, 3000.0, 700.0}), model.progress(key, {-4000.0, 500.0, 700.0}));
  // No departure path for runway 08: it cannot tell.
  sorts::AgentKey from08 = key;
  from08.goal_runway = A().runway_index("08");
  EXPECT_TRUE(std::isnan(model.progress(from08, probe)));
  EXPECT_EQ(model.path_for(from08, probe), -1);
  // An assigned path wins over the nearest one.
  model.set_agent_path(7, arrival);
  EXPECT_EQ(model.path_for(key, probe), arrival);
}
