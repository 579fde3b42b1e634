// The planner's tracks of the aircraft it sees: 1 Hz position histories
// (the intent model's sampling) kept from traffic pictures of any rate, and
// what to do when the pictures come through ADS-B: a state stamped before
// its picture (latency) is carried forward to the picture's time, an
// aircraft missing from pictures for up to coast_s is predicted on along
// its last ground velocity, and when it is back the samples it missed are
// filled in on the straight line between, so a history never jumps. Plain
// data in and out, no ROS types; the planner node feeds it sorts/Traffic.
#pragma once

#include <deque>
#include <limits>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "sorts/situation.h"

namespace sorts {

// One aircraft as a picture shows it.
struct ObservedAircraft {
  int id = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] map, z MSL
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // [m/s] ground velocity (zero when unknown)
  double stamp = 0.0;  // [s] the instant the state describes (0: the picture's)
  double heading = 0.0, airspeed = 0.0, vertical_rate = 0.0;
  bool on_runway = false;
};

struct TrackConfig {
  double history_dt = 1.0;  // [s] between history samples
  int history_keep = 30;    // samples kept per aircraft
  double timeout_s = 5.0;   // a track unseen for longer starts over (and is forgotten)
  double coast_s = 0.0;     // predict a missing aircraft on for this long (0: missing means gone)
  double max_latency_s = 5.0;  // older states are taken as they are (a clock problem, not latency)
};

class TrafficTracks {
 public:
  explicit TrafficTracks(TrackConfig config = {});

  const TrackConfig& config() const { return config_; }
  void clear() { tracks_.clear(); }

  // Where an aircraft is at picture time t: a state stamped before t (by up
  // to max_latency_s) carried forward along its ground velocity; otherwise
  // as it is.
  Eigen::Vector3d position_at(const ObservedAircraft& a, double t) const;

  // One picture at time t with these (finite) aircraft.
  void observe(double t, const std::vector<ObservedAircraft>& aircraft);

  // The history of an aircraft of the last picture, oldest first, ending at
  // its position now (at t); {now} when it has no track.
  std::vector<Eigen::Vector3d> history(int id, double t, const Eigen::Vector3d& now) const;

  // First time the aircraft was seen on the runway in its current roll-out,
  // NaN when it is not on the runway or unknown.
  double on_runway_since(int id) const;

  // The aircraft seen within coast_s but not in the picture at t (`present`
  // ids), except `ego_id` and those last seen on the runway, as agents
  // predicted on along their last ground velocity (history continued at
  // 1 Hz the same way), in id order; goal_runway is set to `goal_runway`.
  std::vector<AgentInput> coast(double t, const std::vector<int>& present, int ego_id, int goal_runway) const;

 private:
  struct Track {
    std::deque<Eigen::Vector3d> samples;  // history_dt apart, oldest first
    Eigen::Vector3d latest = Eigen::Vector3d::Zero();
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    double heading = 0.0, airspeed = 0.0, vertical_rate = 0.0;
    bool on_runway = false;
    double last_time = -1.0;         // last picture with the aircraft
    double last_sample_time = -1.0;  // time of samples.back()
    double on_runway_since = std::numeric_limits<double>::quiet_NaN();
  };
  void trim(Track& tr) const;

  TrackConfig config_;
  std::map<int, Track> tracks_;  // ordered: coasting and iteration do not depend on hash order
};

}  // namespace sorts
