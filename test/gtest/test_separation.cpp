// Loss-of-separation pruning with FCL: it removes exactly the primitives
// whose swept segments come closer than d to the other aircraft's over the
// same time segments, checked against an independent analytic distance.
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "planner_fixtures.h"
#include "sorts/separation.h"
#include "sorts/trajectory.h"

namespace u = sorts::units;

namespace {

// Distance between 2-D segments ab and cd (0 when they cross).
double point_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}
double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
double segment_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                        const Eigen::Vector2d& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return 0.0;
  return std::min({point_segment(a, c, d), point_segment(b, c, d), point_segment(c, a, b), point_segment(d, a, b)});
}

// Smallest segment distance over the time segments where the altitude
// ranges are within `band`.
double min_distance(const sorts::SuccessorTrajectories& s, int row, const std::vector<double>& ox,
                    const std::vector<double>& oy, const std::vector<double>& oz, double band) {
  double best = 1e18;
  for (int k = 0; k + 1 < static_cast<int>(s.x.cols()); ++k) {
    const double alo = std::min(s.z(row, k), s.z(row, k + 1)), ahi = std::max(s.z(row, k), s.z(row, k + 1));
    const double blo = std::min(oz[k], oz[k + 1]), bhi = std::max(oz[k], oz[k + 1]);
    if (std::max(alo, blo) - std::min(ahi, bhi) >= band) continue;
    best = std::min(best, segment_distance({s.x(row, k), s.y(row, k)}, {s.x(row, k + 1), s.y(row, k + 1)},
                                           {ox[k], oy[k]}, {ox[k + 1], oy[k + 1]}));
  }
  return best;
}

struct Case {
  sorts::SuccessorTrajectories succ;
  std::vector<double> ox, oy, oz;
  sorts::ObstacleSet obstacles;
  sorts::Pose start;
};

// Ego at the origin heading east; the other aircraft crosses from the north.
Case crossing(double other_altitude) {
  const auto& lib = fixtures::library();
  Case c;
  c.start.position = {0.0, 0.0, 700.0};
  lib.place_all(c.start, c.succ);
  const int S = lib.samples();
  c.ox.resize(S);
  c.oy.resize(S);
  c.oz.resize(S);
  sorts::constant_velocity_samples(lib, {900.0, 1200.0, other_altitude}, -u::kPi / 2, 50.0, 0.0, 0.0, c.ox.data(),
                                   c.oy.data(), c.oz.data());
  c.obstacles.reset(S);
  double* x = c.obstacles.add_x();
  std::copy(c.ox.begin(), c.ox.end(), x);
  std::copy(c.oy.begin(), c.oy.end(), c.obstacles.last_y());
  std::copy(c.oz.begin(), c.oz.end(), c.obstacles.last_z());
  c.obstacles.finish_last();
  return c;
}

}  // namespace

TEST(Separation, PrunesExactlyThePrimitivesThatComeCloserThanD) {
  const auto& lib = fixtures::library();
  Case c = crossing(700.0);
  sorts::SeparationChecker checker(sorts::SeparationConfig{}, lib);
  std::vector<uint8_t> pruned(static_cast<size_t>(lib.size()));
  const int n = checker.prune(c.start.position, c.succ, c.obstacles, pruned.data());
  int expected = 0, compared = 0;
  for (int i = 0; i < lib.size(); ++i) {
    const double dist = min_distance(c.succ, i, c.ox, c.oy, c.oz, 1e18);
    if (dist < 500.0) ++expected;
    if (std::abs(dist - 500.0) < 1.0) continue;  // too close to the threshold to call
    ++compared;
    EXPECT_EQ(pruned[static_cast<size_t>(i)] != 0, dist < 500.0) << "primitive " << i << " distance " << dist;
  }
  EXPECT_GT(compared, 240);
  EXPECT_GT(n, 20);    // the case is not trivial: some branches collide ...
  EXPECT_LT(n, 230);   // ... and some do not
  EXPECT_NEAR(n, expected, 2);
  EXPECT_GT(checker.fcl_queries(), 0);  // the ambiguous band went to FCL
}

TEST(Separation, FarAwayTrafficNeedsNoFcl) {
  const auto& lib = fixtures::library();
  Case c = crossing(700.0);
  // The same crossing 8 km further north.
  c.obstacles.reset(lib.samples());
  double* x = c.obstacles.add_x();
  for (int k = 0; k < lib.samples(); ++k) {
    x[k] = c.ox[k];
    c.obstacles.last_y()[k] = c.oy[k] + 8000.0;
    c.obstacles.last_z()[k] = c.oz[k];
  }
  c.obstacles.finish_last();
  sorts::SeparationChecker checker(sorts::SeparationConfig{}, lib);
  std::vector<uint8_t> pruned(static_cast<size_t>(lib.size()));
  EXPECT_EQ(checker.prune(c.start.position, c.succ, c.obstacles, pruned.data()), 0);
  EXPECT_EQ(checker.fcl_queries(), 0);
}

TEST(Separation, VerticalBandIgnoresTrafficWellAboveOrBelow) {
  const auto& lib = fixtures::library();
  Case c = crossing(700.0 + 600.0);
  std::vector<uint8_t> pruned(static_cast<size_t>(lib.size()));
  sorts::SeparationChecker horizontal_only(sorts::SeparationConfig{}, lib);
  EXPECT_GT(horizontal_only.prune(c.start.position, c.succ, c.obstacles, pruned.data()), 20);
  sorts::SeparationConfig band;
  band.vertical_band = 300.0;
  sorts::SeparationChecker banded(band, lib);
  const int n = banded.prune(c.start.position, c.succ, c.obstacles, pruned.data());
  // A primitive climbs at most ~100 m in 20 s (1000 ft/min), so traffic 600 m
  // above never comes within a 300 m band.
  EXPECT_EQ(n, 0);
  // With a band wide enough to include climbing primitives, exactly those within it are pruned.
  band.vertical_band = 550.0;
  sorts::SeparationChecker wide(band, lib);
  const int m = wide.prune(c.start.position, c.succ, c.obstacles, pruned.data());
  int expected = 0;
  for (int i = 0; i < lib.size(); ++i) {
    const double dist = min_distance(c.succ, i, c.ox, c.oy, c.oz, 550.0);
    if (std::abs(dist - 500.0) < 1.0) continue;
    EXPECT_EQ(pruned[static_cast<size_t>(i)] != 0, dist < 500.0) << "primitive " << i;
    expected += dist < 500.0;
  }
  EXPECT_GT(m, 0);
  EXPECT_NEAR(m, expected, 2);
}

TEST(Separation, RejectsBadConfig) {
  sorts::SeparationConfig c;
  c.horizontal = 0.0;
  EXPECT_THROW(sorts::SeparationChecker(c, fixtures::library()), std::invalid_argument);
}
