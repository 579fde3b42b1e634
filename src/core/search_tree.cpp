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

void SearchTree::assign_subtree(const SearchTree& src, int src_root, int extra_capacity) {
  // Breadth-first list of the subtree; `order` doubles as the old -> new map's inverse.
  std::vector<int> order{src_root};
  for (size_t i = 0; i < order.size(); ++i) {
    const Node& nd = src.node(order[i]);
    if (nd.first_edge < 0) continue;
    const Edge* e = src.edges(order[i]);
    for (int a = 0; a < src.num_actions(); ++a) {
      if (e[a].child >= 0) order.push_back(e[a].child);
    }
  }
  reset(src.num_agents(), src.num_actions(), static_cast<int>(order.size()) + extra_capacity);
  std::vector<int> new_index(static_cast<size_t>(src.size()), -1);
  for (size_t i = 0; i < order.size(); ++i) new_index[static_cast<size_t>(order[i])] = static_cast<int>(i);
  const int16_t depth0 = src.node(src_root).depth;
  for (size_t i = 0; i < order.size(); ++i) {
    const int old = order[i];
    const int ni = size_++;
    Node nd = src.node(old);
    nd.parent = i == 0 ? -1 : new_index[static_cast<size_t>(nd.parent)];
    if (i == 0) nd.action = -1;
    nd.depth = static_cast<int16_t>(nd.depth - depth0);
    nd.virtual_visits = 0;
    std::copy(src.states(old), src.states(old) + num_agents_, states(ni));
    std::copy(src.values(old), src.values(old) + num_agents_, values(ni));
    if (nd.first_edge >= 0) {
      nd.first_edge = blocks_++ * num_actions_;
      node(ni) = nd;
      const Edge* from = src.edges(old);
      Edge* to = edges(ni);
      for (int a = 0; a < num_actions_; ++a) {
        to[a] = from[a];
        to[a].virtual_loss = 0;
        if (to[a].child >= 0) to[a].child = new_index[static_cast<size_t>(to[a].child)];
      }
    } else {
      node(ni) = nd;
    }
  }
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
