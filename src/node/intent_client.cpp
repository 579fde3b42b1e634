#include "intent_client.h"

#include <chrono>
#include <cmath>
#include <cstring>

namespace sorts {

namespace {

// FNV-1a over bytes, 64 bit: cheap, and good enough for a cache whose keys
// are whole float histories (a collision would need two different queries
// with the same 64-bit hash within one cache generation).
inline uint64_t fnv1a(uint64_t h, const void* data, size_t n) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

ServiceIntentModel::ServiceIntentModel(const IntentClientConfig& config, int num_primitives)
    : config_(config), num_primitives_(num_primitives) {
  if (config_.cache_capacity < 1) config_.cache_capacity = 1;
  cache_rows_.resize(static_cast<size_t>(config_.cache_capacity) * num_primitives_);
  cache_index_.reserve(static_cast<size_t>(config_.cache_capacity) * 2);
  thread_ = std::thread(&ServiceIntentModel::worker, this);
}

ServiceIntentModel::~ServiceIntentModel() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  // A call in flight returns when its connection closes at shutdown; do not
  // hang the node's exit on a stuck service.
  bool busy;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    busy = busy_;
  }
  if (thread_.joinable()) {
    if (busy) {
      thread_.detach();
    } else {
      thread_.join();
    }
  }
}

void ServiceIntentModel::begin_decision() {
  decision_fell_back_ = false;
  decision_degraded_ = false;
}

void ServiceIntentModel::fall_back(const std::string& why) {
  ++stats_.fallback_calls;
  if (!decision_fell_back_) ++stats_.fallback_decisions;
  decision_fell_back_ = true;
  decision_degraded_ = true;
  stats_.last_error = why;
}

uint64_t ServiceIntentModel::node_key(const IntentBatch& batch, int node) const {
  uint64_t h = 1469598103934665603ull;
  // As float32, the precision the service sees: equal queries, equal keys.
  for (int a = 0; a < batch.num_agents; ++a) {
    for (int k = 0; k < batch.history_length; ++k) {
      const double* s = batch.sample(node, a, k);
      const float f[3] = {static_cast<float>(s[0]), static_cast<float>(s[1]), static_cast<float>(s[2])};
      h = fnv1a(h, f, sizeof f);
    }
  }
  const int mover = batch.mover[static_cast<size_t>(node)];
  h = fnv1a(h, &mover, sizeof mover);
  h = fnv1a(h, batch.goals.data(), batch.goals.size() * sizeof(int));
  const float w[2] = {static_cast<float>(batch.wind.x()), static_cast<float>(batch.wind.y())};
  return fnv1a(h, w, sizeof w);
}

