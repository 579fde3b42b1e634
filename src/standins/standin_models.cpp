#include "standin_models.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sorts/units.h"

namespace sorts {
namespace standin {

Polyline approach_path(const Airport& airport, int runway) {
  const PatternLegs legs = airport.pattern_legs(runway);
  const double field = airport.field_elevation, pattern = airport.pattern_altitude_msl();
  auto at = [](const Eigen::Vector2d& p, double z) { return Eigen::Vector3d(p.x(), p.y(), z); };
  return {at(legs.entry_start, pattern), at(legs.downwind_entry, pattern), at(legs.base_start, pattern - 60.0),
          at(legs.final_start, field + 150.0), at(legs.threshold, field + 15.0)};
}

double polyline_length(const Polyline& line) {
  double s = 0.0;
  for (size_t i = 1; i < line.size(); ++i) s += (line[i] - line[i - 1]).norm();
  return s;
}

PolylinePoint closest_point(const Polyline& line, const Eigen::Vector3d& p, double z_weight) {
  PolylinePoint best;
  best.distance = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d w(1.0, 1.0, z_weight);
  double arc = 0.0;
  for (size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector3d a = line[i - 1].cwiseProduct(w), b = line[i].cwiseProduct(w);
    const Eigen::Vector3d q = p.cwiseProduct(w);
    const Eigen::Vector3d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((q - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d = (a + t * ab - q).norm();
    const double seg = (line[i] - line[i - 1]).norm();
    if (d < best.distance) {
      best.distance = d;
      best.arc = arc + t * seg;
      best.heading = std::atan2(line[i].y() - line[i - 1].y(), line[i].x() - line[i - 1].x());
    }
    arc += seg;
  }
  return best;
}

// ---- Intent -------------------------------------------------------------------------------

AnalyticIntentModel::AnalyticIntentModel(const PrimitiveLibrary& library, const Airport& airport,
                                         int history_length, double sigma, double goal_weight)
    : library_(library), history_length_(history_length), sigma_(sigma), goal_weight_(goal_weight) {
  if (history_length < 2) throw std::invalid_argument("analytic intent: needs at least 2 history samples");
  for (size_t r = 0; r < airport.runways.size(); ++r) {
    goal_fix_.push_back(airport.pattern_legs(static_cast<int>(r)).final_start);
  }
  const int last = library.samples() - 1;
  end_x_ = library.body_x().col(last);
  end_y_ = library.body_y().col(last);
  score_.resize(library.size());
}

void AnalyticIntentModel::predict(const IntentBatch& batch, Eigen::Ref<PrimitiveRows> out) {
  if (batch.history_length != history_length_) throw std::runtime_error("analytic intent: wrong history length");
  ++calls_;
  const double D = library_.duration();
  for (int b = 0; b < batch.size(); ++b) {
    ++nodes_seen_;
    const int m = batch.mover[static_cast<size_t>(b)];
    const double* p1 = batch.sample(b, m, history_length_ - 1);
    const double* p0 = batch.sample(b, m, history_length_ - 2);
    const double vx = (p1[0] - p0[0]) / batch.dt, vy = (p1[1] - p0[1]) / batch.dt;
    const double heading = std::atan2(vy, vx);
    const double cx = p1[0] + vx * D, cy = p1[1] + vy * D;  // constant-velocity end point
    const double c = std::cos(heading), s = std::sin(heading);
    const int goal = batch.goals[static_cast<size_t>(m)];
    const bool has_goal = goal >= 0 && goal < static_cast<int>(goal_fix_.size());
    const double inv2s2 = 1.0 / (2.0 * sigma_ * sigma_);
    for (int i = 0; i < library_.size(); ++i) {
      const double ex = p1[0] + c * end_x_(i) - s * end_y_(i);
      const double ey = p1[1] + s * end_x_(i) + c * end_y_(i);
      double score = -((ex - cx) * (ex - cx) + (ey - cy) * (ey - cy)) * inv2s2;
      if (has_goal) {
        const Eigen::Vector2d& g = goal_fix_[static_cast<size_t>(goal)];
        score -= goal_weight_ * std::hypot(ex - g.x(), ey - g.y()) / 1000.0;
      }
      score_(i) = score;
    }
    const double top = score_.maxCoeff();
    score_ = (score_ - top).exp();
    out.row(b) = (score_ / score_.sum()).transpose();
  }
}

// ---- Value --------------------------------------------------------------------------------

AnalyticValueModel::AnalyticValueModel(const Airport& airport, int runway_positive, int runway_negative,
                                       double sigma)
    : airport_(airport), sigma_(sigma) {
  runway_[0] = runway_positive;
  runway_[1] = runway_negative;
  for (int k = 0; k < 2; ++k) {
    path_[k] = approach_path(airport, runway_[k]);
    length_[k] = polyline_length(path_[k]);
  }
}

double AnalyticValueModel::value(const Eigen::Vector3d& p, double heading, int wind_sign) const {
  const int k = wind_sign >= 0 ? 0 : 1;
  const PolylinePoint c = closest_point(path_[k], p, 3.0);
  const double progress = c.arc / length_[k];
  const double near = std::exp(-(c.distance / sigma_) * (c.distance / sigma_));
  const double aligned = 0.5 * (1.0 + std::cos(units::wrap_angle(heading - c.heading)));
  const Eigen::Vector2d threshold = airport_.runways[static_cast<size_t>(runway_[k])].threshold;
  const double pull = std::max(0.0, 1.0 - (p.head<2>() - threshold).norm() / airport_.boundary_radius);
  return 0.9 * progress * near * aligned * aligned + 0.1 * pull;
}

// ---- Reference ----------------------------------------------------------------------------

Eigen::Vector3d point_at_arc(const Polyline& line, double arc) {
  for (size_t i = 1; i < line.size(); ++i) {
    const double seg = (line[i] - line[i - 1]).norm();
    if (arc <= seg || i + 1 == line.size()) {
      const double t = seg > 0.0 ? std::clamp(arc / seg, 0.0, 1.0) : 0.0;
      return line[i - 1] + t * (line[i] - line[i - 1]);
    }
    arc -= seg;
  }
  return line.front();
}

void PolylineReferenceModel::distribution(const AgentKey& agent, const Pose& start, const SuccessorTrajectories& succ,
                                          Eigen::Ref<Eigen::ArrayXd> out) const {
  const Polyline* path = nullptr;
  auto a = by_agent_.find(agent.id);
  if (a != by_agent_.end()) {
    path = &a->second;
  } else {
    auto r = by_runway_.find(agent.goal_runway);
    if (r == by_runway_.end()) {
      throw std::out_of_range("polyline reference: no path for agent " + std::to_string(agent.id) +
                              " or runway " + std::to_string(agent.goal_runway));
    }
    path = &r->second;
  }
  const int S = static_cast<int>(succ.x.cols());
  // The primitive's future against the reference path's future: sample k is
  // compared with the path point as far along the path (from the start's
  // closest point) as the primitive has flown by then, so flying the path
  // backwards or cutting it short scores badly. Four samples are enough for
  // a mean and keep the stand-in cheap.
  const double s0 = closest_point(*path, start.position, z_weight_).arc;
  const int ks[4] = {S / 4, S / 2, (3 * S) / 4, S - 1};
  const Eigen::Vector3d w(1.0, 1.0, z_weight_);
  for (int i = 0; i < static_cast<int>(succ.x.rows()); ++i) {
    double sum = 0.0, flown = 0.0;
    Eigen::Vector3d prev = start.position;
    int done = 0;
    for (int k = 1; k < S && done < 4; ++k) {
      const Eigen::Vector3d p(succ.x(i, k), succ.y(i, k), succ.z(i, k));
      flown += (p - prev).head<2>().norm();
      prev = p;
      if (k != ks[done]) continue;
      sum += (p - point_at_arc(*path, s0 + flown)).cwiseProduct(w).norm();
      ++done;
    }
    out(i) = -sum / 4.0 / temperature_;
  }
  out = (out - out.maxCoeff()).exp();
  out /= out.sum();
}

}  // namespace standin
}  // namespace sorts
