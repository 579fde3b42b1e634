// The primitive library: kinematics, placement, and agreement with the
// paper's published library (../shared/reference/primitives).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sorts/config_yaml.h"
#include "sorts/primitive_library.h"
#include "sorts/units.h"

using sorts::PrimitiveLibrary;
namespace u = sorts::units;

namespace {

const std::string kSourceDir = SORTS_SOURCE_DIR;

PrimitiveLibrary default_library() {
  return PrimitiveLibrary(sorts::load_primitive_config(kSourceDir + "/config/primitives.yaml"));
}

int find_id(const PrimitiveLibrary& lib, double v, double bank, double w) {
  for (int i = 0; i < lib.size(); ++i) {
    const auto& s = lib.spec(i);
    if (std::abs(s.airspeed - v) < 1e-3 && std::abs(s.bank - bank) < 1e-6 &&
        std::abs(s.vertical_rate - w) < 1e-6) {
      return i;
    }
  }
  return -1;
}

}  // namespace

TEST(PrimitiveLibrary, DefaultGridHas252PrimitivesOf20Samples) {
  const PrimitiveLibrary lib = default_library();
  EXPECT_EQ(lib.size(), 252);
  EXPECT_EQ(lib.samples(), 20);
  EXPECT_DOUBLE_EQ(lib.sample_time(0), 0.0);
  EXPECT_DOUBLE_EQ(lib.sample_time(19), 20.0);
  // Every primitive starts at the origin.
  for (int i = 0; i < lib.size(); ++i) EXPECT_LT(lib.body_trajectory(i).col(0).norm(), 1e-12);
}

TEST(PrimitiveLibrary, IdsFollowTheConfigGridOrder) {
  const PrimitiveLibrary lib = default_library();
  const int id = lib.id(2, 7, 5);
  EXPECT_EQ(lib.spec(id).airspeed_index, 2);
  EXPECT_EQ(lib.spec(id).bank_index, 7);
  EXPECT_EQ(lib.spec(id).vertical_rate_index, 5);
  EXPECT_NEAR(lib.spec(id).airspeed, u::knots(100.0), 1e-9);
  EXPECT_NEAR(lib.spec(id).bank, u::deg(15.0), 1e-12);
  EXPECT_NEAR(lib.spec(id).vertical_rate, u::fpm(500.0), 1e-12);
  EXPECT_THROW(lib.id(4, 0, 0), std::out_of_range);
}

TEST(PrimitiveLibrary, StraightLevelFliesAtAirspeed) {
  const PrimitiveLibrary lib = default_library();
  const int id = find_id(lib, u::knots(80.0), 0.0, 0.0);
  ASSERT_GE(id, 0);
  const Eigen::Matrix3Xd p = lib.body_trajectory(id);
  EXPECT_NEAR(p(0, 19), u::knots(80.0) * 20.0, 1e-9);
  EXPECT_NEAR(p(1, 19), 0.0, 1e-12);
  EXPECT_NEAR(p(2, 19), 0.0, 1e-12);
}

TEST(PrimitiveLibrary, ClimbShortensTheHorizontalTrack) {
  const PrimitiveLibrary lib = default_library();
  const double v = u::knots(60.0), w = u::fpm(1000.0);
  const int id = find_id(lib, v, 0.0, w);
  ASSERT_GE(id, 0);
  const Eigen::Matrix3Xd p = lib.body_trajectory(id);
  EXPECT_NEAR(p(0, 19), std::sqrt(v * v - w * w) * 20.0, 1e-9);
  EXPECT_NEAR(p(2, 19), w * 20.0, 1e-9);
  // Speed along the path is the airspeed.
  const double dt = lib.sample_time(1);
  EXPECT_NEAR((p.col(1) - p.col(0)).norm() / dt, v, 1e-9);
}

