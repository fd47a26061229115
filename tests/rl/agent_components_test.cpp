// The components beyond the paper (agent.target, head, n_step, replay), each against a case
// computed by hand or by an independent formula in the test: the dueling and branching
// aggregations and their gradients, the sum-tree, importance weights and priority updates,
// n-step returns, Double DQN and branching targets, the demonstrations' large-margin loss and
// their teacher; and the determinism of the uavnav agent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "toy_game.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/env/policy.hpp"
#include "uavnav/rl/dqn.hpp"
#include "uavnav/rl/q_head.hpp"
#include "uavnav/rl/sum_tree.hpp"
#include "uavnav/rl/trainer.hpp"

namespace uavnav::rl {
namespace {

using testing::ToyGame;

TEST(QHead, DuelingAggregationByHand) {
  // Outputs [A_0, A_1, A_2, V] = [1, 2, 6, 10]: mean A = 3, Q = 10 + A - 3 = [8, 9, 13].
  const QHead head(HeadKind::kDueling, {3});
  ASSERT_EQ(head.output_size(), 4);
  const float out[4] = {1, 2, 6, 10};
  float q[3];
  head.joint_values(out, nullptr, q);
  EXPECT_FLOAT_EQ(q[0], 8);
  EXPECT_FLOAT_EQ(q[1], 9);
  EXPECT_FLOAT_EQ(q[2], 13);
  float scratch[3], value = 0;
  const std::uint8_t mask[3] = {1, 1, 0};
  EXPECT_EQ(head.best_action(out, nullptr, mask, scratch, &value), 1);  // 13 is masked
  EXPECT_FLOAT_EQ(value, 9);
  // dQ_1/d[A_0, A_1, A_2, V] = [-1/3, 2/3, -1/3, 1], times dL/dQ = 3.
  const float g = 3;
  float dout[4];
  head.component_backward(1, &g, dout);
  EXPECT_FLOAT_EQ(dout[0], -1);
  EXPECT_FLOAT_EQ(dout[1], 2);
  EXPECT_FLOAT_EQ(dout[2], -1);
  EXPECT_FLOAT_EQ(dout[3], 3);
}

TEST(QHead, BranchingValuesByHand) {
  // Two branches of 3 moves, a = m_0 + 3 m_1. Outputs [V, A_0(0..2), A_1(0..2)] =
  // [1, 0, 3, 6, 2, 2, 5]: Q_0 = 1 + A_0 - 3 = [-2, 1, 4], Q_1 = 1 + A_1 - 3 = [0, 0, 3].
  const QHead head(HeadKind::kBranching, {3, 3});
  ASSERT_EQ(head.output_size(), 7);
  ASSERT_EQ(head.num_actions(), 9);
  ASSERT_EQ(head.components(), 2);
  const float out[7] = {1, 0, 3, 6, 2, 2, 5};
  float qc[2];
  head.component_values(out, nullptr, 2 + 3 * 1, qc);  // m_0 = 2, m_1 = 1
  EXPECT_FLOAT_EQ(qc[0], 4);
  EXPECT_FLOAT_EQ(qc[1], 0);
  float q[9];
  head.joint_values(out, nullptr, q);
  for (int m1 = 0; m1 < 3; ++m1) {
    for (int m0 = 0; m0 < 3; ++m0) {
      const float q0[3] = {-2, 1, 4}, q1[3] = {0, 0, 3};
      EXPECT_FLOAT_EQ(q[m0 + 3 * m1], (q0[m0] + q1[m1]) / 2) << m0 << "," << m1;
    }
  }
  // The best joint action is (2, 2) = 8, value (4 + 3) / 2; masked, (2, 0) = 2 comes first
  // of the ties at (4 + 0) / 2 with (2, 1) = 5.
  float scratch[9], value = 0;
  std::uint8_t mask[9] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  EXPECT_EQ(head.best_action(out, nullptr, mask, scratch, &value), 8);
  EXPECT_FLOAT_EQ(value, 3.5f);
  mask[8] = 0;
  EXPECT_EQ(head.best_action(out, nullptr, mask, scratch, &value), 2);
  EXPECT_FLOAT_EQ(value, 2.0f);
  // dL/d out for dL/dQ_0 = 3, dL/dQ_1 = 6 at a = (2, 1): V gets 9; branch 0 [-1, -1, 2];
  // branch 1 [-2, 4, -2].
  const float g[2] = {3, 6};
  float dout[7];
  head.component_backward(2 + 3 * 1, g, dout);
  const float want[7] = {9, -1, -1, 2, -2, 4, -2};
  for (int i = 0; i < 7; ++i) EXPECT_FLOAT_EQ(dout[i], want[i]) << i;
  EXPECT_THROW(QHead(HeadKind::kBranching, {3, 0}), std::invalid_argument);
  EXPECT_THROW(parse_head("tree"), ConfigError);
}

// The gradient of L = sum_j sum_u c_u Q_u(s_j, a_j) through the head and the network equals
// finite differences of L (float32 network, double-precision differences of a smooth part).
TEST(QHead, BackwardThroughTheNetworkMatchesFiniteDifferences) {
  for (const HeadKind kind : {HeadKind::kDueling, HeadKind::kBranching}) {
    const QHead head(kind, {3, 3});
    Mlp net({4, 5, head.output_size()});
    net.initialise(3, Init::kXavier);
    Workspace ws(net, 2);
    const float x[2][4] = {{0.3f, -0.2f, 0.9f, 0.1f}, {-0.5f, 0.4f, 0.2f, 0.7f}};
    const int actions[2] = {4, 7};
    const float coef[2] = {0.7f, -1.3f};
    auto loss = [&](const Mlp& m) {
      Workspace w(m, 2);
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) w.input()(i, j) = x[j][i];
      forward(m, w, 2);
      double total = 0;
      for (int j = 0; j < 2; ++j) {
        float qc[2] = {0, 0};
        head.component_values(w.output().col(j).data(), nullptr, actions[j], qc);
        for (int u = 0; u < head.components(); ++u) total += coef[u] * qc[u];
      }
      return total;
    };
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 4; ++i) ws.input()(i, j) = x[j][i];
    forward(net, ws, 2);
    for (int j = 0; j < 2; ++j) {
      head.component_backward(actions[j], coef, ws.output_grad().col(j).data());
    }
    Eigen::VectorXf grad(net.num_params());
    backward(net, ws, 2, grad);
    for (Eigen::Index p = 0; p < net.num_params(); p += 3) {
      Mlp plus = net, minus = net;
      const float h = 1e-2f;
      plus.params()[p] += h;
      minus.params()[p] -= h;
      const double numeric = (loss(plus) - loss(minus)) / (2.0 * h);
      EXPECT_NEAR(grad[p], numeric, 2e-3 + 2e-2 * std::fabs(numeric))
          << head_name(kind) << " param " << p;
    }
  }
}

