// Reference paths: the CSV loader, integer lookup and the distances that feed p_r.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sorts/config_yaml.h"
#include "sorts/reference_path.h"

namespace {

const std::string kSourceDir = SORTS_SOURCE_DIR;
const sorts::Airport& kbtp() {
  static const sorts::Airport a = sorts::load_airport(kSourceDir + "/config/airport.yaml");
  return a;
}

// Two small paths: an L-shaped arrival from N to 08 (south along x = 0, then
// east along y = 0), and a straight departure from 26 to W.
const char* kFile =
    "# test fixture\n"
    "kind,runway,direction,index,x_m,y_m,z_m\n"
    "arrival,08,N,0,0,1000,700\n"
    "arrival,08,N,1,0,0,700\n"
    "arrival,08,N,2,1000,0,700\n"
    "\n"
    "departure,26,W,0,0,0,400\n"
    "departure,26,W,1,-2000,0,800\n";

sorts::ReferencePathSet fixture() { return sorts::ReferencePathSet::parse(kFile, "fixture.csv", kbtp()); }

std::string error_of(const std::string& text) {
  try {
    sorts::ReferencePathSet::parse(text, "bad.csv", kbtp());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ReferencePath, LoadsAndLooksUpByIndices) {
  const auto set = fixture();
  ASSERT_EQ(set.size(), 2);
  const int r08 = kbtp().runway_index("08"), r26 = kbtp().runway_index("26");
  const int n = kbtp().entry_index("N"), w = kbtp().entry_index("W");
  const sorts::ReferencePath* arr = set.find(sorts::PathKind::kArrival, r08, n);
  ASSERT_NE(arr, nullptr);
  EXPECT_EQ(arr->size(), 3);
  EXPECT_DOUBLE_EQ(arr->length(), 2000.0);
  EXPECT_EQ(set.index(sorts::PathKind::kDeparture, r26, w), 1);
  EXPECT_EQ(set.find(sorts::PathKind::kArrival, r26, n), nullptr);
  EXPECT_EQ(set.index(sorts::PathKind::kArrival, 7, n), -1);   // out of range is "none", not a crash
  EXPECT_EQ(set.index(sorts::PathKind::kArrival, r08, -1), -1);
  EXPECT_DOUBLE_EQ(set.path(1).length(), std::hypot(2000.0, 400.0));
}

TEST(ReferencePath, LoadsAFileWrittenByTheTest) {
  const std::string path = ::testing::TempDir() + "sorts_reference_paths_fixture.csv";
  {
    std::ofstream out(path);
    out << kFile;
  }
  const auto set = sorts::ReferencePathSet::load(path, kbtp());
  EXPECT_EQ(set.size(), 2);
  EXPECT_EQ(set.path(0).kind, sorts::PathKind::kArrival);
  EXPECT_EQ(set.path(1).points.col(1), Eigen::Vector3d(-2000.0, 0.0, 800.0));
  std::ofstream(path, std::ios::app) << "departure,26,W,2,-3000,0,bad\n";
  try {
    sorts::ReferencePathSet::load(path, kbtp());
    FAIL() << "no error for a malformed row";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), path + ":9: z_m 'bad' is not a number");
  }
}

TEST(ReferencePath, PointAtArcLengthIsClamped) {
  const auto set = fixture();
  const auto& p = *set.find(sorts::PathKind::kArrival, 0, kbtp().entry_index("N"));
  EXPECT_TRUE(p.at(500.0).isApprox(Eigen::Vector3d(0, 500, 700)));
  EXPECT_TRUE(p.at(1500.0).isApprox(Eigen::Vector3d(500, 0, 700)));
  EXPECT_TRUE(p.at(-5.0).isApprox(Eigen::Vector3d(0, 1000, 700)));
  EXPECT_TRUE(p.at(1e9).isApprox(Eigen::Vector3d(1000, 0, 700)));
}

