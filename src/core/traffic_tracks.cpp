#include "sorts/traffic_tracks.h"

#include <algorithm>
#include <cmath>

namespace sorts {

TrafficTracks::TrafficTracks(TrackConfig config) : config_(config) {
  config_.coast_s = std::max(0.0, config_.coast_s);
  config_.history_keep = std::max(config_.history_keep, 2);
}

Eigen::Vector3d TrafficTracks::position_at(const ObservedAircraft& a, double t) const {
  const double age = t - a.stamp;
  if (a.stamp <= 0.0 || !(age > 0.0) || age > config_.max_latency_s || !a.velocity.allFinite()) return a.position;
  return a.position + age * a.velocity;
}

void TrafficTracks::trim(Track& tr) const {
  while (static_cast<int>(tr.samples.size()) > config_.history_keep) tr.samples.pop_front();
}

void TrafficTracks::observe(double t, const std::vector<ObservedAircraft>& aircraft) {
  const double forget_s = std::max(config_.timeout_s, config_.coast_s);
  const double dt = config_.history_dt;
  for (const ObservedAircraft& a : aircraft) {
    Track& tr = tracks_[a.id];
    // Time went backwards (simulator reset) or a long gap: start over.
    if (tr.last_time >= 0.0 && (t < tr.last_time || t - tr.last_time > forget_s)) {
      tr.samples.clear();
      tr.last_sample_time = -1.0;
    }
    tr.latest = position_at(a, t);
    // Back after a gap (ADS-B): the samples it missed lie on the straight
    // line from the last one to here.
    if (config_.coast_s > 0.0 && !tr.samples.empty() && tr.last_sample_time >= 0.0) {
      const Eigen::Vector3d from = tr.samples.back();
      const double from_time = tr.last_sample_time, gap = t - from_time;
      for (double s = from_time + dt; s < t - 0.5 * dt; s += dt) {
        tr.samples.push_back(from + (s - from_time) / gap * (tr.latest - from));
        tr.last_sample_time = s;
      }
      trim(tr);
    }
    // Samples history_dt apart whatever the picture rate; pictures in
    // between only update `latest`.
    if (tr.last_sample_time < 0.0 || t - tr.last_sample_time >= dt - 1e-3) {
      tr.samples.push_back(tr.latest);
      tr.last_sample_time = t;
      trim(tr);
    }
    tr.last_time = t;
    tr.velocity = a.velocity.allFinite() ? a.velocity : Eigen::Vector3d::Zero();
    tr.heading = a.heading;
    tr.airspeed = a.airspeed;
    tr.vertical_rate = a.vertical_rate;
    tr.on_runway = a.on_runway;
    if (!a.on_runway) {
      tr.on_runway_since = std::numeric_limits<double>::quiet_NaN();
    } else if (std::isnan(tr.on_runway_since)) {
      tr.on_runway_since = t;
    }
  }
  // Forget aircraft not seen for a while (removed, landed).
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    it = (t - it->second.last_time > forget_s || t < it->second.last_time - forget_s) ? tracks_.erase(it)
                                                                                       : std::next(it);
  }
}

std::vector<Eigen::Vector3d> TrafficTracks::history(int id, double t, const Eigen::Vector3d& now) const {
  std::vector<Eigen::Vector3d> out;
  const auto it = tracks_.find(id);
  if (it != tracks_.end()) {
    out.assign(it->second.samples.begin(), it->second.samples.end());
    // The last sample must be "now" (Situation's contract): a decision
    // between two samples ends the track with the current position.
    if (it->second.last_sample_time != t) out.push_back(now);
  }
  if (out.empty()) out.push_back(now);
  return out;
}

double TrafficTracks::on_runway_since(int id) const {
  const auto it = tracks_.find(id);
  return it == tracks_.end() ? std::numeric_limits<double>::quiet_NaN() : it->second.on_runway_since;
}

std::vector<AgentInput> TrafficTracks::coast(double t, const std::vector<int>& present, int ego_id,
                                             int goal_runway) const {
  std::vector<AgentInput> out;
  if (config_.coast_s <= 0.0) return out;
  const double dt = config_.history_dt;
  for (const auto& [id, tr] : tracks_) {
    const double missing = t - tr.last_time;
    if (id == ego_id || tr.on_runway || tr.samples.empty() || !(missing > 1e-6) || missing > config_.coast_s ||
        std::find(present.begin(), present.end(), id) != present.end()) {
      continue;
    }
    AgentInput in;
    in.id = id;
    in.pose.position = tr.latest + missing * tr.velocity;
    in.pose.heading = tr.heading;
    in.airspeed = tr.airspeed;
    in.vertical_rate = tr.vertical_rate;
    in.goal_runway = goal_runway;
    in.history.assign(tr.samples.begin(), tr.samples.end());
    for (double s = tr.last_sample_time + dt; s < t - 0.5 * dt; s += dt) {
      in.history.push_back(tr.latest + (s - tr.last_time) * tr.velocity);
    }
    in.history.push_back(in.pose.position);
    const int keep = config_.history_keep;
    if (static_cast<int>(in.history.size()) > keep) in.history.erase(in.history.begin(), in.history.end() - keep);
    out.push_back(std::move(in));
  }
  return out;
}

}  // namespace sorts