TEST(SumTree, TotalsAndPrefixSearchByHand) {
  SumTree tree(5);  // 8 leaves inside
  const double p[5] = {1, 0, 3, 2, 4};
  for (int i = 0; i < 5; ++i) tree.set(i, p[i]);
  EXPECT_DOUBLE_EQ(tree.total(), 10);
  // Cumulative [1, 1, 4, 6, 10]: prefixes in [0, 1) -> 0, [1, 4) -> 2, [4, 6) -> 3, [6, 10) -> 4.
  EXPECT_EQ(tree.find(0.0), 0);
  EXPECT_EQ(tree.find(0.999), 0);
  EXPECT_EQ(tree.find(1.0), 2);  // leaf 1 is empty
  EXPECT_EQ(tree.find(3.999), 2);
  EXPECT_EQ(tree.find(4.0), 3);
  EXPECT_EQ(tree.find(9.999), 4);
  EXPECT_EQ(tree.find(10.0), 4);  // clamped below the total
  EXPECT_EQ(tree.find(-1.0), 0);  // clamped at 0
  tree.set(4, 0.0);
  EXPECT_DOUBLE_EQ(tree.total(), 6);
  EXPECT_EQ(tree.find(100.0), 3);  // never an empty leaf
  tree.clear();
  EXPECT_EQ(tree.find(0.5), -1);
  EXPECT_THROW(tree.set(5, 1.0), std::invalid_argument);
  EXPECT_THROW(tree.set(0, -1.0), std::invalid_argument);
  EXPECT_THROW(tree.set(0, std::nan("")), std::invalid_argument);
}