// A loop (its last point is its first, like a runway's pattern circuit) goes
// round again past its end, in at() and in the in-step walk that feeds p_r
// (fast path and definition alike); an open path stays held at its end.
TEST(ReferencePath, AClosedPathGoesRoundAgain) {
  Eigen::Matrix3Xd square(3, 5);
  square << 0, 1000, 1000, 0, 0,
            0, 0, 1000, 1000, 0,
            500, 500, 500, 500, 500;
  const auto loop = sorts::ReferencePath::from_points(sorts::PathKind::kArrival, 0, -1, square);
  const auto open = sorts::ReferencePath::from_points(sorts::PathKind::kArrival, 0, -1, square.leftCols(4));
  EXPECT_TRUE(loop.closed);
  EXPECT_FALSE(open.closed);
  EXPECT_DOUBLE_EQ(loop.length(), 4000.0);
  EXPECT_TRUE(loop.at(4250.0).isApprox(Eigen::Vector3d(250, 0, 500)));
  EXPECT_TRUE(loop.at(9100.0).isApprox(Eigen::Vector3d(1000, 100, 500)));  // twice round, then 1100 m
  EXPECT_TRUE(open.at(1e9).isApprox(Eigen::Vector3d(0, 1000, 500)));
  // Down the last leg and on along the first: on the loop all the way.
  Eigen::Matrix3Xd on(3, 5);
  on << 0, 0, 0, 100, 200,
        200, 100, 0, 0, 0,
        500, 500, 500, 500, 500;
  EXPECT_NEAR(sorts::mean_aligned_distance(loop, on), 0.0, 1e-9);
  const auto held = sorts::ReferencePath::from_points(sorts::PathKind::kArrival, 0, -1, square.rightCols(2));
  EXPECT_NEAR(sorts::mean_aligned_distance(held, on), (100.0 + 200.0) / 5, 1e-9);  // held at (0, 0)
  // Every primitive from near the loop's end: the fast path is the definition.
  const sorts::PrimitiveLibrary lib(sorts::load_primitive_config(kSourceDir + "/config/primitives.yaml"));
  sorts::Pose pose;
  pose.position = {30.0, 150.0, 520.0};
  pose.heading = -1.4;
  sorts::SuccessorTrajectories fan, copy;
  lib.place_all(pose, fan);
  copy.x = fan.x;
  copy.y = fan.y;
  copy.z = fan.z;
  Eigen::ArrayXd fast(lib.size()), slow(lib.size());
  sorts::mean_aligned_distances(loop, fan, fast, 4.0);
  sorts::mean_aligned_distances(loop, copy, slow, 4.0);
  EXPECT_LT((fast - slow).abs().maxCoeff(), 1e-9);
}

TEST(ReferencePath, ClosestPointIsExact) {
  const auto set = fixture();
  const auto& p = *set.find(sorts::PathKind::kArrival, 0, kbtp().entry_index("N"));
  // Beside the first leg, 30 m east and 40 m up: distance 50 m, arc length 1000 - 400.
  const sorts::PathProjection a = sorts::closest_point(p, {30.0, 400.0, 740.0});
  EXPECT_NEAR(a.distance, 50.0, 1e-9);
  EXPECT_NEAR(a.arc_length, 600.0, 1e-9);
  EXPECT_EQ(a.segment, 0);
  // Inside the corner: equidistant from both legs.
  EXPECT_NEAR(sorts::distance_to_path(p, {100.0, 100.0, 700.0}), 100.0, 1e-9);
  // Beyond the end: distance to the end point.
  EXPECT_NEAR(sorts::distance_to_path(p, {1300.0, 400.0, 700.0}), 500.0, 1e-9);
}