TEST(PrimitiveLibrary, PositiveBankIsACoordinatedLeftTurn) {
  const PrimitiveLibrary lib = default_library();
  const double v = u::knots(100.0), bank = u::deg(30.0);
  const int id = find_id(lib, v, bank, 0.0);
  ASSERT_GE(id, 0);
  const double r = 9.81 * std::tan(bank) / v;
  EXPECT_NEAR(lib.spec(id).yaw_rate, r, 1e-12);
  const double radius = v / r;
  const Eigen::Matrix3Xd p = lib.body_trajectory(id);
  for (int k = 0; k < lib.samples(); ++k) {
    // On the circle of the turn, centred on the left of the start.
    EXPECT_NEAR(std::hypot(p(0, k), p(1, k) - radius), radius, 1e-6);
  }
  EXPECT_GT(p(1, 19), 0.0);  // left = +y
  const sorts::Pose end = lib.end_pose(id, sorts::Pose{});
  EXPECT_NEAR(end.heading, u::wrap_angle(r * 20.0), 1e-12);
}

TEST(PrimitiveLibrary, PlaceRotatesAndTranslates) {
  const PrimitiveLibrary lib = default_library();
  sorts::Pose start;
  start.position = Eigen::Vector3d(1000.0, -500.0, 700.0);
  start.heading = u::deg(90.0);
  const int id = find_id(lib, u::knots(80.0), 0.0, 0.0);
  const Eigen::Matrix3Xd p = lib.place(id, start);
  // Heading north (+y): the straight primitive runs along +y.
  EXPECT_NEAR(p(0, 19), 1000.0, 1e-9);
  EXPECT_NEAR(p(1, 19), -500.0 + u::knots(80.0) * 20.0, 1e-9);
  EXPECT_NEAR(p(2, 19), 700.0, 1e-9);
}

TEST(PrimitiveLibrary, PlaceAllMatchesPlaceForEveryPrimitive) {
  const PrimitiveLibrary lib = default_library();
  sorts::Pose start;
  start.position = Eigen::Vector3d(-3000.0, 2500.0, 690.0);
  start.heading = 2.3;
  sorts::SuccessorTrajectories all;
  lib.place_all(start, all);
  ASSERT_EQ(all.x.rows(), lib.size());
  ASSERT_EQ(all.x.cols(), lib.samples());
  double worst = 0.0;
  for (int i = 0; i < lib.size(); ++i) {
    const Eigen::Matrix3Xd p = lib.place(i, start);
    for (int k = 0; k < lib.samples(); ++k) {
      worst = std::max(worst, (p.col(k) - Eigen::Vector3d(all.x(i, k), all.y(i, k), all.z(i, k))).norm());
    }
    EXPECT_NEAR(all.end_heading(i), lib.end_pose(i, start).heading, 1e-12);
  }
  EXPECT_LT(worst, 1e-9);
}