TEST(SumTree, AgreesWithALinearScan) {
  Rng rng(4);
  SumTree tree(37);
  std::vector<double> p(37, 0.0);
  for (int step = 0; step < 2000; ++step) {
    const int i = static_cast<int>(rng.uniform_int(37));
    p[i] = rng.uniform() < 0.1 ? 0.0 : rng.uniform(0.0, 5.0);
    tree.set(i, p[i]);
    double total = 0;
    for (const double v : p) total += v;
    ASSERT_NEAR(tree.total(), total, 1e-9);
    const double prefix = rng.uniform(0.0, total);
    int want = -1;
    double run = 0;
    for (int k = 0; k < 37; ++k) {
      run += p[k];
      if (p[k] > 0 && prefix < run) {
        want = k;
        break;
      }
    }
    if (want < 0) continue;  // the prefix is within rounding of the total
    ASSERT_EQ(tree.find(prefix), want) << "step " << step;
  }
}

TEST(PrioritizedReplay, ImportanceWeightsAndPriorityUpdateByHand) {
  ReplayMemory memory(4, 1, 2);
  memory.enable_priorities();
  const float s[1] = {0.0f};
  const std::uint8_t mask[2] = {1, 1};
  for (int k = 0; k < 3; ++k) memory.push(s, 0, static_cast<float>(k), s, mask, false);
  EXPECT_FLOAT_EQ(memory.priority_at(2), 1.0f);  // new transitions get the largest so far
  // p = (|delta| + eps)^alpha with alpha = 0.5, eps = 0: |delta| = 1, 4, 9 -> p = 1, 2, 3.
  memory.set_priority(0, 1.0, 0.5, 0.0);
  memory.set_priority(1, 4.0, 0.5, 0.0);
  memory.set_priority(2, 9.0, 0.5, 0.0);
  EXPECT_FLOAT_EQ(memory.priority_at(1), 2.0f);
  EXPECT_FLOAT_EQ(memory.max_priority(), 3.0f);
  // Three strata of the mass 6: [0, 2) [2, 4) [4, 6); whatever u, slot 0 covers [0, 1),
  // slot 1 [1, 3), slot 2 [3, 6). With beta = 1: w_i = (3 p_i / 6)^-1 / max.
  Rng rng(1);
  Batch batch(1, 3);
  for (int trial = 0; trial < 20; ++trial) {
    memory.sample_prioritized(rng, 3, 1.0, batch);
    ASSERT_TRUE(batch.weighted);
    float max_w = 0;
    for (int j = 0; j < 3; ++j) max_w = std::max(max_w, 2.0f / memory.priority_at(batch.slots[j]));
    for (int j = 0; j < 3; ++j) {
      const float want = 2.0f / memory.priority_at(batch.slots[j]) / max_w;
      EXPECT_NEAR(batch.weights[j], want, 1e-6);
      EXPECT_EQ(batch.rewards[j], static_cast<float>(batch.slots[j]));
    }
    EXPECT_EQ(batch.slots[2], 2);  // the last stratum [4, 6) lies in slot 2
  }
  // A new transition takes the maximum, 3.
  memory.push(s, 1, 5.0f, s, mask, true);
  EXPECT_FLOAT_EQ(memory.priority_at(3), 3.0f);
}

AgentConfig components_config() {
  AgentConfig c;
  c.gamma = 0.5;
  c.batch_size = 1;
  c.replay_capacity = 16;
  c.loss = "mse";
  c.learn_start_steps = 1000000;  // observe() never updates by itself
  c.target_sync_steps = 1000000;
  return c;
}

