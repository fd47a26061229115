// The Q-network: forward against a naive double-precision reference, every gradient of the
// TD loss (eq. 27, MSE and Huber) against central finite differences, and the optimisers
// against their formulas.
#include "uavnav/rl/network.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/rl/optimizer.hpp"

namespace uavnav::rl {
namespace {

// Random parameters (biases too, so that ReLUs are mixed) and inputs.
// Wide layers use He weights so that activations keep their scale.
void randomise(Mlp& net, Workspace& ws, int n, std::uint64_t seed) {
  Rng rng(seed);
  const bool wide = net.input_size() > 10;
  if (wide) net.initialise(seed, Init::kHe);
  for (Eigen::Index i = 0; i < net.num_params(); ++i) {
    if (!wide) net.params()[i] = static_cast<float>(rng.uniform(-0.8, 0.8));
  }
  for (int l = 0; l < net.num_layers(); ++l) {
    for (int r = 0; r < net.layer_sizes()[l + 1]; ++r) {
      net.params()[net.bias_offset(l) + r] = static_cast<float>(rng.uniform(-0.3, 0.3));
    }
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < net.input_size(); ++i) {
      ws.input()(i, j) = static_cast<float>(rng.uniform(-1.0, 1.0));
    }
  }
}

// Q(s_j, .) in double precision, straight from the definitions.
std::vector<double> reference_forward(const Mlp& net, const Workspace& ws, int j) {
  std::vector<double> a(net.input_size());
  for (int i = 0; i < net.input_size(); ++i) {
    a[i] = const_cast<Workspace&>(ws).input()(i, j);
  }
  for (int l = 0; l < net.num_layers(); ++l) {
    const auto w = net.weight(l);
    const auto b = net.bias(l);
    std::vector<double> z(w.rows());
    for (int r = 0; r < w.rows(); ++r) {
      double s = b[r];
      for (int c = 0; c < w.cols(); ++c) s += static_cast<double>(w(r, c)) * a[c];
      z[r] = (l + 1 < net.num_layers()) ? std::max(s, 0.0) : s;
    }
    a = z;
  }
  return a;
}

TEST(Network, ForwardMatchesReference) {
  Mlp net({5, 7, 6, 4});
  Workspace ws(net, 3);
  randomise(net, ws, 3, 11);
  forward(net, ws, 3);
  for (int j = 0; j < 3; ++j) {
    const auto ref = reference_forward(net, ws, j);
    for (int a = 0; a < 4; ++a) EXPECT_NEAR(ws.output()(a, j), ref[a], 1e-5);
  }
  const std::vector<int> actions{2, 0, 3};
  forward_selected(net, ws, 3, actions);
  for (int j = 0; j < 3; ++j) EXPECT_FLOAT_EQ(ws.selected()[j], ws.output()(actions[j], j));
}

// Acting and bootstrap values see a state alone, the update sees it in a minibatch: both
// must give the same bits, on our agents' shape (138 inputs) and the paper's (13).
TEST(Network, OneStateAndABatchGiveTheSameBits) {
  for (const int inputs : {13, 138}) {
    Mlp net({inputs, 100, 100, 125});
    Workspace batch(net, 32);
    randomise(net, batch, 32, 21);
    forward(net, batch, 32);
    Workspace one(net, 1);
    std::vector<int> actions(32);
    for (int j = 0; j < 32; ++j) {
      one.input().col(0) = batch.input().col(j);
      forward(net, one, 1);
      for (int a = 0; a < 125; ++a) {
        ASSERT_EQ(one.output()(a, 0), batch.output()(a, j)) << inputs << " state " << j;
      }
      actions[j] = (7 * j) % 125;
    }
    forward_selected(net, batch, 32, actions);
    for (int j = 0; j < 32; ++j) {
      EXPECT_EQ(batch.selected()[j], batch.output()(actions[j], j)) << inputs << " state " << j;
    }
  }
}

TEST(Network, ParameterLayoutAndShapes) {
  Mlp net({16, 100, 100, 125});
  EXPECT_EQ(net.num_params(), 16 * 100 + 100 + 100 * 100 + 100 + 100 * 125 + 125);
  EXPECT_EQ(net.num_layers(), 3);
  EXPECT_EQ(net.bias_offset(0), 1600);
  EXPECT_EQ(net.weight_offset(1), 1700);
  EXPECT_EQ(net.weight(2).rows(), 125);
  EXPECT_EQ(net.weight(2).cols(), 100);
}

TEST(Network, InitialisationIsSeededAndBounded) {
  Mlp a({16, 100, 125}), b({16, 100, 125}), c({16, 100, 125});
  a.initialise(7, Init::kHe);
  b.initialise(7, Init::kHe);
  c.initialise(8, Init::kHe);
  EXPECT_EQ(a.params(), b.params());
  EXPECT_NE(a.params(), c.params());
  const float he0 = std::sqrt(6.0f / 16.0f);
  EXPECT_LE(a.weight(0).cwiseAbs().maxCoeff(), he0);
  EXPECT_GT(a.weight(0).cwiseAbs().maxCoeff(), 0.9f * he0);
  EXPECT_EQ(a.bias(0).cwiseAbs().maxCoeff(), 0.0f);
  Mlp x({16, 100, 125});
  x.initialise(7, Init::kXavier);
  EXPECT_LE(x.weight(1).cwiseAbs().maxCoeff(), std::sqrt(6.0f / 225.0f));
  EXPECT_THROW(parse_init("zeros"), ConfigError);
  EXPECT_THROW(parse_loss("l1"), ConfigError);
}

// Loss of the current parameters (forward_selected + td_loss).
double loss_at(const Mlp& net, Workspace& ws, int n, const std::vector<int>& actions,
               const Eigen::VectorXf& y, Loss loss) {
  forward_selected(net, ws, n, actions);
  return td_loss(loss, ws, y, n);
}

void check_gradients(const std::vector<int>& shape, int n, Loss loss, int stride,
                     std::uint64_t seed) {
  Mlp net(shape);
  Workspace ws(net, n);
  randomise(net, ws, n, seed);
  Rng rng(seed + 1);
  std::vector<int> actions(n);
  Eigen::VectorXf y(n);
  for (int j = 0; j < n; ++j) {
    actions[j] = static_cast<int>(rng.uniform_int(static_cast<std::uint32_t>(shape.back())));
    y[j] = static_cast<float>(rng.uniform(-3.0, 3.0));  // both Huber branches
  }
  loss_at(net, ws, n, actions, y, loss);
  Eigen::VectorXf grad(net.num_params());
  backward_selected(net, ws, n, actions, grad);
  const float h = 1e-3f;
  int checked = 0;
  for (Eigen::Index i = 0; i < net.num_params(); i += stride) {
    const float saved = net.params()[i];
    net.params()[i] = saved + h;
    const double up = loss_at(net, ws, n, actions, y, loss);
    net.params()[i] = saved - h;
    const double down = loss_at(net, ws, n, actions, y, loss);
    net.params()[i] = saved;
    const double fd = (up - down) / (2.0 * h);
    ASSERT_NEAR(grad[i], fd, 2e-3 + 2e-2 * std::fabs(fd)) << "parameter " << i;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(Network, EveryGradientMatchesFiniteDifferencesMse) {
  check_gradients({5, 7, 6, 4}, 3, Loss::kMse, 1, 21);
}

TEST(Network, EveryGradientMatchesFiniteDifferencesHuber) {
  check_gradients({5, 7, 6, 4}, 4, Loss::kHuber, 1, 22);
}

TEST(Network, GradientsOfOneHiddenLayerAndLinearNets) {
  check_gradients({4, 9, 3}, 5, Loss::kMse, 1, 23);
  check_gradients({4, 3}, 5, Loss::kHuber, 1, 24);
}

TEST(Network, GradientsOfThePaperShapeStrided) {
  check_gradients({16, 100, 100, 125}, 8, Loss::kMse, 37, 25);
}

TEST(Network, TdLossValues) {
  Mlp net({1, 2});
  Workspace ws(net, 2);
  net.params() << 0.0f, 0.0f, 1.0f, 2.0f;  // W = 0, b = (1, 2): Q = (1, 2) for any s
  ws.input().setZero();
  const std::vector<int> actions{0, 1};
  Eigen::VectorXf y(2);
  y << 0.5f, 5.0f;  // d = 0.5 and -3
  forward_selected(net, ws, 2, actions);
  EXPECT_NEAR(td_loss(Loss::kMse, ws, y, 2), (0.25 + 9.0) / 2, 1e-6);
  EXPECT_NEAR(ws.selected_grad()[0], 0.5f, 1e-6);
  EXPECT_NEAR(ws.selected_grad()[1], -3.0f, 1e-6);
  EXPECT_NEAR(td_loss(Loss::kHuber, ws, y, 2), (0.125 + 2.5) / 2, 1e-6);
  EXPECT_NEAR(ws.selected_grad()[0], 0.25f, 1e-6);
  EXPECT_NEAR(ws.selected_grad()[1], -0.5f, 1e-6);
}

TEST(Network, MaskedArgmax) {
  const float q[5] = {3.0f, 9.0f, 1.0f, 9.0f, 8.0f};
  const std::uint8_t all[5] = {1, 1, 1, 1, 1};
  const std::uint8_t some[5] = {1, 0, 1, 0, 1};
  const std::uint8_t none[5] = {0, 0, 0, 0, 0};
  EXPECT_EQ(masked_argmax(q, all), 1);  // ties: lowest index
  EXPECT_EQ(masked_argmax(q, some), 4);
  EXPECT_EQ(masked_argmax(q, none), -1);
}

TEST(Optimizer, SgdAndMomentum) {
  Eigen::VectorXf p(2), g(2);
  p << 1.0f, -1.0f;
  g << 0.5f, 2.0f;
  Optimizer sgd(OptimizerKind::kSgd, 0.1, 0.0, 2);
  sgd.step(p, g);
  EXPECT_FLOAT_EQ(p[0], 0.95f);
  EXPECT_FLOAT_EQ(p[1], -1.2f);
  Optimizer mom(OptimizerKind::kSgd, 0.1, 0.9, 2);
  p << 0.0f, 0.0f;
  mom.step(p, g);  // v = g
  mom.step(p, g);  // v = 0.9 g + g
  EXPECT_NEAR(p[0], -0.1f * (0.5f + 1.9f * 0.5f), 1e-6);
  EXPECT_EQ(mom.state().steps, 2);
}

// 37 parameters: the vector body and the scalar tail of every kernel width (simd_kernels).
TEST(Optimizer, AdamMatchesDoubleReference) {
  constexpr int kSize = 37;
  Eigen::VectorXf p(kSize), g(kSize);
  std::vector<double> rp(kSize), rm(kSize, 0.0), rv(kSize, 0.0);
  Rng rng(7);
  for (int i = 0; i < kSize; ++i) rp[i] = p[i] = static_cast<float>(rng.uniform(-1.0, 1.0));
  Optimizer adam(OptimizerKind::kAdam, 1e-2, 0.0, kSize);
  for (int t = 1; t <= 20; ++t) {
    for (int i = 0; i < kSize; ++i) g[i] = static_cast<float>(rng.uniform(-2.0, 2.0));
    if (t == 3) g[5] = 1e-3f;  // a small gradient next to large ones
    adam.step(p, g);
    for (int i = 0; i < kSize; ++i) {
      rm[i] = 0.9 * rm[i] + 0.1 * g[i];
      rv[i] = 0.999 * rv[i] + 0.001 * g[i] * g[i];
      const double m_hat = rm[i] / (1.0 - std::pow(0.9, t));
      const double v_hat = rv[i] / (1.0 - std::pow(0.999, t));
      rp[i] -= 1e-2 * m_hat / (std::sqrt(v_hat) + 1e-8);
      // float32 state over 20 steps: 1e-5 absolute on parameters of order 1.
      ASSERT_NEAR(p[i], rp[i], 1e-5) << "t " << t << " i " << i;
    }
  }
  EXPECT_EQ(adam.state().steps, 20);
  EXPECT_THROW(parse_optimizer("rmsprop"), ConfigError);
}

}  // namespace
}  // namespace uavnav::rl
