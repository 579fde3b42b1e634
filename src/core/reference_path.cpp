#include "sorts/reference_path.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sorts {

namespace {

constexpr const char* kHeader = "kind,runway,direction,index,x_m,y_m,z_m";

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

[[noreturn]] void fail(const std::string& source, int line, const std::string& why) {
  throw std::runtime_error(source + ":" + std::to_string(line) + ": " + why);
}

double parse_number(const std::string& field, const std::string& source, int line, const char* what) {
  if (field.empty()) fail(source, line, std::string("empty ") + what);
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size() || errno == ERANGE)
    fail(source, line, std::string(what) + " '" + field + "' is not a number");
  if (!std::isfinite(v)) fail(source, line, std::string(what) + " '" + field + "' is not finite");
  return v;
}

// Squared distance from p to segment [a, b] and the segment parameter in [0, 1].
inline double segment_distance2(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& p,
                                double* u) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;  // a zero-length segment is a point
  t = std::clamp(t, 0.0, 1.0);
  *u = t;
  return (a + t * ab - p).squaredNorm();
}

void finish_path(ReferencePath& path, std::vector<double>& xyz, const std::string& source, int line) {
  const int m = static_cast<int>(xyz.size() / 3);
  if (m < 2) fail(source, line, "path has a single point (a path needs at least 2)");
  path = ReferencePath::from_points(path.kind, path.runway, path.direction,
                                    Eigen::Map<const Eigen::Matrix3Xd>(xyz.data(), 3, m));
  xyz.clear();
}

// Trajectory samples seen through one interface: columns of a 3 x N matrix,
// or row `row` of the planner's x / y / z successor arrays.
struct MatrixSamples {
  const Eigen::Ref<const Eigen::Matrix3Xd>& m;
  int size() const { return static_cast<int>(m.cols()); }
  Eigen::Vector3d operator()(int k) const { return m.col(k); }
};
struct SuccessorSamples {
  const SuccessorTrajectories& s;
  int row;
  int size() const { return static_cast<int>(s.x.cols()); }
  Eigen::Vector3d operator()(int k) const { return {s.x(row, k), s.y(row, k), s.z(row, k)}; }
};

template <class Samples>
double mean_closest(const ReferencePath& path, const Samples& traj) {
  const int n = traj.size();
  if (n == 0) return 0.0;
  double sum = 0.0;
  for (int k = 0; k < n; ++k) sum += closest_point(path, traj(k)).distance;
  return sum / n;
}

// The point at arc length s on the segment ending at vertex i (the first
// vertex with arc length > s): ReferencePath::at and at_forward share it.
Eigen::Vector3d point_before_vertex(const ReferencePath& path, int i, double s) {
  const double seg = path.arc_length(i) - path.arc_length(i - 1);
  const double t = seg > 0.0 ? (s - path.arc_length(i - 1)) / seg : 0.0;
  return path.points.col(i - 1) + t * (path.points.col(i) - path.points.col(i - 1));
}

// ReferencePath::at(s) for a non-decreasing sequence of s: the vertex search
// resumes at `vertex` (the last answer) instead of bisecting the whole path.
// Same segment, same arithmetic, so the same point as at(s).
Eigen::Vector3d at_forward(const ReferencePath& path, double s, int& vertex) {
  const int m = path.size();
  if (!(s > 0.0)) return path.points.col(0);  // also NaN
  if (s >= path.length()) {
    if (!path.closed) return path.points.col(m - 1);
    s = std::fmod(s, path.length());  // round again: the search restarts once, then resumes
    if (vertex > 1 && path.arc_length(vertex - 1) > s) vertex = 1;
  }
  int i = vertex;
  while (i < m && path.arc_length(i) <= s) ++i;  // first vertex with arc length > s
  vertex = i;
  return point_before_vertex(path, i, s);
}

// The aligned walk from traj(0)'s projection onto the path (arc length s0
// on segment `segment`): every later s is at least s0, so the vertex search
// may start at that segment's first vertex (arc length <= s0).
template <class Samples>
double mean_aligned_from(const ReferencePath& path, const Samples& traj, const PathProjection& start,
                         double vertical_weight) {
  const int n = traj.size();
  if (n == 0) return 0.0;
  Eigen::Vector3d prev = traj(0);
  double s = start.arc_length;
  double sum = 0.0;
  int vertex = std::max(start.segment, 0);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d p = traj(k);
    s += (p - prev).norm();
    Eigen::Vector3d e = p - at_forward(path, s, vertex);
    e.z() *= vertical_weight;
    sum += e.norm();
    prev = p;
  }
  return sum / n;
}