TEST(NStep, ReturnsAndBootstrapsByHand) {
  // n = 3, gamma = 0.5, rewards 1, 2, 4, 8, 16 over a 5-step episode.
  AgentConfig c = components_config();
  c.n_step = 3;
  DqnAgent agent(Algo::kUavnav, c, 1, 2, 1);
  Rng rng(1);
  const std::uint8_t mask[2] = {1, 1};
  const std::uint8_t none[2] = {0, 0};
  const double r[5] = {1, 2, 4, 8, 16};
  for (int t = 0; t < 5; ++t) {
    const float s[1] = {static_cast<float>(t)}, s2[1] = {static_cast<float>(t + 1)};
    const bool done = t == 4;
    agent.observe(s, t % 2, r[t], s2, done ? none : mask, done, rng, nullptr);
    // Nothing is stored until s_{t+3} is known (or the episode ends).
    EXPECT_EQ(agent.memory().size(), t < 2 ? 0 : t < 4 ? t - 1 : 5) << "t " << t;
  }
  const ReplayMemory& m = agent.memory();
  // slot: (s, a, R, s', done)
  const float want_r[5] = {1 + 0.5f * 2 + 0.25f * 4, 2 + 0.5f * 4 + 0.25f * 8,
                           4 + 0.5f * 8 + 0.25f * 16, 8 + 0.5f * 16, 16};
  const float want_next[5] = {3, 4, 5, 5, 5};
  const bool want_done[5] = {false, false, true, true, true};
  for (int i = 0; i < 5; ++i) {
    EXPECT_FLOAT_EQ(m.obs()(0, i), static_cast<float>(i)) << i;
    EXPECT_EQ(m.actions()[i], i % 2) << i;
    EXPECT_FLOAT_EQ(m.rewards()[i], want_r[i]) << i;
    EXPECT_FLOAT_EQ(m.next_obs()(0, i), want_next[i]) << i;
    EXPECT_EQ(m.done_at(i), want_done[i]) << i;
  }
  // A bootstrapped sample's target is R + gamma^3 v: with MSE and a batch of one the loss
  // is (Q(s, a) - y)^2.
  Batch batch(1, 1);
  m.gather(0, 0, batch);
  batch.size = 1;
  Workspace ws(agent.online(), 1);
  ws.input()(0, 0) = 0.0f;
  forward(agent.online(), ws, 1);
  const float q = ws.output()(0, 0);
  const float y = want_r[0] + 0.125f * m.next_values()[0];
  EXPECT_NEAR(agent.update(batch), (q - y) * (q - y), 1e-5);
}

