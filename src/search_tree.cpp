#include "sorts/search_tree.h"

#include <algorithm>
#include <stdexcept>

namespace sorts {

void SearchTree::reset(int num_agents, int num_actions, int node_capacity) {
  if (num_agents < 1 || num_agents > kMaxTreeAgents) {
    throw std::invalid_argument("search tree: between 1 and " + std::to_string(kMaxTreeAgents) +
                                " tree agents are supported, got " + std::to_string(num_agents));
  }
  if (num_actions < 1) throw std::invalid_argument("search tree: no actions");
  if (node_capacity < 1) throw std::invalid_argument("search tree: node capacity must be positive");
  num_agents_ = num_agents;
  num_actions_ = num_actions;
  capacity_ = node_capacity;
  size_ = 0;
  blocks_ = 0;
  // resize() (not reserve) so that the hot path only writes into existing
  // storage; a smaller tree later keeps the larger allocation.
  const size_t n = static_cast<size_t>(node_capacity);
  if (nodes_.size() < n) nodes_.resize(n);
  if (states_.size() < n * num_agents) states_.resize(n * num_agents);
  if (values_.size() < n * num_agents) values_.resize(n * num_agents);
  if (edges_.size() < n * num_actions) edges_.resize(n * num_actions);
}

int SearchTree::add_node(int parent, int action) {
  if (full()) return -1;
  const int i = size_++;
  Node& nd = nodes_[static_cast<size_t>(i)];
  nd = Node{};
  nd.parent = parent;
  nd.action = action;
  if (parent >= 0) {
    nd.depth = static_cast<int16_t>(node(parent).depth + 1);
    std::copy(states(parent), states(parent) + num_agents_, states(i));
  }
  std::fill(values(i), values(i) + num_agents_, 0.0f);
  return i;
}

int SearchTree::expand(int i) {
  Node& nd = node(i);
  if (nd.first_edge >= 0) throw std::logic_error("search tree: node expanded twice");
  nd.first_edge = blocks_ * num_actions_;
  ++blocks_;
  std::fill(edges(i), edges(i) + num_actions_, Edge{});
  return nd.first_edge;
}

}  // namespace sorts