template <class Samples>
double mean_aligned(const ReferencePath& path, const Samples& traj, double vertical_weight) {
  if (traj.size() == 0) return 0.0;
  return mean_aligned_from(path, traj, closest_point(path, traj(0)), vertical_weight);
}

// mean_aligned_distances for rows placed by PrimitiveLibrary::place_all, the
// planner's case (every row of every expanded node): all rows start at one
// point, and their arc lengths are the library's body-frame ones, so the
// path points they are compared with (at s0 + arc) depend only on the arc
// row. They are looked up once per group of rows sharing it (a turn and its
// mirror image, a climb and the descent at its rate: 80 groups of the 252
// default primitives) instead of once per row, and each row's distances are then
// one vectorised pass. The same quantities as the definition's walk; the
// arc lengths come from the body frame, so sums differ by float rounding
// (1e-12 m; gtest). False (nothing written) when the rows do not fit the
// fast path (a NaN start, more samples than the stack buffer holds).
constexpr int kMaxGroupSamples = 128;

bool aligned_distances_by_group(const ReferencePath& path, const SuccessorTrajectories& successors,
                                Eigen::Ref<Eigen::ArrayXd> out, double vertical_weight) {
  const PrimitiveLibrary& lib = *successors.placed_from;
  const int rows = static_cast<int>(successors.x.rows()), n = static_cast<int>(successors.x.cols());
  if (rows != lib.size() || n != lib.samples() || n > kMaxGroupSamples) return false;
  const Eigen::Vector3d p0(successors.x(0, 0), successors.y(0, 0), successors.z(0, 0));
  if (!p0.allFinite()) return false;
  const PathProjection start = closest_point(path, p0);
  const SuccessorTrajectories::Rows& arc = lib.body_arc_length();
  const std::vector<int>& members = lib.arc_group_members();
  const std::vector<int>& group_start = lib.arc_group_start();
  using Samples = Eigen::Array<double, Eigen::Dynamic, 1, 0, kMaxGroupSamples, 1>;
  Samples rx(n), ry(n), rz(n);  // the group's path points, on the stack
  const double w2 = vertical_weight * vertical_weight;
  for (size_t g = 0; g + 1 < group_start.size(); ++g) {
    const int first = members[static_cast<size_t>(group_start[g])];
    int vertex = std::max(start.segment, 0);
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d q = at_forward(path, start.arc_length + arc(first, k), vertex);
      rx(k) = q.x();
      ry(k) = q.y();
      rz(k) = q.z();
    }
    for (int m = group_start[g]; m < group_start[g + 1]; ++m) {
      const int r = members[static_cast<size_t>(m)];
      const auto x = successors.x.row(r).transpose(), y = successors.y.row(r).transpose(),
                 z = successors.z.row(r).transpose();
      out(r) = ((x - rx).square() + (y - ry).square() + w2 * (z - rz).square()).sqrt().sum() / n;
    }
  }
  return true;
}

void check_rows(const SuccessorTrajectories& s, int row) {
  if (row < 0 || row >= s.x.rows()) throw std::out_of_range("successor row " + std::to_string(row) + " out of range");
}

}  // namespace

ReferencePath ReferencePath::from_points(PathKind kind, int runway, int direction, const Eigen::Matrix3Xd& pts) {
  const int m = static_cast<int>(pts.cols());
  if (m < 2) throw std::invalid_argument("a reference path needs at least 2 points");
  ReferencePath path;
  path.kind = kind;
  path.runway = runway;
  path.direction = direction;
  path.points = pts;
  path.arc_length.resize(m);
  path.arc_length(0) = 0.0;
  for (int i = 1; i < m; ++i)
    path.arc_length(i) = path.arc_length(i - 1) + (pts.col(i) - pts.col(i - 1)).norm();
  path.closed = path.length() > 0.0 && (pts.col(m - 1) - pts.col(0)).norm() < 1e-6;
  const int segments = m - 1;
  const int chunks = (segments + kChunk - 1) / kChunk;
  path.chunk_centre.resize(3, chunks);
  path.chunk_radius.resize(chunks);
  for (int c = 0; c < chunks; ++c) {
    const int first = c * kChunk, last = std::min(first + kChunk, segments);  // vertices first..last
    const Eigen::Vector3d centre = pts.middleCols(first, last - first + 1).rowwise().mean();
    double r = 0.0;
    for (int i = first; i <= last; ++i) r = std::max(r, (pts.col(i) - centre).norm());
    path.chunk_centre.col(c) = centre;
    path.chunk_radius(c) = r;
  }
  return path;
}

const char* path_kind_name(PathKind kind) { return kind == PathKind::kArrival ? "arrival" : "departure"; }