// Double DQN: y = R + gamma Q(s', argmax_a' Q(s', a'; theta); theta^-), with theta^- made to
// disagree with theta; and the branching target y = R + gamma mean_u Q_u^-(s', a*_u) with
// the components' mean loss. Checked through the loss of a batch of one (MSE).
TEST(DoubleAndBranching, TargetsByHand) {
  for (const std::string head : {"joint", "branching"}) {
    AgentConfig c = components_config();
    c.target = "double";
    c.head = head;
    c.hidden_units = 6;
    DqnAgent agent(Algo::kUavnav, c, 2, 9, 3, {3, 3});
    Rng rng(5);
    for (Eigen::Index p = 0; p < agent.target().num_params(); ++p) {
      agent.target().params()[p] = static_cast<float>(rng.uniform(-1, 1));  // theta^- != theta
    }
    const float s[2] = {0.2f, 0.7f}, s2[2] = {0.9f, 0.1f};
    std::uint8_t mask[9] = {1, 0, 1, 1, 0, 1, 0, 1, 1};
    agent.remember(s, 5, 1.5, s2, mask, false);
    Batch batch(2, 1);
    agent.memory().gather(0, 0, batch);
    batch.size = 1;
    // Independent evaluation of each network's values.
    const QHead qhead(parse_head(head), {3, 3});
    auto outputs = [](const Mlp& net, const float* x) {
      Workspace w(net, 1);
      w.input()(0, 0) = x[0];
      w.input()(1, 0) = x[1];
      forward(net, w, 1);
      return std::vector<float>(w.output().data(), w.output().data() + net.output_size());
    };
    // Q of one joint action: a joint head's output, or the mean of the branch values
    // V + A_{u, m_u} - mean_k A_{u, k}.
    auto joint_q = [&](const std::vector<float>& o, int a, float* comps) {
      if (head == "joint") {
        comps[0] = o[a];
        return o[a];
      }
      const int moves[2] = {a % 3, a / 3};
      float sum = 0;
      for (int u = 0; u < 2; ++u) {
        const float mean = (o[1 + 3 * u] + o[2 + 3 * u] + o[3 + 3 * u]) / 3;
        comps[u] = o[0] + o[1 + 3 * u + moves[u]] - mean;
        sum += comps[u];
      }
      return sum / 2;
    };
    const auto online_next = outputs(agent.online(), s2);
    const auto target_next = outputs(agent.target(), s2);
    int best = -1;
    float best_q = 0, comps[2];
    for (int a = 0; a < 9; ++a) {
      const float qa = joint_q(online_next, a, comps);
      if (mask[a] && (best < 0 || qa > best_q)) {
        best = a;
        best_q = qa;
      }
    }
    // The target network's own argmax differs in this case, so a max target would differ.
    int target_best = -1;
    float target_best_q = 0;
    for (int a = 0; a < 9; ++a) {
      const float qa = joint_q(target_next, a, comps);
      if (mask[a] && (target_best < 0 || qa > target_best_q)) {
        target_best = a;
        target_best_q = qa;
      }
    }
    EXPECT_NE(best, target_best) << head << ": choose another seed";
    const float y = 1.5f + 0.5f * joint_q(target_next, best, comps);
    joint_q(outputs(agent.online(), s), 5, comps);
    const int parts = head == "joint" ? 1 : 2;
    double want = 0;
    for (int u = 0; u < parts; ++u) want += (comps[u] - y) * (comps[u] - y);
    want /= parts;
    EXPECT_NEAR(agent.update(batch), want, 1e-4 * (1 + want)) << head;
    EXPECT_EQ(qhead.output_size(), agent.online().output_size());
  }
}

TEST(PrioritizedReplay, UpdateSetsThePriorityOfTheSampledSlot) {
  AgentConfig c = components_config();
  c.replay = "prioritized";
  c.priority_alpha = 0.5;
  c.priority_epsilon = 0.01;
  DqnAgent agent(Algo::kUavnav, c, 1, 2, 2);
  const std::uint8_t none[2] = {0, 0};
  const float s[1] = {0.5f};
  agent.remember(s, 1, 3.0, s, none, true);  // y = 3
  Workspace ws(agent.online(), 1);
  ws.input()(0, 0) = 0.5f;
  forward(agent.online(), ws, 1);
  const double delta = std::fabs(ws.output()(1, 0) - 3.0);
  Rng rng(3);
  Batch batch(1, 1);
  agent.memory().sample_prioritized(rng, 1, 1.0, batch);
  agent.update(batch);
  EXPECT_NEAR(agent.memory().priority_at(0), std::sqrt(delta + 0.01), 1e-5);
}

TEST(Demonstrations, LargeMarginLossByHand) {
  // J = max_a [Q(a) + l [a != E]] - Q(E).
  struct Case {
    std::vector<float> q;
    int expert;
    float margin;
    float want_loss;
    int want_best;
  };
  const Case cases[] = {
      {{1.0f, 2.0f, 0.5f}, 0, 0.8f, 1.8f, 1},  // 2 + 0.8 - 1
      {{1.0f, 2.0f, 0.5f}, 1, 0.8f, 0.0f, 1},  // 1.8 and 1.3 stay below 2
      {{1.0f, 2.0f, 0.5f}, 2, 0.8f, 2.3f, 1},  // 2.8 - 0.5
      {{1.0f, 1.2f, 1.0f}, 1, 0.2f, 0.0f, 1},  // a tie with the expert: no loss
      {{3.0f, 1.0f}, 1, 0.0f, 2.0f, 0},        // no margin: plain max - Q(E)
      {{0.5f, 0.5f, 0.1f}, 2, 0.1f, 0.5f, 0},  // ties among the others: the lowest index
  };
  for (const Case& k : cases) {
    int best = -1;
    EXPECT_NEAR(large_margin_loss(k.q, k.expert, k.margin, &best), k.want_loss, 1e-6);
    EXPECT_EQ(best, k.want_best);
  }
}

