// Reference paths (the paper's tau_R): one arrival path per (entry direction,
// runway) and one departure path per (runway, exit direction), built from
// traffic data by `sorts refpaths build` and stored as a small CSV file (see
// README, "Reference-path file"). The planner's reference module scores a
// primitive by how far its 20 samples lie from the ego's path; the functions
// below compute those distances without allocating, since they run for every
// primitive of every expanded node.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sorts/airport.h"
#include "sorts/primitive_library.h"

namespace sorts {

enum class PathKind : int { kArrival = 0, kDeparture = 1 };
constexpr int kNumPathKinds = 2;
const char* path_kind_name(PathKind kind);  // "arrival" / "departure"

// A polyline in the map frame, with its cumulative 3D arc length and
// bounding spheres of runs of kChunk segments, which let closest_point skip
// most of a long path exactly (a chunk whose sphere is farther than the best
// distance so far cannot hold the closest point).
struct ReferencePath {
  static constexpr int kChunk = 16;  // segments per bounding sphere

  PathKind kind = PathKind::kArrival;
  int runway = -1;     // index into Airport::runways
  int direction = -1;  // index into Airport::entry_directions
  Eigen::Matrix3Xd points;      // 3 x M, [m], z MSL; M >= 2
  Eigen::VectorXd arc_length;   // M, [m], arc_length(0) = 0, non-decreasing
  Eigen::Matrix3Xd chunk_centre;  // centre of chunk c (segments [c * kChunk, (c + 1) * kChunk))
  Eigen::VectorXd chunk_radius;   // radius holding all of the chunk's vertices
  // A loop (its last point is its first, like a runway's pattern circuit):
  // arc lengths past its end go round again, so an aircraft walked past the
  // threshold along the circuit is compared with the runway ahead, not held
  // at the threshold point (which taught p_r to point at it, #14).
  bool closed = false;

  // Builds from points (3 x M, M >= 2): fills arc_length and the chunk spheres.
  static ReferencePath from_points(PathKind kind, int runway, int direction, const Eigen::Matrix3Xd& points);

  int size() const { return static_cast<int>(points.cols()); }
  double length() const { return arc_length(arc_length.size() - 1); }
  // The point at arc length s, clamped to the path's ends (a closed path:
  // s past the end wraps round to its start).
  Eigen::Vector3d at(double s) const;
};

// Where a point projects onto a path: the closest point of the polyline.
struct PathProjection {
  double distance = 0.0;    // [m] 3D Euclidean distance to the closest point
  double arc_length = 0.0;  // [m] arc length of that closest point
  int segment = 0;          // the closest point lies on segment [segment, segment + 1]
};

// Closest point of the polyline to p (exact point-to-segment, 3D; the first
// of equally close segments). Chunks are pruned by their bounding spheres, so
// only the segments near p are tested; no allocation.
PathProjection closest_point(const ReferencePath& path, const Eigen::Vector3d& p);
inline double distance_to_path(const ReferencePath& path, const Eigen::Vector3d& p) {
  return closest_point(path, p).distance;
}

// Mean over the trajectory's samples (columns of a 3 x N matrix, e.g. a
// placed 20-sample primitive) of each sample's closest-point distance to the
// path [m]. This is what feeds p_r: it measures how far the motion strays
// from the path, whatever the speed along it. 0 for an empty trajectory.
// (Pass a Matrix3Xd, a fixed-size Matrix<double, 3, N> or a column block of
// one: other layouts make Eigen::Ref copy into a temporary, which allocates.)
double mean_closest_distance(const ReferencePath& path, const Eigen::Ref<const Eigen::Matrix3Xd>& trajectory);

// Mean distance [m] between the trajectory and the path *walked in step*:
// sample 0 is compared with its closest point on the path (arc length s0),
// sample k with the path point at s0 + (the trajectory's own 3D arc length up
// to sample k), clamped at the path's end. Unlike mean_closest_distance it
// also penalises flying the path backwards; it is the resolution-free form of
// comparing index by index with a path sampled at the trajectory's speed.
// vertical_weight scales each sample's altitude difference before its norm
// (the walk's arc lengths stay 3D Euclidean): > 1 makes height errors count
// more than the same horizontal ones, as they do to a pilot on the pattern.
double mean_aligned_distance(const ReferencePath& path, const Eigen::Ref<const Eigen::Matrix3Xd>& trajectory,
                             double vertical_weight = 1.0);

// The same two distances for primitive `row` of placed successors (the
// planner's layout: one row per primitive in x, y, z), without copying it
// into a 3 x N matrix; and for every row at once into `out` (resized only
// when its size differs from the number of primitives).
double mean_closest_distance(const ReferencePath& path, const SuccessorTrajectories& successors, int row);
double mean_aligned_distance(const ReferencePath& path, const SuccessorTrajectories& successors, int row,
                             double vertical_weight = 1.0);
void mean_closest_distances(const ReferencePath& path, const SuccessorTrajectories& successors, Eigen::VectorXd& out);
void mean_aligned_distances(const ReferencePath& path, const SuccessorTrajectories& successors, Eigen::VectorXd& out,
                            double vertical_weight = 1.0);
// The same into `out` of exactly one entry per primitive (std::invalid_argument otherwise).
void mean_aligned_distances(const ReferencePath& path, const SuccessorTrajectories& successors,
                            Eigen::Ref<Eigen::ArrayXd> out, double vertical_weight = 1.0);

// All paths of a file, looked up by integer (kind, runway, direction):
// names are resolved to the airport's indices once, at load time.
class ReferencePathSet {
 public:
  ReferencePathSet() = default;

  // Throws std::runtime_error naming `path` (or `source`) and the line on
  // any malformed input: bad header, wrong column count, unknown kind /
  // runway / direction, non-numeric or non-finite values, indices that are
  // not 0, 1, 2, ... within a path, a path given twice or with one point.
  static ReferencePathSet load(const std::string& path, const Airport& airport);
  static ReferencePathSet parse(const std::string& text, const std::string& source, const Airport& airport);

  // Index of the path for (kind, runway, direction), -1 when there is none
  // or an index is out of range.
  int index(PathKind kind, int runway, int direction) const;
  // nullptr when there is none.
  const ReferencePath* find(PathKind kind, int runway, int direction) const;
  const ReferencePath& path(int index) const { return paths_.at(static_cast<size_t>(index)); }
  int size() const { return static_cast<int>(paths_.size()); }
  const std::vector<ReferencePath>& paths() const { return paths_; }

 private:
  int slot(PathKind kind, int runway, int direction) const;
  std::vector<ReferencePath> paths_;
  std::vector<int> table_;  // slot -> index into paths_, -1 when absent
  int num_runways_ = 0;
  int num_directions_ = 0;
};

}  // namespace sorts
