// Loss-of-separation checks between an agent's candidate primitives and the
// motion of the other aircraft over the same time span, with FCL.
//
// Geometry. Both motions are sampled on the same time grid (the primitive's
// samples, about 1 s apart). For every time segment [t_k, t_k+1] each
// aircraft sweeps a straight segment; its swept volume, inflated by d/2, is a
// capsule of radius d/2 around it. Two aircraft lose separation in that time
// segment when their capsules intersect, i.e. when the two swept segments come
// closer than d. Separation is horizontal (the paper's metric: 0.5 km), so
// the capsules live in the horizontal plane (z = 0). With a vertical band h
// a pair whose altitude ranges over the time segment are more than h apart
// does not conflict. Comparing whole swept segments rather than positions at
// equal times is conservative by at most the distance flown in one segment
// (~60 m at 120 kt), which errs on the safe side.
//
// Speed. Before FCL is asked, cheap tests settle almost every pair: the
// bounding circle of the whole successor fan against the obstacle's, then
// of each primitive (half its path length around the midpoint of its ends),
// per segment the bounding circles of the two segments (certainly apart), and
// the distance at equal sample times (certainly in conflict, since the
// segment distance can only be smaller). FCL only sees the ambiguous band,
// and its answer decides; the cheap tests never change the result.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "sorts/primitive_library.h"

namespace sorts {

struct SeparationConfig {
  double horizontal = 500.0;  // d [m], minimum horizontal separation
  // h [m]: pairs more than h apart vertically are separated. <= 0 or infinity: ignore altitude.
  double vertical_band = std::numeric_limits<double>::infinity();
  bool vertical_band_enabled() const {
    return vertical_band > 0.0 && vertical_band < std::numeric_limits<double>::infinity();
  }
};

// The other aircraft's motion over one time span: `samples` positions each on
// the primitive time grid. Storage is kept between uses (no allocation once
// warmed up).
class ObstacleSet {
 public:
  void reset(int samples);
  // Appends an obstacle; returns x, y, z arrays of `samples` entries each to fill,
  // then call finish_last().
  double* add_x();
  double* last_y();
  double* last_z();
  void finish_last();
  int size() const { return count_; }
  int samples() const { return samples_; }
  const double* x(int i) const { return data_.data() + static_cast<size_t>(i) * 3 * samples_; }
  const double* y(int i) const { return x(i) + samples_; }
  const double* z(int i) const { return x(i) + 2 * samples_; }
  // Bounding circle (horizontal) and altitude range of obstacle i.
  const Eigen::Vector2d& center(int i) const { return bounds_[static_cast<size_t>(i)].center; }
  double radius(int i) const { return bounds_[static_cast<size_t>(i)].radius; }
  double z_min(int i) const { return bounds_[static_cast<size_t>(i)].z_min; }
  double z_max(int i) const { return bounds_[static_cast<size_t>(i)].z_max; }

 private:
  struct Bounds {
    Eigen::Vector2d center;
    double radius, z_min, z_max;
  };
  int samples_ = 0, count_ = 0;
  std::vector<double> data_;
  std::vector<Bounds> bounds_;
};

class SeparationChecker {
 public:
  // Throws std::invalid_argument for a non-positive or non-finite d.
  SeparationChecker(const SeparationConfig& config, const PrimitiveLibrary& library);
  ~SeparationChecker();
  SeparationChecker(const SeparationChecker&) = delete;
  SeparationChecker& operator=(const SeparationChecker&) = delete;

  const SeparationConfig& config() const { return config_; }

  // conflict[i] = 1 when primitive i of `successors` (flown from `start`)
  // loses separation with any obstacle, else 0. Returns the number of conflicts.
  int prune(const Eigen::Vector3d& start, const SuccessorTrajectories& successors,
            const ObstacleSet& obstacles, uint8_t* conflict);

  // One pair of trajectories on the same time grid, n samples each.
  bool conflict(const double* ax, const double* ay, const double* az, const double* bx,
                const double* by, const double* bz, int n);

  // How often FCL was asked (the rest was settled by the cheap tests).
  long fcl_queries() const { return fcl_queries_; }

 private:
  bool fcl_segments_collide(double ax0, double ay0, double ax1, double ay1, double bx0, double by0,
                            double bx1, double by1);

  SeparationConfig config_;
  double fan_radius_ = 0.0;  // max horizontal distance any primitive reaches from its start
  double fan_z_lo_ = 0.0, fan_z_hi_ = 0.0;
  std::vector<double> path_length_;  // horizontal path length of each primitive [m]
  long fcl_queries_ = 0;
  struct Fcl;
  std::unique_ptr<Fcl> fcl_;  // FCL shapes, reused for every query
};

}  // namespace sorts