// Q(x, .) of the online network through the agent's head.
std::vector<float> q_values(DqnAgent& agent, const std::vector<float>& x) {
  Workspace ws(agent.online(), 1);
  for (int i = 0; i < static_cast<int>(x.size()); ++i) ws.input()(i, 0) = x[i];
  forward(agent.online(), ws, 1);
  std::vector<float> q(static_cast<std::size_t>(agent.num_actions()));
  agent.head().joint_values(ws.output().data(), ws.input().data(), q.data());
  return q;
}

TEST(Demonstrations, MarginLossMakesTheExpertsActionTheGreedyOne) {
  const std::vector<float> x = {0.3f, -0.2f, 0.7f};
  const int expert = 3;  // branching: m_0 = 1, m_1 = 1
  const std::uint8_t none[4] = {0, 0, 0, 0};
  for (const std::string head : {"joint", "dueling", "branching"}) {
    AgentConfig c = components_config();
    c.head = head;
    c.learning_rate = 1e-2;
    c.demo_margin = 0.8;
    // The first seed whose untrained network does not already prefer the expert's action.
    std::uint64_t seed = 1;
    for (;; ++seed) {
      DqnAgent probe(Algo::kUavnav, c, 3, 4, seed, {2, 2});
      const auto q = q_values(probe, x);
      if (std::max_element(q.begin(), q.end()) - q.begin() != expert) break;
    }
    // The loss of one update is the TD loss plus lambda_E J of the untrained Q.
    c.demo_loss_weight = 0.0;
    DqnAgent td_only(Algo::kUavnav, c, 3, 4, seed, {2, 2});
    c.demo_loss_weight = 2.0;
    DqnAgent agent(Algo::kUavnav, c, 3, 4, seed, {2, 2});
    const float j0 = large_margin_loss(q_values(agent, x), expert, 0.8f, nullptr);
    ASSERT_GT(j0, 0.0f) << head;
    for (DqnAgent* a : {&td_only, &agent}) {
      a->remember(x, expert, 0.0, x, none, true);
      a->end_demonstrations();
    }
    Batch batch(3, 1);
    Rng rng(5);
    agent.memory().sample(rng, 1, batch);
    const double with_margin = agent.update(batch);
    EXPECT_NEAR(with_margin - td_only.update(batch), 2.0 * j0, 1e-4 * (1 + j0)) << head;
    for (int k = 0; k < 400; ++k) agent.update(batch);
    const auto q = q_values(agent, x);
    float other = -1e30f;
    for (int a = 0; a < 4; ++a)
      if (a != expert) other = std::max(other, q[a]);
    EXPECT_GT(q[expert] - other, 0.7f) << head;  // the margin, 0.8, nearly reached
  }
}

// Plays the first legal joint action: a stand-in for the planner.
class FirstLegal final : public env::Policy {
 public:
  void begin_episode(std::uint64_t) override { ++episodes; }
  int select_action(const env::State& state) override {
    for (int a = 0; a < state.num_distinct_actions(); ++a) {
      if (state.is_legal(a)) {
        chosen.push_back(a);
        return a;
      }
    }
    return -1;
  }
  std::string name() const override { return "first-legal"; }
  int episodes = 0;
  std::vector<int> chosen;
};

