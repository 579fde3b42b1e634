// The stabilised-approach landing: one definition for the planner's terminal
// test and the self-play judge (bound to Python as sorts._core).
//
// An aircraft lands on a runway when it crosses the landing gate (a line
// across the extended centreline, by default the threshold) having been
// established on final without a break over at least the last
// min_established metres of along-track distance. A sample is established
// when it is
//   - on the final approach: between final_max before and past_threshold_max
//     past the threshold,
//   - inside a funnel around the extended centreline (cross_track at the
//     threshold, widening by cross_track_per_m per metre out),
//   - tracking the runway heading within course_tolerance (ground track, so
//     a crab into a crosswind is aligned),
//   - not climbing faster than max_climb,
//   - not above the glide path plus above_glide_path, nor below height_min,
//     nor above pattern altitude.
// The numbers live in config/airport.yaml (`landing`) with their sources; the
// real arrivals of TrajAir all land by this definition, and cut-ins (a 30 deg
// intercept 400 m out, a turn onto final over the threshold, a pass above the
// glide path) do not (gtest and pytest).
#pragma once

#include <limits>

#include <Eigen/Core>

namespace sorts {

struct Airport;

struct LandingCriteria {
  double min_established = 402.0;    // [m] established over at least this before the gate
  double gate_along = 0.0;           // [m] the gate, this far before the threshold
  double final_max = 10000.0;        // [m] farthest out a sample counts as on final
  double past_threshold_max = 300.0; // [m] samples this far past the threshold still count
  double cross_track = 30.0;         // [m] funnel half-width at the threshold
  double cross_track_per_m = 0.05;   // [m/m] its widening per metre out
  double course_tolerance = 0.2618;  // [rad] |ground track - landing heading|
  double glide_path = 0.05236;       // [rad] glide-path angle from the threshold
  double above_glide_path = 60.0;    // [m] most height above the glide path
  double height_min = -150.0;        // [m] least height above field elevation
  double max_climb = 1.5;            // [m/s] most rate of climb
};

// A sample in the frame of a runway's final approach.
struct FinalCoordinates {
  double along = 0.0;         // [m] before the threshold, on the approach side (negative past it)
  double cross = 0.0;         // [m] from the extended centreline, signed (left of the landing direction +)
  double height = 0.0;        // [m] above field elevation
  double course_error = 0.0;  // [rad] ground track - landing heading, wrapped to (-pi, pi]
};

// Where an aircraft stands in its approach: fed one sample at a time, in
// time order. A value type: the planner keeps one per tree agent and node.
struct ApproachProgress {
  // Along-track distance [m] of the first sample of the current unbroken run
  // of established samples; NaN while not established.
  double established_since = std::numeric_limits<double>::quiet_NaN();
  double last_along = std::numeric_limits<double>::quiet_NaN();  // of the previous sample
  bool established() const { return established_since == established_since; }  // not NaN
  // Along-track distance established so far, 0 when not established.
  double established_length() const { return established() ? established_since - last_along : 0.0; }
};

// Throws std::out_of_range for a bad runway index.
FinalCoordinates final_coordinates(const Airport& airport, int runway, const Eigen::Vector3d& position,
                                   double course);
bool established_on_final(const Airport& airport, const FinalCoordinates& c, double vertical_rate);
// Feeds one sample (position, ground track [rad], rate of climb [m/s]);
// true when this sample completes a landing (crosses the gate established,
// long enough). Non-finite input breaks the run and never lands.
bool advance_approach(const Airport& airport, int runway, ApproachProgress& progress,
                      const Eigen::Vector3d& position, double course, double vertical_rate);
// Over a whole track (3 x N positions with per-sample course and rate of
// climb): the index of the sample that completes the first landing, -1 when
// none does; `progress` (optional) gets the state at that sample.
int first_landing(const Airport& airport, int runway, const Eigen::Matrix3Xd& positions,
                  const Eigen::VectorXd& course, const Eigen::VectorXd& vertical_rate,
                  ApproachProgress* progress = nullptr);
// A recorded track that ends before the gate (ADS-B coverage ends low over
// the field: 4 of the 16 real arrivals end 0.36-1.2 km out), continued from
// its last sample along the runway's landing heading, at its last ground
// speed (mean over the last 5 samples) and height, one sample per dt, to
// just past the gate; a track that reaches the gate is returned as it is.
// Used to judge real tracks, never to fly aircraft.
Eigen::Matrix3Xd continue_to_gate(const Airport& airport, int runway, const Eigen::Matrix3Xd& track, double dt);
// Ground track and rate of climb of a track sampled every dt seconds, by
// central differences (course over +-2 samples, rate of climb over +-5:
// ADS-B positions are noisy by 3-25 m and its altitudes step by 25 ft),
// one-sided at the ends. A track of one sample gets course 0, climb 0.
void track_course_and_climb(const Eigen::Matrix3Xd& positions, double dt, Eigen::VectorXd& course,
                            Eigen::VectorXd& vertical_rate);

}  // namespace sorts
