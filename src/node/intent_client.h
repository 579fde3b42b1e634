// Node side (ROS types): the IntentModel the planner node uses, backed by the
// rospy intent service /intent/query (sorts/IntentQuery, batched: one call per
// batch of tree nodes, 252 probabilities per node).
//
// Never stalls the planner:
//  - roscpp service calls have no timeout, so calls run on a worker thread
//    with a persistent client; predict() waits for the answer only until the
//    per-call deadline and otherwise answers p_theta uniform (a fallback);
//  - after one miss or failure the rest of that decision (begin_decision()
//    marks decisions) is answered uniform at once, so a dead or slow service
//    costs at most one deadline per decision; the next decision tries again
//    (the worker reconnects when the service comes back);
//  - a cache keyed on the node's exact query (histories, mover, goals, wind)
//    answers repeated nodes without a call.
// Not thread-safe: one planner thread calls predict().
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <ros/ros.h>

#include "sorts/IntentQuery.h"
#include "sorts/evaluators.h"

namespace sorts {

struct IntentClientConfig {
  std::string service = "/intent/query";
  int history_length = 11;       // t_obs samples the service's model reads
  double history_dt = 1.0;       // [s]
  double call_deadline_ms = 500.0;  // longest wait for one batched call
  int cache_capacity = 8192;     // distributions kept (cleared when full)
};

struct IntentClientStats {
  long calls = 0;          // answered service calls
  long nodes_queried = 0;  // nodes sent
  long cache_hits = 0;
  long fallback_calls = 0;      // predict() calls answered (partly) uniform
  long fallback_decisions = 0;  // decisions with at least one fallback
  double call_ms_total = 0.0;   // wall time of the answered calls, request to answer
  std::string last_error;       // why the last fallback happened
};

class ServiceIntentModel : public IntentModel {
 public:
  ServiceIntentModel(const IntentClientConfig& config, int num_primitives);
  ~ServiceIntentModel() override;

  int history_length() const override { return config_.history_length; }
  double history_dt() const override { return config_.history_dt; }
  // Never throws for service trouble: uniform rows instead (counted).
  void predict(const IntentBatch& batch, Eigen::Ref<PrimitiveRows> out) override;

  // Marks the start of a decision: resets the per-decision fallback latch.
  void begin_decision();
  // Forget every cached distribution (benchmarks measure cold decisions).
  void clear_cache() {
    cache_index_.clear();
    cache_used_ = 0;
  }
  // Counters back to zero (a new episode).
  void reset_stats() { stats_ = IntentClientStats{}; }
  // True when the current decision fell back at least once.
  bool decision_fell_back() const { return decision_fell_back_; }
  const IntentClientStats& stats() const { return stats_; }
  void set_deadline_ms(double ms) { config_.call_deadline_ms = ms; }

 private:
  void worker();
  void fall_back(const std::string& why);
  uint64_t node_key(const IntentBatch& batch, int node) const;

  IntentClientConfig config_;
  int num_primitives_;
  IntentClientStats stats_;
  bool decision_fell_back_ = false;
  bool decision_degraded_ = false;  // a miss this decision: answer uniform at once

  // Cache: key -> row in cache_rows_ (num_primitives_ floats per row).
  std::unordered_map<uint64_t, int> cache_index_;
  std::vector<float> cache_rows_;
  int cache_used_ = 0;

  // Scratch for one call (kept between calls).
  std::vector<int> miss_nodes_;
  std::vector<uint64_t> miss_keys_;

  // Worker hand-off.
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  bool request_ready_ = false;  // a request waits for the worker
  bool busy_ = false;           // the worker is in a call (maybe one we gave up on)
  uint64_t ticket_ = 0;         // request number; answers carry it
  uint64_t answered_ticket_ = 0;
  bool answer_ok_ = false;
  std::string answer_error_;
  IntentQuery srv_;             // request in, response out (owned by whoever holds the turn)
  std::thread thread_;
};

}  // namespace sorts