TEST(Demonstrations, TheTeacherPlaysTheFirstEpisodesAndTheyAreKept) {
  ToyGame game;
  AgentConfig c = components_config();
  c.learn_start_steps = 8;
  c.batch_size = 4;
  c.replay_capacity = 64;
  c.demo_episodes = 2;
  DqnAgent agent(Algo::kUavnav, c, game.observation_size(), game.num_distinct_actions(), 3);
  EXPECT_THROW(Trainer(game, agent, 3), std::invalid_argument);  // demonstrations need a teacher
  FirstLegal teacher;
  Trainer trainer(game, agent, 3, &teacher);
  int demo_steps = 0;
  for (int e = 0; e < 2; ++e) {
    const EpisodeStats stats = trainer.run_episode(e);
    EXPECT_TRUE(stats.demonstration);
    demo_steps += stats.steps;
  }
  EXPECT_EQ(teacher.episodes, 2);
  EXPECT_EQ(agent.memory().kept(), demo_steps);
  const std::vector<int> demos = teacher.chosen;
  ASSERT_EQ(static_cast<int>(demos.size()), demo_steps);
  for (int i = 0; i < demo_steps; ++i) EXPECT_EQ(agent.memory().actions()[i], demos[i]) << i;
  // The next episodes are the agent's, and never overwrite the demonstrations.
  for (int e = 2; e < 8; ++e) EXPECT_FALSE(trainer.run_episode(e).demonstration);
  EXPECT_EQ(teacher.episodes, 2);
  EXPECT_EQ(agent.memory().kept(), demo_steps);
  for (int i = 0; i < demo_steps; ++i) EXPECT_EQ(agent.memory().actions()[i], demos[i]) << i;
  // dqn keeps no memory to hold them.
  EXPECT_THROW(DqnAgent(Algo::kDqn, c, 3, 9, 1), ConfigError);
}

TEST(Demonstrations, TheTeacherLabelsTheAgentsStatesAtTheRate) {
  // After the demonstrations, a share expert_label_rate of the agent's own steps gets the
  // teacher's action at that state as its expert action (DAgger); n = 3, so a label must
  // follow its state through the pending n-step ring.
  ToyGame game;
  for (const double rate : {1.0, 0.5}) {
    AgentConfig c = components_config();
    c.n_step = 3;
    c.replay_capacity = 256;
    c.demo_episodes = 1;
    c.expert_label_rate = rate;
    c.epsilon_start = c.epsilon_end = 1.0;  // the agent explores: its actions are not the teacher's
    DqnAgent agent(Algo::kUavnav, c, game.observation_size(), game.num_distinct_actions(), 3);
    EXPECT_THROW(Trainer(game, agent, 3), std::invalid_argument);  // labels need a teacher
    FirstLegal teacher;
    Trainer trainer(game, agent, 3, &teacher);
    const EpisodeStats demo = trainer.run_episode(0);
    EXPECT_EQ(demo.labels, 0);
    const int kept = agent.memory().kept();
    ASSERT_EQ(kept, demo.steps);
    int labels = 0, steps = 0;
    for (int e = 1; e < 6; ++e) {
      const EpisodeStats stats = trainer.run_episode(e);
      labels += stats.labels;
      steps += stats.steps;
    }
    const ReplayMemory& m = agent.memory();
    ASSERT_EQ(m.size(), kept + steps);
    // The teacher's choices after the demonstration are the labels, in step order.
    const std::vector<int> chosen(teacher.chosen.begin() + kept, teacher.chosen.end());
    ASSERT_EQ(static_cast<int>(chosen.size()), labels);
    int seen = 0, differ = 0;
    for (int i = 0; i < kept; ++i) EXPECT_EQ(m.expert_at(i), m.actions()[i]) << i;
    for (int i = kept; i < m.size(); ++i) {
      if (m.expert_at(i) < 0) continue;
      EXPECT_EQ(m.expert_at(i), chosen[seen]) << i;
      differ += m.expert_at(i) != m.actions()[i] ? 1 : 0;
      ++seen;
    }
    EXPECT_EQ(seen, labels);
    EXPECT_GT(differ, 0);
    if (rate == 1.0) {
      EXPECT_EQ(labels, steps);
    } else {
      EXPECT_GT(labels, steps / 4);
      EXPECT_LT(labels, 3 * steps / 4);
    }
  }
  // dqn keeps no memory to hold them.
  AgentConfig c = components_config();
  c.expert_label_rate = 0.5;
  EXPECT_THROW(DqnAgent(Algo::kDqn, c, 3, 9, 1), ConfigError);
}