void ServiceIntentModel::predict(const IntentBatch& batch, Eigen::Ref<PrimitiveRows> out) {
  const int n = batch.size();
  const int P = num_primitives_;
  miss_nodes_.clear();
  miss_keys_.clear();
  for (int i = 0; i < n; ++i) {
    const uint64_t key = node_key(batch, i);
    const auto it = cache_index_.find(key);
    if (it != cache_index_.end()) {
      const float* row = cache_rows_.data() + static_cast<size_t>(it->second) * P;
      for (int j = 0; j < P; ++j) out(i, j) = row[j];
      ++stats_.cache_hits;
    } else {
      miss_nodes_.push_back(i);
      miss_keys_.push_back(key);
    }
  }
  if (miss_nodes_.empty()) return;

  auto uniform_misses = [&](const std::string& why) {
    for (int i : miss_nodes_) out.row(i).setConstant(1.0 / P);
    fall_back(why);
  };
  if (decision_degraded_) {
    uniform_misses(stats_.last_error);
    return;
  }

  std::unique_lock<std::mutex> lock(mutex_);
  if (busy_) {
    lock.unlock();
    uniform_misses("the previous intent call is still running past its deadline");
    return;
  }
  // The worker is idle: srv_ is ours until we hand it over.
  auto& req = srv_.request;
  req.nodes.resize(miss_nodes_.size());
  for (size_t m = 0; m < miss_nodes_.size(); ++m) {
    const int i = miss_nodes_[m];
    IntentNode& node = req.nodes[m];
    node.ego_index = batch.mover[static_cast<size_t>(i)];
    node.num_agents = batch.num_agents;
    node.num_steps = batch.history_length;
    node.dt = static_cast<float>(batch.dt);
    node.positions.resize(static_cast<size_t>(batch.num_agents) * batch.history_length * 3);
    const double* src = batch.sample(i, 0, 0);
    for (size_t k = 0; k < node.positions.size(); ++k) node.positions[k] = static_cast<float>(src[k]);
    node.goals.resize(batch.goals.size());
    for (size_t a = 0; a < batch.goals.size(); ++a) node.goals[a] = static_cast<int8_t>(batch.goals[a]);
    node.wind.resize(2);
    node.wind[0] = static_cast<float>(batch.wind.x());
    node.wind[1] = static_cast<float>(batch.wind.y());
  }
  const auto call_start = std::chrono::steady_clock::now();
  const uint64_t ticket = ++ticket_;
  request_ready_ = true;
  busy_ = true;
  cv_.notify_all();
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<long>(config_.call_deadline_ms * 1000));
  const bool answered = cv_.wait_until(lock, deadline, [&] { return answered_ticket_ == ticket; });
  if (!answered) {
    lock.unlock();
    uniform_misses("no answer within the " + std::to_string(config_.call_deadline_ms) + " ms deadline");
    return;
  }
  const bool ok = answer_ok_;
  const std::string error = answer_error_;
  lock.unlock();  // the worker is idle again (busy_ false): the response is ours to read
  if (!ok) {
    uniform_misses(error);
    return;
  }
  const auto& res = srv_.response;
  if (res.num_primitives != P || res.probabilities.size() != miss_nodes_.size() * static_cast<size_t>(P)) {
    uniform_misses("malformed answer: " + std::to_string(res.probabilities.size()) + " probabilities, " +
                   std::to_string(res.num_primitives) + " per node, for " + std::to_string(miss_nodes_.size()) +
                   " nodes of " + std::to_string(P) + " primitives");
    return;
  }
  for (float p : res.probabilities) {
    if (!(p >= 0.0f) || !std::isfinite(p)) {
      uniform_misses("the answer holds a negative or non-finite probability");
      return;
    }
  }
  ++stats_.calls;
  stats_.nodes_queried += static_cast<long>(miss_nodes_.size());
  stats_.call_ms_total +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - call_start).count();
  if (cache_used_ + static_cast<int>(miss_nodes_.size()) > config_.cache_capacity) {
    // Whole-generation eviction: cheap, and the planner's queries are mostly
    // about the current picture anyway.
    cache_index_.clear();
    cache_used_ = 0;
  }
  for (size_t m = 0; m < miss_nodes_.size(); ++m) {
    const float* row = res.probabilities.data() + m * P;
    const int i = miss_nodes_[m];
    for (int j = 0; j < P; ++j) out(i, j) = row[j];
    if (cache_used_ < config_.cache_capacity) {
      std::memcpy(cache_rows_.data() + static_cast<size_t>(cache_used_) * P, row, sizeof(float) * P);
      cache_index_.emplace(miss_keys_[m], cache_used_++);
    }
  }
}

void ServiceIntentModel::worker() {
  ros::NodeHandle nh;
  ros::ServiceClient client;
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    cv_.wait(lock, [&] { return stop_ || request_ready_; });
    if (stop_) return;
    request_ready_ = false;
    const uint64_t ticket = ticket_;
    lock.unlock();
    // Persistent connection (one TCP handshake, not one per batch); rebuilt
    // after a failure, e.g. when the service restarted.
    if (!client.isValid()) client = nh.serviceClient<IntentQuery>(config_.service, true);
    bool ok = client.call(srv_);
    std::string error;
    if (!ok) {
      error = "service " + config_.service + " is not available (not advertised or connection lost)";
      client.shutdown();
    } else if (!srv_.response.ok) {
      ok = false;
      error = "service " + config_.service + " refused the request: " + srv_.response.message;
    }
    lock.lock();
    answered_ticket_ = ticket;
    answer_ok_ = ok;
    answer_error_ = error;
    busy_ = false;
    cv_.notify_all();
  }
}

}  // namespace sorts