Eigen::Vector3d ReferencePath::at(double s) const {
  const int m = size();
  if (!(s > 0.0)) return points.col(0);  // also NaN
  if (s >= length()) {
    if (!closed) return points.col(m - 1);
    s = std::fmod(s, length());
  }
  // First vertex with arc length > s; the segment before it holds s.
  const double* begin = arc_length.data();
  const int i = static_cast<int>(std::upper_bound(begin, begin + m, s) - begin);
  return point_before_vertex(*this, i, s);
}

PathProjection closest_point(const ReferencePath& path, const Eigen::Vector3d& p) {
  const int segments = path.size() - 1;
  const int chunks = static_cast<int>(path.chunk_radius.size());
  PathProjection best;
  double best2 = std::numeric_limits<double>::infinity();
  auto scan = [&](int c) {
    const int first = c * ReferencePath::kChunk, last = std::min(first + ReferencePath::kChunk, segments);
    for (int i = first; i < last; ++i) {
      double u = 0.0;
      const double d2 = segment_distance2(path.points.col(i), path.points.col(i + 1), p, &u);
      if (d2 < best2 || (d2 == best2 && i < best.segment)) {
        best2 = d2;
        best.segment = i;
        best.arc_length = path.arc_length(i) + u * (path.arc_length(i + 1) - path.arc_length(i));
      }
    }
  };
  // Seed with the chunk whose sphere is nearest, then visit only chunks whose
  // sphere could still hold something at least as close.
  int seed = 0;
  double seed_bound = std::numeric_limits<double>::infinity();
  for (int c = 0; c < chunks; ++c) {
    const double bound = (p - path.chunk_centre.col(c)).norm() - path.chunk_radius(c);
    if (bound < seed_bound) {
      seed_bound = bound;
      seed = c;
    }
  }
  scan(seed);
  for (int c = 0; c < chunks; ++c) {
    if (c == seed) continue;
    const double bound = (p - path.chunk_centre.col(c)).norm() - path.chunk_radius(c);
    if (bound <= 0.0 || bound * bound <= best2) scan(c);
  }
  best.distance = std::sqrt(best2);
  return best;
}

double mean_closest_distance(const ReferencePath& path, const Eigen::Ref<const Eigen::Matrix3Xd>& trajectory) {
  return mean_closest(path, MatrixSamples{trajectory});
}

double mean_aligned_distance(const ReferencePath& path, const Eigen::Ref<const Eigen::Matrix3Xd>& trajectory,
                             double vertical_weight) {
  return mean_aligned(path, MatrixSamples{trajectory}, vertical_weight);
}

double mean_closest_distance(const ReferencePath& path, const SuccessorTrajectories& successors, int row) {
  check_rows(successors, row);
  return mean_closest(path, SuccessorSamples{successors, row});
}

double mean_aligned_distance(const ReferencePath& path, const SuccessorTrajectories& successors, int row,
                             double vertical_weight) {
  check_rows(successors, row);
  return mean_aligned(path, SuccessorSamples{successors, row}, vertical_weight);
}

void mean_closest_distances(const ReferencePath& path, const SuccessorTrajectories& successors, Eigen::VectorXd& out) {
  const int rows = static_cast<int>(successors.x.rows());
  if (out.size() != rows) out.resize(rows);
  for (int r = 0; r < rows; ++r) out(r) = mean_closest(path, SuccessorSamples{successors, r});
}

void mean_aligned_distances(const ReferencePath& path, const SuccessorTrajectories& successors, Eigen::VectorXd& out,
                            double vertical_weight) {
  const int rows = static_cast<int>(successors.x.rows());
  if (out.size() != rows) out.resize(rows);
  mean_aligned_distances(path, successors, Eigen::Ref<Eigen::ArrayXd>(out.array()), vertical_weight);
}

