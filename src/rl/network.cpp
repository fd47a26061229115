#include "uavnav/rl/network.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "uavnav/core/error.hpp"
#include "uavnav/core/random.hpp"
#include "uavnav/rl/simd_kernels.hpp"

namespace uavnav::rl {

Init parse_init(const std::string& name) {
  if (name == "he") return Init::kHe;
  if (name == "xavier") return Init::kXavier;
  throw ConfigError("agent.init = '" + name + "': allowed values are 'he' and 'xavier'");
}

Loss parse_loss(const std::string& name) {
  if (name == "mse") return Loss::kMse;
  if (name == "huber") return Loss::kHuber;
  throw ConfigError("agent.loss = '" + name + "': allowed values are 'mse' and 'huber'");
}

Mlp::Mlp(std::vector<int> layer_sizes) : sizes_(std::move(layer_sizes)) {
  if (sizes_.size() < 2) throw std::invalid_argument("Mlp needs at least an input and output");
  Eigen::Index total = 0;
  for (std::size_t l = 0; l + 1 < sizes_.size(); ++l) {
    if (sizes_[l] <= 0 || sizes_[l + 1] <= 0) throw std::invalid_argument("Mlp layer size <= 0");
    offsets_.push_back(total);
    total += static_cast<Eigen::Index>(sizes_[l]) * sizes_[l + 1] + sizes_[l + 1];
  }
  params_ = Eigen::VectorXf::Zero(total);
}

Eigen::Map<const Eigen::MatrixXf> Mlp::weight(int l) const {
  return {params_.data() + offsets_[l], sizes_[l + 1], sizes_[l]};
}

Eigen::Map<const Eigen::VectorXf> Mlp::bias(int l) const {
  return {params_.data() + bias_offset(l), sizes_[l + 1]};
}

void Mlp::initialise(std::uint64_t seed, Init init) {
  Rng rng(seed);
  params_.setZero();
  for (int l = 0; l < num_layers(); ++l) {
    const double fan_in = sizes_[l];
    const double fan_out = sizes_[l + 1];
    const double limit =
        init == Init::kHe ? std::sqrt(6.0 / fan_in) : std::sqrt(6.0 / (fan_in + fan_out));
    float* w = params_.data() + offsets_[l];
    const Eigen::Index n = static_cast<Eigen::Index>(sizes_[l]) * sizes_[l + 1];
    for (Eigen::Index i = 0; i < n; ++i) w[i] = static_cast<float>(rng.uniform(-limit, limit));
  }
}

Workspace::Workspace(const Mlp& net, int max_batch) : max_batch_(max_batch) {
  if (max_batch <= 0) throw std::invalid_argument("Workspace max_batch <= 0");
  const auto& sizes = net.layer_sizes();
  for (int size : sizes) act_.push_back(Eigen::MatrixXf::Zero(size, max_batch));
  for (std::size_t l = 1; l + 1 < sizes.size(); ++l) {
    delta_.push_back(Eigen::MatrixXf::Zero(sizes[l], max_batch));
  }
  Eigen::Index largest_weight = 0;
  for (std::size_t l = 1; l + 1 < sizes.size(); ++l) {
    largest_weight = std::max<Eigen::Index>(largest_weight, Eigen::Index{sizes[l]} * sizes[l + 1]);
  }
  transposed_ = Eigen::VectorXf::Zero(largest_weight);
  selected_ = Eigen::VectorXf::Zero(max_batch);
  selected_grad_ = Eigen::VectorXf::Zero(max_batch);
  output_grad_ = Eigen::MatrixXf::Zero(sizes.back(), max_batch);
}

namespace {

// out(:, 0:n) = W_l in(:, 0:n) + b_l, then ReLU when `relu`; the product is detail::gemm,
// so one state and a batch give the same bits.
void dense_layer(const Mlp& net, int l, const Eigen::MatrixXf& in, Eigen::MatrixXf& out, int n,
                 bool relu) {
  const Eigen::Index rows = net.layer_sizes()[l + 1];
  const Eigen::Index cols = net.layer_sizes()[l];
  detail::selected_simd_kernels().gemm(
      {net.weight(l).data(), rows, in.data(), 1, cols, out.data(), rows, rows, n, cols});
  const float* b = net.bias(l).data();
  for (int j = 0; j < n; ++j) {
    float* y = out.col(j).data();
    for (Eigen::Index i = 0; i < rows; ++i) {
      const float v = y[i] + b[i];
      y[i] = relu && v < 0.0f ? 0.0f : v;
    }
  }
}

// act_[l+1] = relu(W_l act_[l] + b_l) for the hidden layers 0..last-1.
void hidden_forward(const Mlp& net, std::vector<Eigen::MatrixXf>& act, int last, int n) {
  for (int l = 0; l < last; ++l) dense_layer(net, l, act[l], act[l + 1], n, true);
}

// d[i] <- d[i] where a[i] > 0, else 0 (relu'), over `size` contiguous entries: a plain loop
// that the compiler vectorises, where Eigen's select() here stays scalar.
void relu_mask(const float* a, float* d, Eigen::Index size) {
  for (Eigen::Index i = 0; i < size; ++i) d[i] = a[i] > 0.0f ? d[i] : 0.0f;
}

}  // namespace

void backward_layers(const Mlp& net, Workspace& ws, int top, int n, Eigen::VectorXf& grad);

void forward(const Mlp& net, Workspace& ws, int n) {
  const int last = net.num_layers() - 1;
  hidden_forward(net, ws.act_, last, n);
  dense_layer(net, last, ws.act_[last], ws.act_[last + 1], n, false);
}

void forward_selected(const Mlp& net, Workspace& ws, int n, std::span<const int> actions) {
  const int last = net.num_layers() - 1;
  hidden_forward(net, ws.act_, last, n);
  const auto w = net.weight(last);
  const auto b = net.bias(last);
  const auto& h = ws.act_[last];
  for (int j = 0; j < n; ++j) {
    const int a = actions[j];
    // The order of detail::gemm (k ascending from 0), so Q(s_j, a_j) here has the bits of
    // forward()'s output.
    float acc = 0.0f;
    for (Eigen::Index k = 0; k < w.cols(); ++k) acc = acc + w(a, k) * h(k, j);
    ws.selected_[j] = acc + b[a];
  }
}

void backward_selected(const Mlp& net, Workspace& ws, int n, std::span<const int> actions,
                       Eigen::VectorXf& grad) {
  const auto& sizes = net.layer_sizes();
  const int last = net.num_layers() - 1;
  const auto& g = ws.selected_grad_;
  // Output layer: only row a_j of W and entry a_j of b receive sample j's gradient.
  Eigen::Map<Eigen::MatrixXf> gw(grad.data() + net.weight_offset(last), sizes[last + 1],
                                 sizes[last]);
  Eigen::Map<Eigen::VectorXf> gb(grad.data() + net.bias_offset(last), sizes[last + 1]);
  gw.setZero();
  gb.setZero();
  const auto w = net.weight(last);
  const auto& h = ws.act_[last];
  // Row a_j of dW gets g_j h_j^T, j ascending, walked one column of dW at a time: that
  // stays in L1, where a walk along the strided rows does not.
  const Eigen::Index outputs = sizes[last + 1];
  const Eigen::Index hidden = sizes[last];
  for (Eigen::Index k = 0; k < hidden; ++k) {
    float* gw_col = gw.data() + k * outputs;
    for (int j = 0; j < n; ++j) gw_col[actions[j]] += g[j] * h(k, j);
  }
  if (last > 0) {
    // dL/dz of the top hidden layer: g_j W(a_j, :)^T where relu'(z) = [h > 0], else 0.
    for (int j = 0; j < n; ++j) {
      const float* w_row = w.data() + actions[j];
      const float* h_col = h.col(j).data();
      float* d_col = ws.delta_[last - 1].col(j).data();
      for (Eigen::Index k = 0; k < hidden; ++k) {
        d_col[k] = h_col[k] > 0.0f ? g[j] * w_row[k * outputs] : 0.0f;
      }
    }
  }
  for (int j = 0; j < n; ++j) gb[actions[j]] += g[j];
  backward_layers(net, ws, last - 1, n, grad);
}

// Layers top..0, top down, from dL/dz of layer `top` (ws.output_grad_ for the output layer,
// else ws.delta_[top]): dW_l = delta_l act_l^T, db_l = sum_j delta_l, and
// delta_{l-1} = relu'(z_{l-1}) W_l^T delta_l.
void backward_layers(const Mlp& net, Workspace& ws, int top, int n, Eigen::VectorXf& grad) {
  const auto& sizes = net.layer_sizes();
  const int last = net.num_layers() - 1;
  const detail::SimdKernels& kernels = detail::selected_simd_kernels();
  for (int l = top; l >= 0; --l) {
    const auto delta = (l == last ? ws.output_grad_ : ws.delta_[l]).leftCols(n);
    Eigen::Map<Eigen::MatrixXf> gwl(grad.data() + net.weight_offset(l), sizes[l + 1], sizes[l]);
    Eigen::Map<Eigen::VectorXf> gbl(grad.data() + net.bias_offset(l), sizes[l + 1]);
    const Eigen::Index out = sizes[l + 1];
    const Eigen::Index in = sizes[l];
    // dW_l(i, k) = sum_j delta(i, j) act_l(k, j): B = act_l^T, read through its strides.
    kernels.gemm({delta.data(), out, ws.act_[l].data(), in, 1, gwl.data(), out, out, in, n});
    gbl.noalias() = delta.rowwise().sum();
    if (l > 0) {
      // delta_{l-1} = W_l^T delta_l; the kernel reads A by columns, so W_l^T is copied first.
      Eigen::Map<Eigen::MatrixXf> wt(ws.transposed_.data(), in, out);
      wt.noalias() = net.weight(l).transpose();
      auto below = ws.delta_[l - 1].leftCols(n);
      kernels.gemm({wt.data(), in, delta.data(), 1, out, below.data(), in, in, n, out});
      relu_mask(ws.act_[l].data(), below.data(), below.size());  // leftCols: contiguous
    }
  }
}

void backward(const Mlp& net, Workspace& ws, int n, Eigen::VectorXf& grad) {
  backward_layers(net, ws, net.num_layers() - 1, n, grad);
}

double td_loss(Loss loss, Workspace& ws, const Eigen::VectorXf& targets, int n,
               const float* weights) {
  const float inv_n = 1.0f / static_cast<float>(n);
  const Eigen::VectorXf& q = ws.selected();
  Eigen::VectorXf& dq = ws.selected_grad();
  double total = 0.0;
  for (int j = 0; j < n; ++j) {
    const float d = q[j] - targets[j];
    // A weight of 1 multiplies exactly, so unweighted calls keep their bits.
    const float w = weights != nullptr ? weights[j] : 1.0f;
    double l = 0.0;
    if (loss == Loss::kMse) {
      l = static_cast<double>(d) * d;
      dq[j] = 2.0f * d * inv_n * w;
    } else {
      const float ad = std::fabs(d);
      l = ad <= 1.0f ? 0.5 * static_cast<double>(d) * d : ad - 0.5;
      dq[j] = (ad <= 1.0f ? d : std::copysign(1.0f, d)) * inv_n * w;
    }
    total += static_cast<double>(w) * l;
  }
  return total / n;
}

int masked_argmax(const float* q, std::span<const std::uint8_t> mask) {
  int best = -1;
  float best_q = 0.0f;
  const int count = static_cast<int>(mask.size());
  for (int a = 0; a < count; ++a) {
    if (mask[a] != 0 && (best < 0 || q[a] > best_q)) {
      best = a;
      best_q = q[a];
    }
  }
  return best;
}

}  // namespace uavnav::rl
