// The planner's tracks: 1 Hz histories from pictures of any rate, and
// traffic seen through ADS-B (latency carried forward, gaps predicted
// through and filled in, never a jump).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sorts/traffic_tracks.h"

namespace {

// Aircraft `id` flying east at 40 m/s from x = 0 at t = 0, as a picture at t shows it.
sorts::ObservedAircraft east(int id, double t, double stamp = 0.0) {
  sorts::ObservedAircraft a;
  a.id = id;
  const double at = stamp > 0.0 ? stamp : t;
  a.position = {40.0 * at, 1000.0 * id, 700.0};
  a.velocity = {40.0, 0.0, 0.0};
  a.stamp = stamp > 0.0 ? stamp : t;
  a.heading = 0.0;
  a.airspeed = 40.0;
  return a;
}

sorts::TrackConfig adsb() {
  sorts::TrackConfig c;
  c.coast_s = 15.0;
  return c;
}

}  // namespace

TEST(TrafficTracks, KeepsOneSamplePerSecondFromFasterPictures) {
  sorts::TrafficTracks tracks;
  for (int k = 0; k <= 50; ++k) tracks.observe(0.1 * k, {east(1, 0.1 * k)});  // 10 Hz for 5 s
  const std::vector<Eigen::Vector3d> h = tracks.history(1, 5.0, east(1, 5.0).position);
  ASSERT_EQ(h.size(), 6u);  // t = 0, 1, ..., 5
  for (size_t i = 0; i < h.size(); ++i) EXPECT_NEAR(h[i].x(), 40.0 * i, 1e-6);
  // Between samples the history ends at the current position.
  const std::vector<Eigen::Vector3d> mid = tracks.history(1, 5.05, {202.0, 1000.0, 700.0});
  EXPECT_EQ(mid.size(), 7u);
  EXPECT_DOUBLE_EQ(mid.back().x(), 202.0);
  // An unknown aircraft: just its position now.
  EXPECT_EQ(tracks.history(9, 5.0, {1.0, 2.0, 3.0}).size(), 1u);
}

TEST(TrafficTracks, AReportsLatencyIsCarriedForwardAlongItsVelocity) {
  sorts::TrafficTracks tracks(adsb());
  // A report 0.5 s old: where it was then + 0.5 s at 40 m/s = where it is now.
  EXPECT_NEAR(tracks.position_at(east(1, 10.0, 9.5), 10.0).x(), 400.0, 1e-9);
  // The simulator's own states (stamped with their picture) and implausibly old ones stay as they are.
  EXPECT_NEAR(tracks.position_at(east(1, 10.0), 10.0).x(), 400.0, 1e-9);
  EXPECT_NEAR(tracks.position_at(east(1, 10.0, 2.0), 10.0).x(), 80.0, 1e-9);
}

TEST(TrafficTracks, AnAircraftMissingForSecondsIsPredictedOnAndItsHistoryNeverJumps) {
  sorts::TrafficTracks tracks(adsb());
  for (int t = 0; t <= 10; ++t) tracks.observe(t, {east(0, t), east(1, t)});
  // Aircraft 1 drops out for 8 s (an ADS-B outage); the ego (0) stays.
  for (int t = 11; t <= 18; ++t) tracks.observe(t, {east(0, t)});
  std::vector<sorts::AgentInput> coasted = tracks.coast(18.0, {0}, 0, 1);
  ASSERT_EQ(coasted.size(), 1u);
  const sorts::AgentInput& a = coasted[0];
  EXPECT_EQ(a.id, 1);
  EXPECT_EQ(a.goal_runway, 1);
  EXPECT_NEAR(a.pose.position.x(), 40.0 * 18, 1e-6);  // where it would be at 40 m/s
  // Its history goes on at 1 Hz through the gap, ending now.
  for (size_t i = 1; i < a.history.size(); ++i) EXPECT_NEAR(a.history[i].x() - a.history[i - 1].x(), 40.0, 1e-6);
  EXPECT_NEAR(a.history.back().x(), 720.0, 1e-6);
  // The ego is never coasted, nor an aircraft in the picture.
  EXPECT_TRUE(tracks.coast(18.0, {0, 1}, 0, 1).empty());
  EXPECT_TRUE(tracks.coast(18.0, {0}, 1, 1).empty());

  // Back 30 m off its straight line: the missed samples are filled in towards it.
  sorts::ObservedAircraft back = east(1, 19.0);
  back.position.y() += 30.0;
  tracks.observe(19.0, {east(0, 19.0), back});
  const std::vector<Eigen::Vector3d> h = tracks.history(1, 19.0, back.position);
  ASSERT_EQ(h.size(), 20u);  // t = 0 .. 19, one per second
  for (size_t i = 1; i < h.size(); ++i) {
    EXPECT_NEAR(h[i].x() - h[i - 1].x(), 40.0, 1e-6) << i;
    EXPECT_LE(std::abs(h[i].y() - h[i - 1].y()), 30.0 / 9.0 + 1e-6) << i;  // spread over the gap
  }
}

TEST(TrafficTracks, CoastingEndsAfterCoastSecondsAndIsOffWithTrueTraffic) {
  sorts::TrafficTracks tracks(adsb());
  for (int t = 0; t <= 10; ++t) tracks.observe(t, {east(0, t), east(1, t)});
  for (int t = 11; t <= 26; ++t) tracks.observe(t, {east(0, t)});
  EXPECT_TRUE(tracks.coast(26.0, {0}, 0, 1).empty());  // 16 s > coast_s
  // An aircraft last seen on the runway turns off: not coasted.
  sorts::TrafficTracks landed(adsb());
  sorts::ObservedAircraft rolling = east(1, 0.0);
  rolling.on_runway = true;
  landed.observe(0.0, {east(0, 0.0), rolling});
  EXPECT_DOUBLE_EQ(landed.on_runway_since(1), 0.0);
  EXPECT_TRUE(landed.coast(3.0, {0}, 0, 1).empty());
  // Without coast_s (the simulator's true pictures) a missing aircraft is gone.
  sorts::TrafficTracks truth;
  for (int t = 0; t <= 10; ++t) truth.observe(t, {east(0, t), east(1, t)});
  truth.observe(11.0, {east(0, 11.0)});
  EXPECT_TRUE(truth.coast(11.0, {0}, 0, 1).empty());
}

TEST(TrafficTracks, TimeGoingBackStartsTheTracksOver) {
  sorts::TrafficTracks tracks;
  for (int t = 0; t <= 20; ++t) tracks.observe(t, {east(1, t)});
  tracks.observe(0.0, {east(1, 0.0)});  // the simulator was reset
  EXPECT_EQ(tracks.history(1, 0.0, east(1, 0.0).position).size(), 1u);
}
