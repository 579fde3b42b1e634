#include "sorts/separation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>

namespace sorts {

// ---- ObstacleSet --------------------------------------------------------------------

void ObstacleSet::reset(int samples) {
  samples_ = samples;
  count_ = 0;
}

double* ObstacleSet::add_x() {
  const size_t need = static_cast<size_t>(count_ + 1) * 3 * samples_;
  if (data_.size() < need) data_.resize(need);
  if (bounds_.size() < static_cast<size_t>(count_ + 1)) bounds_.resize(static_cast<size_t>(count_ + 1));
  ++count_;
  return const_cast<double*>(x(count_ - 1));
}

double* ObstacleSet::last_y() { return const_cast<double*>(y(count_ - 1)); }
double* ObstacleSet::last_z() { return const_cast<double*>(z(count_ - 1)); }

void ObstacleSet::finish_last() {
  const int i = count_ - 1;
  const double *px = x(i), *py = y(i), *pz = z(i);
  double x0 = px[0], x1 = px[0], y0 = py[0], y1 = py[0], z0 = pz[0], z1 = pz[0];
  for (int k = 1; k < samples_; ++k) {
    x0 = std::min(x0, px[k]);
    x1 = std::max(x1, px[k]);
    y0 = std::min(y0, py[k]);
    y1 = std::max(y1, py[k]);
    z0 = std::min(z0, pz[k]);
    z1 = std::max(z1, pz[k]);
  }
  Bounds& b = bounds_[static_cast<size_t>(i)];
  b.center = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
  b.radius = 0.5 * std::hypot(x1 - x0, y1 - y0);
  b.z_min = z0;
  b.z_max = z1;
}

// ---- SeparationChecker --------------------------------------------------------------

struct SeparationChecker::Fcl {
  explicit Fcl(double radius) : a(radius, 1.0), b(radius, 1.0) {}
  fcl::Capsuled a, b;
  fcl::CollisionRequestd request;  // one contact is enough: we only ask "do they touch"
  fcl::CollisionResultd result;
};

SeparationChecker::SeparationChecker(const SeparationConfig& config, const PrimitiveLibrary& library)
    : config_(config) {
  if (!std::isfinite(config.horizontal) || config.horizontal <= 0.0) {
    throw std::invalid_argument("separation: the minimum horizontal separation must be positive");
  }
  if (std::isnan(config.vertical_band)) throw std::invalid_argument("separation: vertical band is NaN");
  fcl_ = std::make_unique<Fcl>(0.5 * config.horizontal);
  fan_radius_ = std::sqrt((library.body_x().square() + library.body_y().square()).maxCoeff());
  fan_z_lo_ = library.body_z().minCoeff();
  path_length_.resize(static_cast<size_t>(library.size()));
  for (int i = 0; i < library.size(); ++i) {
    double len = 0.0;
    for (int k = 1; k < library.samples(); ++k) {
      len += std::hypot(library.body_x()(i, k) - library.body_x()(i, k - 1),
                        library.body_y()(i, k) - library.body_y()(i, k - 1));
    }
    path_length_[static_cast<size_t>(i)] = len * (1.0 + 1e-9) + 1e-6;  // never below the true length
  }
  fan_z_hi_ = library.body_z().maxCoeff();
}

SeparationChecker::~SeparationChecker() = default;

namespace {

// Capsule axis (local z) along the horizontal unit vector (ux, uy): the rotation's
// columns are local x = world z, local y = (uy, -ux, 0), local z = (ux, uy, 0).
fcl::Transform3d segment_pose(double x0, double y0, double x1, double y1, double* length) {
  const double dx = x1 - x0, dy = y1 - y0;
  *length = std::hypot(dx, dy);
  const double ux = *length > 1e-9 ? dx / *length : 1.0;
  const double uy = *length > 1e-9 ? dy / *length : 0.0;
  fcl::Matrix3d r;
  r << 0.0, uy, ux, 0.0, -ux, uy, 1.0, 0.0, 0.0;
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.linear() = r;
  tf.translation() = fcl::Vector3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), 0.0);
  return tf;
}

}  // namespace

bool SeparationChecker::fcl_segments_collide(double ax0, double ay0, double ax1, double ay1,
                                             double bx0, double by0, double bx1, double by1) {
  ++fcl_queries_;
  double la, lb;
  const fcl::Transform3d ta = segment_pose(ax0, ay0, ax1, ay1, &la);
  const fcl::Transform3d tb = segment_pose(bx0, by0, bx1, by1, &lb);
  fcl_->a.lz = std::max(la, 1e-6);
  fcl_->b.lz = std::max(lb, 1e-6);
  fcl_->result.clear();
  return fcl::collide(&fcl_->a, ta, &fcl_->b, tb, fcl_->request, fcl_->result) > 0;
}