TEST(Demonstrations, MarginLossAppliesToALabelledTransition) {
  // A transition of the agent's own action with the teacher's label: the update's loss is
  // TD plus lambda_E J toward the label, not toward the stored action.
  const std::vector<float> x = {0.3f, -0.2f, 0.7f};
  const std::uint8_t none[4] = {0, 0, 0, 0};
  AgentConfig c = components_config();
  c.head = "dueling";
  c.demo_episodes = 0;
  c.expert_label_rate = 0.5;
  c.demo_loss_weight = 2.0;
  DqnAgent agent(Algo::kUavnav, c, 3, 4, 1);
  EXPECT_TRUE(agent.margin_active());
  const auto q = q_values(agent, x);
  // The label: the action with the lowest Q, so that J > 0; the agent played another.
  const int label = static_cast<int>(std::min_element(q.begin(), q.end()) - q.begin());
  const int played = (label + 1) % 4;
  const float j0 = large_margin_loss(q, label, 0.8f, nullptr);
  ASSERT_GT(j0, 0.0f);
  DqnAgent unlabelled(Algo::kUavnav, c, 3, 4, 1);
  agent.remember(x, played, 0.0, x, none, true, label);
  unlabelled.remember(x, played, 0.0, x, none, true);
  Batch batch(3, 1), plain(3, 1);
  Rng rng(5), rng2(5);
  agent.memory().sample(rng, 1, batch);
  unlabelled.memory().sample(rng2, 1, plain);
  EXPECT_EQ(batch.experts[0], label);
  EXPECT_EQ(plain.experts[0], -1);
  EXPECT_NEAR(agent.update(batch) - unlabelled.update(plain), 2.0 * j0, 1e-4 * (1 + j0));
  // Without labels or demonstrations the margin never applies.
  c.expert_label_rate = 0.0;
  EXPECT_FALSE(DqnAgent(Algo::kUavnav, c, 3, 4, 1).margin_active());
}

std::vector<float> train_uavnav_toy(std::uint64_t seed, const std::string& head) {
  ToyGame game;
  AgentConfig c;
  c.gamma = 0.9;
  c.learning_rate = 1e-3;
  c.epsilon_decay_episodes = 20;
  c.replay_capacity = 500;
  c.learn_start_steps = 32;
  c.target_sync_steps = 25;
  c.target = "double";
  c.head = head;
  c.n_step = 3;
  c.replay = "prioritized";
  c.train_episodes = 30;
  DqnAgent agent(Algo::kUavnav, c, game.observation_size(), game.num_distinct_actions(), seed,
                 game.action_factors());
  Trainer trainer(game, agent, seed);
  for (int e = 0; e < 30; ++e) trainer.run_episode(e);
  const auto& p = agent.online().params();
  return {p.data(), p.data() + p.size()};
}

TEST(UavnavAgent, SameSeedSameBits) {
  for (const std::string head : {"dueling", "branching"}) {
    const auto a = train_uavnav_toy(11, head);
    const auto b = train_uavnav_toy(11, head);
    const auto c = train_uavnav_toy(12, head);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)), 0) << head;
    EXPECT_NE(std::memcmp(a.data(), c.data(), a.size() * sizeof(float)), 0) << head;
  }
}

TEST(UavnavAgent, ConfigValidationNamesTheKey) {
  AgentConfig c;
  c.n_step = 0;
  EXPECT_THROW(validate_agent_config(c), ConfigError);
  c = AgentConfig{};
  c.target = "triple";
  try {
    validate_agent_config(c);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("agent.target"), std::string::npos) << e.what();
  }
  c = AgentConfig{};
  c.replay = "ranked";
  EXPECT_THROW(validate_agent_config(c), ConfigError);
  EXPECT_EQ(parse_algo("uavnav"), Algo::kUavnav);
  EXPECT_EQ(agent_section(Algo::kUavnav), "agent_uavnav");
  // A branching head needs factors that multiply to the joint actions.
  c = AgentConfig{};
  c.head = "branching";
  EXPECT_THROW(DqnAgent(Algo::kUavnav, c, 3, 9, 1, {2, 3}), std::invalid_argument);
}

}  // namespace
}  // namespace uavnav::rl
