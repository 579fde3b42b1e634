// Small helpers to sample motion on the primitive time grid: one primitive
// flown from a pose (at a sample or any time in between), and straight
// constant-velocity motion. The planner uses them for the other aircraft's
// motion, intent histories and closed-loop execution.
#pragma once

#include <Eigen/Core>

#include "sorts/pose.h"
#include "sorts/primitive_library.h"

namespace sorts {

// Pose after flying primitive `id` from `start` for t seconds, 0 <= t <=
// duration (clamped), by linear interpolation between the library's samples
// (exact at the samples) and the exact heading.
Pose primitive_pose_at(const PrimitiveLibrary& library, int id, const Pose& start, double t);

// The library's samples of primitive `id` flown from `start`, written to
// x, y, z (library.samples() entries each).
void place_primitive(const PrimitiveLibrary& library, int id, const Pose& start, double* x, double* y,
                     double* z);

// Straight flight at constant heading, horizontal speed and vertical rate
// from `start`, sampled at t0 + library.sample_time(k).
void constant_velocity_samples(const PrimitiveLibrary& library, const Eigen::Vector3d& start,
                               double heading, double airspeed, double vertical_rate, double t0,
                               double* x, double* y, double* z);

}  // namespace sorts
