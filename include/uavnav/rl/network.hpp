// A small dense Q-network on Eigen (float32): fully connected layers, ReLU on the hidden
// layers, a linear output with one Q-value per joint action (Sec. VI: 2 x 100 hidden units).
// Batches are matrix columns; the matrix products run on detail::gemm (simd_kernels.hpp), so
// a state's Q-values are the same bits alone or in a batch, on any x86-64 CPU. All buffers
// are allocated once; forward and backward do not allocate. The TD loss of eq. (27) touches only
// the chosen action's output, so the output layer's forward (training) and backward are computed
// for that row alone.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace uavnav::rl {

enum class Init { kHe, kXavier };  // uniform He (ReLU) or Xavier/Glorot, biases 0
enum class Loss { kMse, kHuber };  // squared TD error (eq. 27), or Huber with delta 1

Init parse_init(const std::string& name);  // "he" | "xavier"; throws ConfigError
Loss parse_loss(const std::string& name);  // "mse" | "huber"; throws ConfigError

// Parameters of the network in one flat vector, layer by layer: W_l (column-major,
// out_l x in_l), then b_l. Optimisers, the target sync and model files see one array.
class Mlp {
 public:
  // layer_sizes = {inputs, hidden..., outputs}; at least {in, out}.
  explicit Mlp(std::vector<int> layer_sizes);

  const std::vector<int>& layer_sizes() const { return sizes_; }
  int input_size() const { return sizes_.front(); }
  int output_size() const { return sizes_.back(); }
  int num_layers() const { return static_cast<int>(sizes_.size()) - 1; }  // weight layers
  Eigen::Index num_params() const { return params_.size(); }

  Eigen::VectorXf& params() { return params_; }
  const Eigen::VectorXf& params() const { return params_; }

  // W_l and b_l as views into the flat parameters (or a gradient of the same layout).
  Eigen::Map<const Eigen::MatrixXf> weight(int l) const;
  Eigen::Map<const Eigen::VectorXf> bias(int l) const;
  Eigen::Index weight_offset(int l) const { return offsets_[l]; }
  Eigen::Index bias_offset(int l) const {
    return offsets_[l] + static_cast<Eigen::Index>(sizes_[l]) * sizes_[l + 1];
  }

  // Uniform He (+-sqrt(6/fan_in)) or Xavier (+-sqrt(6/(fan_in+fan_out))) weights from
  // `seed` (callers pass derive_seed(seed, Stream::kNetworkInit)); biases 0.
  void initialise(std::uint64_t seed, Init init);

 private:
  std::vector<int> sizes_;
  std::vector<Eigen::Index> offsets_;
  Eigen::VectorXf params_;
};

// Buffers of batched passes of at most max_batch columns through one network shape.
class Workspace {
 public:
  Workspace(const Mlp& net, int max_batch);
  int max_batch() const { return max_batch_; }

  // Inputs: fill the first n columns before a forward pass.
  Eigen::MatrixXf& input() { return act_.front(); }
  // Q-values (outputs x max_batch) after forward().
  const Eigen::MatrixXf& output() const { return act_.back(); }
  // Q(s_j, a_j) after forward_selected().
  const Eigen::VectorXf& selected() const { return selected_; }
  // dL/dQ(s_j, a_j), read by backward_selected() (written by td_loss()).
  Eigen::VectorXf& selected_grad() { return selected_grad_; }
  // dL/d outputs (outputs x max_batch), read by backward().
  Eigen::MatrixXf& output_grad() { return output_grad_; }

 private:
  friend class Mlp;
  friend void forward(const Mlp&, Workspace&, int);
  friend void forward_selected(const Mlp&, Workspace&, int, std::span<const int>);
  friend void backward_selected(const Mlp&, Workspace&, int, std::span<const int>,
                                Eigen::VectorXf&);
  friend void backward(const Mlp&, Workspace&, int, Eigen::VectorXf&);
  friend void backward_layers(const Mlp&, Workspace&, int, int, Eigen::VectorXf&);
  int max_batch_;
  std::vector<Eigen::MatrixXf> act_;    // act_[0] input, act_[l] output of layer l
  std::vector<Eigen::MatrixXf> delta_;  // dL/dz of hidden layer l (sizes_[l+1] x max_batch)
  Eigen::VectorXf transposed_;          // W_l^T for backward_selected (largest l >= 1)
  Eigen::VectorXf selected_;
  Eigen::VectorXf selected_grad_;
  Eigen::MatrixXf output_grad_;
};

// Full forward pass of the first n input columns: ws.output().leftCols(n).
void forward(const Mlp& net, Workspace& ws, int n);

// Hidden layers for n columns, then only Q(s_j, actions[j]) of the output layer:
// ws.selected().head(n). Keeps the activations for backward_selected().
void forward_selected(const Mlp& net, Workspace& ws, int n, std::span<const int> actions);

// Gradient of L = sum_j g_j Q(s_j, actions[j]) with g = ws.selected_grad() (the chain rule
// through the TD loss), after forward_selected() on the same columns. Overwrites `grad`
// (size net.num_params(), the layout of Mlp::params()).
void backward_selected(const Mlp& net, Workspace& ws, int n, std::span<const int> actions,
                       Eigen::VectorXf& grad);

// Gradient of L with dL/d outputs = ws.output_grad() (first n columns), after forward() on
// the same columns (for heads whose loss touches several outputs: dueling, branching).
// Overwrites `grad`.
void backward(const Mlp& net, Workspace& ws, int n, Eigen::VectorXf& grad);

// TD loss of eq. (27) over n samples: mean over j of l(q_j - y_j), l(d) = d^2 (MSE) or
// Huber(d) = d^2/2 for |d| <= 1, |d| - 1/2 otherwise. Writes dL/dq_j into
// ws.selected_grad() and returns the loss. q = ws.selected(). With `weights`, sample j's
// loss and gradient are multiplied by weights[j] (importance weights of prioritized replay).
double td_loss(Loss loss, Workspace& ws, const Eigen::VectorXf& targets, int n,
               const float* weights = nullptr);

// Masked argmax: the index of the largest q[a] with mask[a] != 0 (ties: lowest index);
// -1 when no action is valid.
int masked_argmax(const float* q, std::span<const std::uint8_t> mask);

}  // namespace uavnav::rl