void mean_aligned_distances(const ReferencePath& path, const SuccessorTrajectories& successors,
                            Eigen::Ref<Eigen::ArrayXd> out, double vertical_weight) {
  const int rows = static_cast<int>(successors.x.rows());
  if (out.size() != rows) throw std::invalid_argument("mean_aligned_distances: out has the wrong size");
  if (successors.x.cols() == 0) {
    out.setZero();
    return;
  }
  if (successors.placed_from != nullptr && aligned_distances_by_group(path, successors, out, vertical_weight)) return;
  // Successors start where the node is, so their first samples are all the
  // same point: project it once, not once per primitive (the planner's
  // hottest loop), and again only where a row starts elsewhere.
  Eigen::Vector3d first(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
  PathProjection start;
  for (int r = 0; r < rows; ++r) {
    const SuccessorSamples traj{successors, r};
    const Eigen::Vector3d p0 = traj(0);
    if (!(p0 == first)) {  // NaN never equals: a NaN start is projected each time, as before
      first = p0;
      start = closest_point(path, p0);
    }
    out(r) = mean_aligned_from(path, traj, start, vertical_weight);
  }
}

int ReferencePathSet::slot(PathKind kind, int runway, int direction) const {
  if (runway < 0 || runway >= num_runways_ || direction < 0 || direction >= num_directions_) return -1;
  return (static_cast<int>(kind) * num_runways_ + runway) * num_directions_ + direction;
}

int ReferencePathSet::index(PathKind kind, int runway, int direction) const {
  const int s = slot(kind, runway, direction);
  return s < 0 ? -1 : table_[static_cast<size_t>(s)];
}

const ReferencePath* ReferencePathSet::find(PathKind kind, int runway, int direction) const {
  const int i = index(kind, runway, direction);
  return i < 0 ? nullptr : &paths_[static_cast<size_t>(i)];
}

ReferencePathSet ReferencePathSet::load(const std::string& path, const Airport& airport) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open reference-path file");
  std::stringstream text;
  text << in.rdbuf();
  return parse(text.str(), path, airport);
}

ReferencePathSet ReferencePathSet::parse(const std::string& text, const std::string& source,
                                         const Airport& airport) {
  ReferencePathSet set;
  set.num_runways_ = static_cast<int>(airport.runways.size());
  set.num_directions_ = static_cast<int>(airport.entry_directions.size());
  set.table_.assign(static_cast<size_t>(kNumPathKinds * set.num_runways_ * set.num_directions_), -1);

  std::istringstream in(text);
  std::string raw;
  int line = 0;
  bool header_seen = false;
  ReferencePath current;
  std::vector<double> xyz;  // points of the path being read
  int current_slot = -1, next_index = 0, last_line = 0;

  while (std::getline(in, raw)) {
    ++line;
    const std::string row = trim(raw);
    if (row.empty() || row[0] == '#') continue;
    if (!header_seen) {
      if (row != kHeader) fail(source, line, "expected the header '" + std::string(kHeader) + "', found '" + row + "'");
      header_seen = true;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream fields(row);
    for (std::string cell; std::getline(fields, cell, ',');) f.push_back(trim(cell));
    if (row.back() == ',') f.push_back("");
    if (f.size() != 7) fail(source, line, "expected 7 columns (" + std::string(kHeader) + "), found " + std::to_string(f.size()));

    PathKind kind;
    if (f[0] == "arrival") kind = PathKind::kArrival;
    else if (f[0] == "departure") kind = PathKind::kDeparture;
    else fail(source, line, "unknown kind '" + f[0] + "' (arrival or departure)");
    const int runway = airport.runway_index(f[1]);
    if (runway < 0) fail(source, line, "unknown runway '" + f[1] + "'");
    const int direction = airport.entry_index(f[2]);
    if (direction < 0) fail(source, line, "unknown direction '" + f[2] + "'");
    const double index = parse_number(f[3], source, line, "index");
    if (index != std::floor(index) || index < 0) fail(source, line, "index '" + f[3] + "' is not a non-negative integer");
    const double x = parse_number(f[4], source, line, "x_m");
    const double y = parse_number(f[5], source, line, "y_m");
    const double z = parse_number(f[6], source, line, "z_m");

    const int s = set.slot(kind, runway, direction);
    if (s != current_slot) {  // a new path starts here
      if (current_slot >= 0) {
        finish_path(current, xyz, source, last_line);
        set.table_[static_cast<size_t>(current_slot)] = set.size();
        set.paths_.push_back(current);
      }
      if (set.table_[static_cast<size_t>(s)] >= 0)
        fail(source, line, std::string("path ") + f[0] + "," + f[1] + "," + f[2] + " appears twice (its rows must be contiguous)");
      current = ReferencePath();
      current.kind = kind;
      current.runway = runway;
      current.direction = direction;
      current_slot = s;
      next_index = 0;
    }
    if (static_cast<int>(index) != next_index)
      fail(source, line, "index " + f[3] + " out of sequence (expected " + std::to_string(next_index) + ")");
    ++next_index;
    xyz.insert(xyz.end(), {x, y, z});
    last_line = line;
  }
  if (!header_seen) fail(source, line, "empty reference-path file (no header '" + std::string(kHeader) + "')");
  if (current_slot < 0) fail(source, line, "no paths after the header");
  finish_path(current, xyz, source, last_line);
  set.table_[static_cast<size_t>(current_slot)] = set.size();
  set.paths_.push_back(current);
  return set;
}

}  // namespace sorts