TEST(ReferencePath, MeanDistancesOfATrajectory) {
  const auto set = fixture();
  const auto& p = *set.find(sorts::PathKind::kArrival, 0, kbtp().entry_index("N"));
  // 20 samples flying the first leg southbound, 10 m east of it, 50 m apart.
  Eigen::Matrix3Xd south(3, 20), north(3, 20);
  for (int k = 0; k < 20; ++k) {
    south.col(k) = Eigen::Vector3d(10.0, 990.0 - 50.0 * k, 700.0);
    north.col(k) = Eigen::Vector3d(10.0, 10.0 + 50.0 * k, 700.0);
  }
  EXPECT_NEAR(sorts::mean_closest_distance(p, south), 10.0, 1e-9);
  EXPECT_NEAR(sorts::mean_aligned_distance(p, south), 10.0, 1e-9);  // in step with the path
  // Flying it backwards: every sample is still 10 m from the path, but walked
  // in step the path runs away from the samples.
  EXPECT_NEAR(sorts::mean_closest_distance(p, north), 10.0, 1e-9);
  EXPECT_GT(sorts::mean_aligned_distance(p, north), 400.0);
  EXPECT_EQ(sorts::mean_closest_distance(p, Eigen::Matrix3Xd(3, 0)), 0.0);
  // The vertical weight scales altitude errors only: 10 m beside the path
  // stays 10 m, 10 m above it counts as 40 m with weight 4.
  EXPECT_NEAR(sorts::mean_aligned_distance(p, south, 4.0), 10.0, 1e-9);
  Eigen::Matrix3Xd above = south;
  above.row(0).setZero();
  above.row(2).array() += 10.0;
  EXPECT_NEAR(sorts::mean_aligned_distance(p, above), 10.0, 1e-9);
  EXPECT_NEAR(sorts::mean_aligned_distance(p, above, 4.0), 40.0, 1e-9);
}