// The arc lengths p_r's aligned walk reads: every placed copy's own (a rigid
// motion keeps them), grouped so that a turn shares its mirror image's, and a
// climb the descent's at the same rate.
TEST(PrimitiveLibrary, ArcLengthsHoldForPlacedCopiesAndMirrorTurnsShareThem) {
  const PrimitiveLibrary lib = default_library();
  sorts::SuccessorTrajectories placed;
  lib.place_all(sorts::Pose{Eigen::Vector3d(1200.0, -800.0, 700.0), -2.1}, placed);
  const auto& arc = lib.body_arc_length();
  for (int i = 0; i < lib.size(); ++i) {
    double s = 0.0;
    EXPECT_EQ(arc(i, 0), 0.0);
    for (int k = 1; k < lib.samples(); ++k) {
      s += Eigen::Vector3d(placed.x(i, k) - placed.x(i, k - 1), placed.y(i, k) - placed.y(i, k - 1),
                           placed.z(i, k) - placed.z(i, k - 1)).norm();
      ASSERT_NEAR(arc(i, k), s, 1e-9) << "primitive " << i << ", sample " << k;
    }
    // About airspeed x time: the chords of a turn are a little shorter.
    EXPECT_NEAR(arc(i, lib.samples() - 1), lib.spec(i).airspeed * lib.duration(), 0.01 * lib.spec(i).airspeed * lib.duration());
  }
  // 4 airspeeds x 4 |vertical rate| values (0, 250, 500, 1000 ft/min) x 5 |bank| values (0, 2, 7, 15, 30 deg).
  const auto& start = lib.arc_group_start();
  const auto& members = lib.arc_group_members();
  ASSERT_EQ(start.size(), 4u * 4u * 5u + 1u);
  ASSERT_EQ(members.size(), static_cast<size_t>(lib.size()));
  std::vector<int> seen(static_cast<size_t>(lib.size()), 0);
  for (size_t g = 0; g + 1 < start.size(); ++g) {
    const auto& first = lib.spec(members[static_cast<size_t>(start[g])]);
    EXPECT_LE(start[g + 1] - start[g], 4);
    for (int m = start[g]; m < start[g + 1]; ++m) {
      const int id = members[static_cast<size_t>(m)];
      ++seen[static_cast<size_t>(id)];
      EXPECT_EQ(lib.spec(id).airspeed, first.airspeed);
      EXPECT_EQ(std::abs(lib.spec(id).vertical_rate), std::abs(first.vertical_rate));
      EXPECT_EQ(std::abs(lib.spec(id).bank), std::abs(first.bank));
      EXPECT_TRUE((arc.row(id) == arc.row(members[static_cast<size_t>(start[g])])).all());
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
}

TEST(PrimitiveLibrary, UnusableConfigsAreRefusedWithAReason) {
  sorts::PrimitiveLibraryConfig config;
  config.airspeeds = {30.0};
  config.banks = {0.0};
  config.vertical_rates = {40.0};  // faster than the airspeed
  try {
    PrimitiveLibrary lib(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("vertical rate"), std::string::npos) << e.what();
  }
  config.vertical_rates = {0.0};
  config.samples = 1;
  EXPECT_THROW(PrimitiveLibrary{config}, std::invalid_argument);
  config.samples = 20;
  config.turn_for = -1.0;
  try {
    PrimitiveLibrary lib(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("turn_for"), std::string::npos) << e.what();
  }
}

// turn_for: a primitive as flown for one decision period, then rolled out.
// Up to turn_for it is the whole primitive; after it, wings level along the
// heading reached then, at the same speed and vertical rate.
TEST(PrimitiveLibrary, ARolledOutPrimitiveTurnsOnlyForItsTurnTime) {
  const PrimitiveLibrary whole = default_library();
  sorts::PrimitiveLibraryConfig config = whole.config();
  config.turn_for = 10.0;
  const PrimitiveLibrary rolled(config);
  ASSERT_EQ(rolled.size(), whole.size());
  const int id = find_id(whole, 30.8667, u::deg(15.0), 0.0);
  ASSERT_GE(id, 0);
  const double yaw = whole.spec(id).yaw_rate, v = whole.spec(id).airspeed;
  EXPECT_NEAR(rolled.heading_change(id, 5.0), yaw * 5.0, 1e-12);
  EXPECT_NEAR(rolled.heading_change(id, 20.0), yaw * 10.0, 1e-12);  // 48.8 deg at 60 kt, not 97.6
  EXPECT_NEAR(whole.heading_change(id, 20.0), yaw * 20.0, 1e-12);
  EXPECT_NEAR(u::to_deg(yaw * 10.0), 48.8, 0.1);
  for (int k = 0; k < whole.samples(); ++k) {
    const double t = whole.sample_time(k);
    if (t <= 10.0) {
      EXPECT_NEAR(rolled.body_x()(id, k), whole.body_x()(id, k), 1e-9) << k;
      EXPECT_NEAR(rolled.body_y()(id, k), whole.body_y()(id, k), 1e-9) << k;
      continue;
    }
    // Straight on from the pose at 10 s: on the tangent there, v (t - 10) further.
    const double h = yaw * 10.0;
    const double x10 = v / yaw * std::sin(h), y10 = v / yaw * (1.0 - std::cos(h));
    EXPECT_NEAR(rolled.body_x()(id, k), x10 + v * (t - 10.0) * std::cos(h), 1e-6) << k;
    EXPECT_NEAR(rolled.body_y()(id, k), y10 + v * (t - 10.0) * std::sin(h), 1e-6) << k;
    EXPECT_NEAR(rolled.body_z()(id, k), whole.body_z()(id, k), 1e-12) << k;
  }
  const sorts::Pose start{Eigen::Vector3d(100.0, -50.0, 700.0), 0.3};
  const sorts::Pose end = rolled.end_pose(id, start);
  EXPECT_NEAR(end.heading, 0.3 + yaw * 10.0, 1e-12);
  sorts::SuccessorTrajectories all;
  rolled.place_all(start, all);
  EXPECT_NEAR(all.end_heading(id), end.heading, 1e-12);
  EXPECT_NEAR(all.x(id, whole.samples() - 1), end.position.x(), 1e-9);
  EXPECT_NEAR(all.y(id, whole.samples() - 1), end.position.y(), 1e-9);
  // Straight primitives are the same either way; turn_for 0 is the whole library.
  const int straight = find_id(whole, 30.8667, 0.0, 0.0);
  for (int k = 0; k < whole.samples(); ++k) EXPECT_NEAR(rolled.body_x()(straight, k), whole.body_x()(straight, k), 1e-9);
  config.turn_for = 0.0;
  const PrimitiveLibrary again(config);
  EXPECT_EQ((again.body_y() - whole.body_y()).abs().maxCoeff(), 0.0);
}

// The paper's library, sample by sample. Reference primitives are matched to
// ours by their (airspeed, bank, vertical rate), so the orderings may differ.
TEST(PrimitiveLibrary, AgreesWithThePublishedLibraryWithin1m) {
  const char* env = std::getenv("SORTS_REFERENCE_DIR");
  const std::string ref = env ? std::string(env) : kSourceDir + "/../shared/reference";
  std::ifstream index(ref + "/primitives/traj_index_0SI.txt");
  std::ifstream lib_file(ref + "/primitives/traj_lib_0SI.txt");
  if (!index || !lib_file) {
    GTEST_SKIP() << "reference library not found under " << ref
                 << "/primitives (set SORTS_REFERENCE_DIR); skipping the comparison";
  }
  const PrimitiveLibrary lib = default_library();
  int compared = 0;
  double worst = 0.0;
  int worst_ref = -1;
  std::string line;
  while (std::getline(index, line)) {
    if (line.empty()) continue;
    std::istringstream row(line);
    int ref_id;
    double speed, bank, vrate_fpm;
    ASSERT_TRUE(row >> ref_id >> speed >> bank >> vrate_fpm) << "bad index line: " << line;
    std::string header, xs, ys, zs;
    ASSERT_TRUE(std::getline(lib_file, header) && std::getline(lib_file, xs) && std::getline(lib_file, ys) &&
                std::getline(lib_file, zs));
    std::istringstream hs(header);
    int lib_id;
    hs >> lib_id;
    ASSERT_EQ(lib_id, ref_id) << "index and library files disagree";
    const int id = find_id(lib, speed, bank, u::fpm(vrate_fpm));
    ASSERT_GE(id, 0) << "no primitive for reference " << ref_id;
    const Eigen::Matrix3Xd ours = lib.body_trajectory(id);
    std::istringstream rows[3] = {std::istringstream(xs), std::istringstream(ys), std::istringstream(zs)};
    for (int k = 0; k < lib.samples(); ++k) {
      Eigen::Vector3d theirs;
      for (int c = 0; c < 3; ++c) ASSERT_TRUE(rows[c] >> theirs(c)) << "short row in reference " << ref_id;
      const double d = (ours.col(k) - theirs).norm();
      if (d > worst) {
        worst = d;
        worst_ref = ref_id;
      }
    }
    ++compared;
  }
  EXPECT_EQ(compared, 252);
  std::cout << "[ reference ] compared " << compared << " primitives x " << lib.samples()
            << " samples; largest difference " << worst << " m (reference primitive " << worst_ref << ")"
            << std::endl;
  RecordProperty("largest_difference_m", std::to_string(worst));
  EXPECT_LT(worst, 1.0);
}