bool SeparationChecker::conflict(const double* ax, const double* ay, const double* az,
                                 const double* bx, const double* by, const double* bz, int n) {
  const double d = config_.horizontal, d2 = d * d;
  const bool band = config_.vertical_band_enabled();
  const double h = config_.vertical_band;
  // Certain conflict at equal sample times: horizontal distance below d within the band.
  for (int k = 0; k < n; ++k) {
    const double dx = ax[k] - bx[k], dy = ay[k] - by[k];
    if (dx * dx + dy * dy < d2 && (!band || std::abs(az[k] - bz[k]) < h)) return true;
  }
  for (int k = 0; k + 1 < n; ++k) {
    if (band) {
      const double alo = std::min(az[k], az[k + 1]), ahi = std::max(az[k], az[k + 1]);
      const double blo = std::min(bz[k], bz[k + 1]), bhi = std::max(bz[k], bz[k + 1]);
      if (std::max(alo, blo) - std::min(ahi, bhi) >= h) continue;
    }
    // Bounding circles of the two segments: certainly apart when the centres
    // are further than both half-lengths plus d.
    const double dax = ax[k + 1] - ax[k], day = ay[k + 1] - ay[k];
    const double dbx = bx[k + 1] - bx[k], dby = by[k + 1] - by[k];
    const double ha = 0.5 * std::sqrt(dax * dax + day * day), hb = 0.5 * std::sqrt(dbx * dbx + dby * dby);
    const double mx = 0.5 * (ax[k] + ax[k + 1] - bx[k] - bx[k + 1]);
    const double my = 0.5 * (ay[k] + ay[k + 1] - by[k] - by[k + 1]);
    const double reach = ha + hb + d;
    if (mx * mx + my * my >= reach * reach) continue;
    if (fcl_segments_collide(ax[k], ay[k], ax[k + 1], ay[k + 1], bx[k], by[k], bx[k + 1], by[k + 1])) {
      return true;
    }
  }
  return false;
}

int SeparationChecker::prune(const Eigen::Vector3d& start, const SuccessorTrajectories& succ,
                             const ObstacleSet& obstacles, uint8_t* out) {
  const int rows = static_cast<int>(succ.x.rows());
  const int n = static_cast<int>(succ.x.cols());
  std::fill(out, out + rows, uint8_t{0});
  if (obstacles.size() == 0) return 0;
  if (rows != static_cast<int>(path_length_.size())) {
    throw std::invalid_argument("separation: successors are not from this checker's primitive library");
  }
  if (obstacles.samples() != n) {
    throw std::invalid_argument("separation: obstacles and successors are on different time grids");
  }
  const double d = config_.horizontal;
  const bool band = config_.vertical_band_enabled();
  int count = 0;
  for (int o = 0; o < obstacles.size(); ++o) {
    // Whole fan against the whole obstacle: most pairs end here.
    const double reach = fan_radius_ + obstacles.radius(o) + d;
    if ((start.head<2>() - obstacles.center(o)).squaredNorm() >= reach * reach) continue;
    if (band) {
      const double lo = start.z() + fan_z_lo_, hi = start.z() + fan_z_hi_;
      if (std::max(lo, obstacles.z_min(o)) - std::min(hi, obstacles.z_max(o)) >= config_.vertical_band) continue;
    }
    const Eigen::Vector2d& oc = obstacles.center(o);
    const double orad = obstacles.radius(o);
    for (int i = 0; i < rows; ++i) {
      if (out[i]) continue;
      // The primitive stays within half its path length of the midpoint of
      // its ends: a bounding circle that settles most primitives at once.
      const double mx = 0.5 * (succ.x(i, 0) + succ.x(i, n - 1)) - oc.x();
      const double my = 0.5 * (succ.y(i, 0) + succ.y(i, n - 1)) - oc.y();
      const double r = 0.5 * path_length_[static_cast<size_t>(i)] + orad + d;
      if (mx * mx + my * my >= r * r) continue;
      if (conflict(&succ.x(i, 0), &succ.y(i, 0), &succ.z(i, 0), obstacles.x(o), obstacles.y(o),
                   obstacles.z(o), n)) {
        out[i] = 1;
        ++count;
      }
    }
  }
  return count;
}

}  // namespace sorts
