#include "uavnav/rl/network.hpp"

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
  selected_ = Eigen::VectorXf::Zero(max_batch);
  selected_grad_ = Eigen::VectorXf::Zero(max_batch);
}

namespace {

// act_[l+1] = relu(W_l act_[l] + b_l) for the hidden layers 0..last-1.
void hidden_forward(const Mlp& net, std::vector<Eigen::MatrixXf>& act, int last, int n) {
  for (int l = 0; l < last; ++l) {
    auto out = act[l + 1].leftCols(n);
    out.noalias() = net.weight(l) * act[l].leftCols(n);
    const auto b = net.bias(l);
    out = (out.colwise() + b).cwiseMax(0.0f);
  }
}

// d[i] <- d[i] where a[i] > 0, else 0 (relu'), over `size` contiguous entries: a plain loop
// that the compiler vectorises, where Eigen's select() here stays scalar.
void relu_mask(const float* a, float* d, Eigen::Index size) {
  for (Eigen::Index i = 0; i < size; ++i) d[i] = a[i] > 0.0f ? d[i] : 0.0f;
}

}  // namespace

void forward(const Mlp& net, Workspace& ws, int n) {
  const int last = net.num_layers() - 1;
  if (n == 1) {
    // One state (acting, bootstrap values): the dispatched kernel, same bits as below.
    const detail::SimdLevel level = detail::best_simd_level();
    for (int l = 0; l <= last; ++l) {
      detail::dense_forward(level, net.weight(l).data(), net.bias(l).data(), ws.act_[l].data(),
                            ws.act_[l + 1].data(), net.layer_sizes()[l + 1], net.layer_sizes()[l],
                            l < last);
    }
    return;
  }
  hidden_forward(net, ws.act_, last, n);
  auto out = ws.act_[last + 1].leftCols(n);
  out.noalias() = net.weight(last) * ws.act_[last].leftCols(n);
  out.colwise() += net.bias(last);
}

void forward_selected(const Mlp& net, Workspace& ws, int n, std::span<const int> actions) {
  const int last = net.num_layers() - 1;
  hidden_forward(net, ws.act_, last, n);
  const auto w = net.weight(last);
  const auto b = net.bias(last);
  const auto& h = ws.act_[last];
  for (int j = 0; j < n; ++j) {
    const int a = actions[j];
    ws.selected_[j] = w.row(a).dot(h.col(j)) + b[a];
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
  // Row a_j of dW gets g_j h_j^T, j ascending. Walked one column of dW at a time, which
  // stays in L1 where a walk along the strided rows does not; the per-element sums are the
  // same, so are the bits.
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
  // Hidden layers, top down: dW_l = delta_l act_l^T, db_l = sum_j delta_l.
  for (int l = last - 1; l >= 0; --l) {
    const auto delta = ws.delta_[l].leftCols(n);
    Eigen::Map<Eigen::MatrixXf> gwl(grad.data() + net.weight_offset(l), sizes[l + 1], sizes[l]);
    Eigen::Map<Eigen::VectorXf> gbl(grad.data() + net.bias_offset(l), sizes[l + 1]);
    gwl.noalias() = delta * ws.act_[l].leftCols(n).transpose();
    gbl.noalias() = delta.rowwise().sum();
    if (l > 0) {
      auto below = ws.delta_[l - 1].leftCols(n);
      below.noalias() = net.weight(l).transpose() * delta;
      relu_mask(ws.act_[l].data(), below.data(), below.size());  // leftCols: contiguous
    }
  }
}

double td_loss(Loss loss, Workspace& ws, const Eigen::VectorXf& targets, int n) {
  const float inv_n = 1.0f / static_cast<float>(n);
  const Eigen::VectorXf& q = ws.selected();
  Eigen::VectorXf& dq = ws.selected_grad();
  double total = 0.0;
  for (int j = 0; j < n; ++j) {
    const float d = q[j] - targets[j];
    if (loss == Loss::kMse) {
      total += static_cast<double>(d) * d;
      dq[j] = 2.0f * d * inv_n;
    } else {
      const float ad = std::fabs(d);
      total += ad <= 1.0f ? 0.5 * static_cast<double>(d) * d : ad - 0.5;
      dq[j] = (ad <= 1.0f ? d : std::copysign(1.0f, d)) * inv_n;
    }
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