TEST(ReferencePath, MalformedFilesNameFileAndLine) {
  const std::string h = "kind,runway,direction,index,x_m,y_m,z_m\n";
  EXPECT_EQ(error_of(""), "bad.csv:0: empty reference-path file (no header 'kind,runway,direction,index,x_m,y_m,z_m')");
  EXPECT_NE(error_of("kind,x\n").find("bad.csv:1: expected the header"), std::string::npos);
  EXPECT_NE(error_of(h).find("no paths"), std::string::npos);
  EXPECT_NE(error_of(h + "arrival,08,N,0,1,2\n").find("bad.csv:2: expected 7 columns"), std::string::npos);
  EXPECT_NE(error_of(h + "arrival,08,N,0,1,2,3,\n").find("bad.csv:2: expected 7 columns"), std::string::npos);
  EXPECT_NE(error_of(h + "landing,08,N,0,1,2,3\n").find("bad.csv:2: unknown kind"), std::string::npos);
  EXPECT_NE(error_of(h + "arrival,17,N,0,1,2,3\n").find("bad.csv:2: unknown runway '17'"), std::string::npos);
  EXPECT_NE(error_of(h + "arrival,08,NNE,0,1,2,3\n").find("bad.csv:2: unknown direction"), std::string::npos);
  EXPECT_NE(error_of(h + "arrival,08,N,0,1,2,3\narrival,08,N,1,x,2,3\n").find("bad.csv:3: x_m 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of(h + "arrival,08,N,0,1,2,nan\n").find("bad.csv:2: z_m 'nan' is not finite"), std::string::npos);
  EXPECT_NE(error_of(h + "arrival,08,N,0,1,2,3\narrival,08,N,2,1,2,3\n").find("bad.csv:3: index 2 out of sequence"),
            std::string::npos);
  EXPECT_NE(error_of(h + "arrival,08,N,0,1,2,3\narrival,08,N,1.5,1,2,3\n").find("bad.csv:3: index '1.5'"),
            std::string::npos);
  EXPECT_NE(error_of(h + "arrival,08,N,0,1,2,3\n").find("bad.csv:2: path has a single point"), std::string::npos);
  EXPECT_NE(error_of(h + "arrival,08,N,0,1,2,3\narrival,08,N,1,1,2,3\ndeparture,08,N,0,1,2,3\ndeparture,08,N,1,1,2,3\n"
                         "arrival,08,N,0,1,2,3\n")
                .find("bad.csv:6: path arrival,08,N appears twice"),
            std::string::npos);
  EXPECT_THROW(sorts::ReferencePathSet::load("/nonexistent/paths.csv", kbtp()), std::runtime_error);
}

namespace {
// Closest-point distance by testing every segment: what the pruned search must equal.
double brute_force_distance(const sorts::ReferencePath& path, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d a = path.points.col(i), ab = path.points.col(i + 1) - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

// A long wiggly path that crosses itself: 400 points on a figure of eight.
sorts::ReferencePath figure_eight() {
  Eigen::Matrix3Xd pts(3, 400);
  for (int i = 0; i < 400; ++i) {
    const double t = 2.0 * 3.14159265358979 * i / 399.0;
    pts.col(i) = Eigen::Vector3d(5000.0 * std::sin(t), 3000.0 * std::sin(2.0 * t), 700.0 + 100.0 * std::cos(3.0 * t));
  }
  return sorts::ReferencePath::from_points(sorts::PathKind::kArrival, 0, 0, pts);
}
}  // namespace

TEST(ReferencePath, PrunedSearchEqualsBruteForce) {
  const sorts::ReferencePath path = figure_eight();
  EXPECT_EQ(path.chunk_radius.size(), (399 + sorts::ReferencePath::kChunk - 1) / sorts::ReferencePath::kChunk);
  unsigned state = 12345;
  auto uniform = [&state](double lo, double hi) {
    state = state * 1103515245u + 12345u;
    return lo + (hi - lo) * ((state >> 8) & 0xffff) / 65535.0;
  };
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector3d p(uniform(-8000, 8000), uniform(-6000, 6000), uniform(0, 1500));
    const sorts::PathProjection proj = sorts::closest_point(path, p);
    ASSERT_NEAR(proj.distance, brute_force_distance(path, p), 1e-9) << p.transpose();
    // The reported arc length is where the closest point is.
    ASSERT_NEAR((path.at(proj.arc_length) - p).norm(), proj.distance, 1e-6);
  }
}

TEST(ReferencePath, SuccessorRowsGiveTheSameDistances) {
  const sorts::ReferencePath path = figure_eight();
  const sorts::PrimitiveLibrary lib(sorts::load_primitive_config(kSourceDir + "/config/primitives.yaml"));
  sorts::Pose pose;
  pose.position = path.points.col(50);
  pose.heading = std::atan2(path.points(1, 51) - path.points(1, 50), path.points(0, 51) - path.points(0, 50));
  sorts::SuccessorTrajectories fan;
  lib.place_all(pose, fan);
  Eigen::VectorXd closest, aligned;
  sorts::mean_closest_distances(path, fan, closest);
  sorts::mean_aligned_distances(path, fan, aligned);
  ASSERT_EQ(closest.size(), lib.size());
  for (int id = 0; id < lib.size(); id += 7) {
    const Eigen::Matrix3Xd traj = lib.place(id, pose);
    EXPECT_NEAR(closest(id), sorts::mean_closest_distance(path, traj), 1e-9);
    EXPECT_NEAR(aligned(id), sorts::mean_aligned_distance(path, traj), 1e-9);
    EXPECT_DOUBLE_EQ(sorts::mean_closest_distance(path, fan, id), closest(id));
    // The batch reads the library's body-frame arc lengths: float rounding apart.
    EXPECT_NEAR(sorts::mean_aligned_distance(path, fan, id), aligned(id), 1e-9);
  }
  // Some primitive follows the path closely from a point on it.
  EXPECT_LT(closest.minCoeff(), 50.0);
  EXPECT_THROW(sorts::mean_closest_distance(path, fan, lib.size()), std::out_of_range);
}

// The fast batched walk gives what the definition gives: project the start,
// walk the arc length, look each point up with ReferencePath::at. Rows placed
// by the library take the grouped path (arc lengths from the body frame, path
// points once per group: equal to float rounding); the same rows copied by
// hand take the per-row walk (one start projection, vertex search resumed:
// exactly the definition).
TEST(ReferencePath, BatchedAlignedDistancesAreTheDefinition) {
  const sorts::ReferencePath path = figure_eight();
  const sorts::PrimitiveLibrary lib(sorts::load_primitive_config(kSourceDir + "/config/primitives.yaml"));
  for (int start : {0, 50, 120, static_cast<int>(path.size()) - 1}) {
    sorts::Pose pose;
    pose.position = path.points.col(start) + Eigen::Vector3d(30.0, -40.0, 10.0);
    pose.heading = 0.3 * start;
    sorts::SuccessorTrajectories fan;
    lib.place_all(pose, fan);
    ASSERT_EQ(fan.placed_from, &lib);
    Eigen::ArrayXd out(lib.size()), by_hand(lib.size());
    sorts::mean_aligned_distances(path, fan, out);
    sorts::SuccessorTrajectories copy;
    copy.x = fan.x;
    copy.y = fan.y;
    copy.z = fan.z;
    ASSERT_EQ(copy.placed_from, nullptr);
    sorts::mean_aligned_distances(path, copy, by_hand);
    for (int r = 0; r < lib.size(); ++r) {
      Eigen::Vector3d prev(fan.x(r, 0), fan.y(r, 0), fan.z(r, 0));
      double s = sorts::closest_point(path, prev).arc_length, sum = 0.0;
      for (int k = 0; k < fan.x.cols(); ++k) {
        const Eigen::Vector3d p(fan.x(r, k), fan.y(r, k), fan.z(r, k));
        s += (p - prev).norm();
        sum += (p - path.at(s)).norm();
        prev = p;
      }
      ASSERT_DOUBLE_EQ(by_hand(r), sum / fan.x.cols()) << "start " << start << ", primitive " << r;
      ASSERT_NEAR(out(r), sum / fan.x.cols(), 1e-9) << "start " << start << ", primitive " << r;
    }
    // With a vertical weight the fast path and the definition still agree.
    Eigen::ArrayXd weighted(lib.size()), weighted_by_hand(lib.size());
    sorts::mean_aligned_distances(path, fan, weighted, 3.0);
    sorts::mean_aligned_distances(path, copy, weighted_by_hand, 3.0);
    ASSERT_LT((weighted - weighted_by_hand).abs().maxCoeff(), 1e-9) << "start " << start;
    ASSERT_GE((weighted - out).minCoeff(), -1e-9);  // never shorter than unweighted
  }
  Eigen::ArrayXd wrong(3);
  sorts::SuccessorTrajectories fan;
  lib.place_all(sorts::Pose{}, fan);
  EXPECT_THROW(sorts::mean_aligned_distances(path, fan, wrong), std::invalid_argument);
}

// The committed default set (config/reference_paths.csv, `make artefacts`).
TEST(ReferencePath, DefaultSetHasEveryArrivalAndDeparture) {
  const auto set = sorts::ReferencePathSet::load(kSourceDir + "/config/reference_paths.csv", kbtp());
  EXPECT_EQ(set.size(), 32);
  for (int r = 0; r < static_cast<int>(kbtp().runways.size()); ++r) {
    for (int d = 0; d < static_cast<int>(kbtp().entry_directions.size()); ++d) {
      const sorts::ReferencePath* arrival = set.find(sorts::PathKind::kArrival, r, d);
      ASSERT_NE(arrival, nullptr);
      EXPECT_NE(set.find(sorts::PathKind::kDeparture, r, d), nullptr);
      const int n = arrival->size();
      ASSERT_GE(n, 2);
      const Eigen::Vector3d end = arrival->points.col(n - 1), before = arrival->points.col(n - 2);
      const double heading = std::atan2(end.y() - before.y(), end.x() - before.x());
      EXPECT_TRUE(kbtp().in_goal(r, end, heading)) << "arrival " << r << " " << d;
    }
  }
}
