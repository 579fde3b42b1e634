// The UCT score, the paper's three update rules, and the flat tree storage.
#include <cmath>

#include <gtest/gtest.h>

#include "sorts/search_tree.h"

using sorts::Edge;

TEST(Uct, ScoreIsQPlusC1SPlusC2R) {
  Edge e;
  e.n = 3;
  e.q = 0.4f;
  e.r = 0.2f;
  e.p_theta = 0.25f;
  // N(s) = 16: S = sqrt(16) / (3 + 1) * 0.25 = 0.25; U = 0.4 + 2 * 0.25 + 5 * 0.2 = 1.9.
  EXPECT_NEAR(sorts::exploration_term(16, 3, 0.25), 0.25, 1e-12);
  EXPECT_NEAR(sorts::uct_score(e, 16, 2.0, 5.0), 1.9, 1e-6);
  // Unvisited edge: Q = R = 0, S = sqrt(N(s)) * p_theta.
  Edge u;
  u.p_theta = 0.1f;
  EXPECT_NEAR(sorts::uct_score(u, 9, 2.0, 5.0), 2.0 * 3.0 * 0.1, 1e-6);
}

TEST(Uct, VirtualLossCountsAsVisitsWithTheLossValue) {
  Edge e;
  e.n = 1;
  e.q = 0.5f;
  e.p_theta = 0.5f;
  e.virtual_loss = 1;
  // Q_eff = (1 * 0.5 + 1 * -1) / 2 = -0.25; S = sqrt(4) / (2 + 1) * 0.5 = 1/3.
  EXPECT_NEAR(sorts::uct_score(e, 4, 2.0, 5.0, -1.0), -0.25 + 2.0 / 3.0, 1e-6);
}

TEST(Uct, UpdateRulesAreRunningMeans) {
  Edge e;
  e.p_r = 0.3f;
  sorts::update_edge(e, 0.8);  // first visit: Q = v, R = p_r
  EXPECT_EQ(e.n, 1);
  EXPECT_NEAR(e.q, 0.8, 1e-6);
  EXPECT_NEAR(e.r, 0.3, 1e-6);
  sorts::update_edge(e, 0.2);  // Q = (1 * 0.8 + 0.2) / 2 = 0.5
  EXPECT_EQ(e.n, 2);
  EXPECT_NEAR(e.q, 0.5, 1e-6);
  EXPECT_NEAR(e.r, 0.3, 1e-6);
  // A hand-set R shows the rule: R = (N R + p_r) / (N + 1) = (2 * 0.6 + 0.3) / 3 = 0.5.
  e.r = 0.6f;
  sorts::update_edge(e, -1.0);  // Q = (2 * 0.5 - 1) / 3 = 0
  EXPECT_EQ(e.n, 3);
  EXPECT_NEAR(e.q, 0.0, 1e-6);
  EXPECT_NEAR(e.r, 0.5, 1e-6);
}

TEST(SearchTree, FlatStorageWithEdgeBlocks) {
  sorts::SearchTree t;
  t.reset(2, 252, 4);
  EXPECT_EQ(t.size(), 0);
  const int root = t.add_node(-1, -1);
  t.states(root)[1].heading = 1.5;
  const int first = t.expand(root);
  EXPECT_EQ(first, 0);
  EXPECT_EQ(t.edges(root)[251].child, -1);
  const int c = t.add_node(root, 7);
  EXPECT_EQ(t.node(c).parent, root);
  EXPECT_EQ(t.node(c).action, 7);
  EXPECT_EQ(t.node(c).depth, 1);
  EXPECT_DOUBLE_EQ(t.states(c)[1].heading, 1.5);  // states are inherited
  EXPECT_EQ(t.expand(c), 252);                     // the next contiguous block
  EXPECT_THROW(t.expand(c), std::logic_error);
  t.add_node(c, 1);
  t.add_node(c, 2);
  EXPECT_TRUE(t.full());
  EXPECT_EQ(t.add_node(c, 3), -1);
  t.reset(2, 252, 2);  // reuse: empty again, same storage
  EXPECT_EQ(t.size(), 0);
  EXPECT_EQ(t.add_node(-1, -1), 0);
  EXPECT_THROW(t.reset(sorts::kMaxTreeAgents + 1, 252, 2), std::invalid_argument);
}
