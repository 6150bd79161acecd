#include "pomdp_rl/learning/networks.h"

#include <cblas.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pomdp_rl {
namespace learning {

MlpImpl::MlpImpl(int input, const std::vector<int>& hidden, int output, Activation activation)
    : activation_(activation) {
  int in = input;
  std::vector<int> sizes = hidden;
  sizes.push_back(output);
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    layers_.push_back(register_module("linear" + std::to_string(i), torch::nn::Linear(in, sizes[i])));
    in = sizes[i];
  }
}

torch::Tensor MlpImpl::forward(torch::Tensor x) {
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    x = layers_[i]->forward(x);
    if (i + 1 < layers_.size()) x = activation_ == Activation::kRelu ? torch::relu(x) : torch::tanh(x);
  }
  return x;
}

namespace {

// `buffer` as a (rows x cols) tensor like `like`, reallocated only when the batch size changes.
torch::Tensor& sized(torch::Tensor& buffer, long rows, long cols, const torch::Tensor& like) {
  if (!buffer.defined() || buffer.size(0) != rows || buffer.size(1) != cols)
    buffer = torch::empty({rows, cols}, like.options().requires_grad(false));
  return buffer;
}

// The gradient of a parameter, created when none is gathered yet (a module outside an optimiser).
torch::Tensor& gradient_of(torch::Tensor& parameter) {
  torch::Tensor& grad = parameter.mutable_grad();
  if (!grad.defined()) grad = torch::zeros_like(parameter);
  return grad;
}

// Writes dL/dW = dy^T x and dL/db = sum of dy over the batch, the products autograd computes for
// a Linear layer of input x.
void write_linear_gradients(torch::nn::Linear& layer, const torch::Tensor& grad_output, const torch::Tensor& input) {
  at::mm_out(gradient_of(layer->weight), grad_output.t(), input);
  at::sum_out(gradient_of(layer->bias), grad_output, {0});
}

void zero_gradients(torch::nn::Module& module) {
  for (auto& p : module.parameters())
    if (p.grad().defined()) p.mutable_grad().zero_();
}

// C (m x n) = op(A) op(B), + C when `accumulate`, on row-major buffers: the BLAS gemm that
// libtorch's mm and addmm call (in float, at the networks' shapes, with libtorch's bits:
// test_agents.cpp). Called directly, it skips the dispatch, checks and views libtorch wraps
// around each product, which at the paper's sizes cost as much as a tenth of a gradient step.
void multiply(bool transpose_a, const float* a, bool transpose_b, const float* b, long m, long n, long k, float* c,
              bool accumulate) {
  cblas_sgemm(CblasRowMajor, transpose_a ? CblasTrans : CblasNoTrans, transpose_b ? CblasTrans : CblasNoTrans, m, n,
              k, 1.0f, a, transpose_a ? m : k, b, transpose_b ? k : n, accumulate ? 1.0f : 0.0f, c, n);
}
void multiply(bool transpose_a, const double* a, bool transpose_b, const double* b, long m, long n, long k, double* c,
              bool accumulate) {
  cblas_dgemm(CblasRowMajor, transpose_a ? CblasTrans : CblasNoTrans, transpose_b ? CblasTrans : CblasNoTrans, m, n,
              k, 1.0, a, transpose_a ? m : k, b, transpose_b ? k : n, accumulate ? 1.0 : 0.0, c, n);
}

// A contiguous tensor's values (its constness does not reach its storage).
template <typename T>
T* data_of(const torch::Tensor& t) {
  if (!t.is_contiguous()) throw std::logic_error("networks: a pass was given a tensor that is not contiguous");
  return t.data_ptr<T>();
}

// out (B x outs) = activation(x W^T + b) for x (B x ins), as addmm_out and relu_ compute it: the
// bias in every row, then the product added to it. `activation` is applied unless null.
template <typename T>
void linear_forward(const torch::Tensor& x, torch::nn::LinearImpl& layer, torch::Tensor& out,
                    const Activation* activation) {
  const long batch = x.size(0), outs = layer.weight.size(0), ins = layer.weight.size(1);
  T* o = data_of<T>(out);
  const T* bias = data_of<T>(layer.bias);
  for (long r = 0; r < batch; ++r) std::copy(bias, bias + outs, o + r * outs);
  multiply(false, data_of<T>(x), true, data_of<T>(layer.weight), batch, outs, ins, o, /*accumulate=*/true);
  if (!activation) return;
  if (*activation == Activation::kRelu) {
    for (long j = 0; j < batch * outs; ++j) o[j] = o[j] <= 0 ? T(0) : o[j];  // as relu_: -0 to 0, NaN kept
  } else {
    out.tanh_();
  }
}

// Given dL/dy (B x outs) of a layer that read x: dL/dW = dy^T x and dL/db = the sum of dy over the
// batch, row by row, written into `grad_weight` and `grad_bias`.
template <typename T>
void linear_weight_gradients(const torch::Tensor& grad, const torch::Tensor& x, torch::Tensor& grad_weight,
                             torch::Tensor& grad_bias) {
  const long batch = grad.size(0), outs = grad.numel() / batch, ins = x.size(1);
  const T* g = data_of<T>(grad);
  multiply(true, g, false, data_of<T>(x), outs, ins, batch, data_of<T>(grad_weight), /*accumulate=*/false);
  T* db = data_of<T>(grad_bias);
  std::copy(g, g + outs, db);
  for (long r = 1; r < batch; ++r)
    for (long j = 0; j < outs; ++j) db[j] += g[r * outs + j];
}

// dL/dx (B x ins) = dy W, then through the activation whose output was x when `activation`.
template <typename T>
void linear_input_gradient(const torch::Tensor& grad, torch::nn::LinearImpl& layer, const torch::Tensor& x,
                           torch::Tensor& grad_input, const Activation* activation) {
  const long batch = grad.size(0), outs = layer.weight.size(0), ins = layer.weight.size(1);
  T* g = data_of<T>(grad_input);
  multiply(false, data_of<T>(grad), false, data_of<T>(layer.weight), batch, ins, outs, g, /*accumulate=*/false);
  if (!activation) return;
  if (*activation == Activation::kRelu) {
    const T* y = data_of<T>(x);
    for (long j = 0; j < batch * ins; ++j) g[j] = y[j] <= 0 ? T(0) : g[j];  // as threshold_backward
  } else {
    at::tanh_backward_out(grad_input, grad_input, x);
  }
}

}  // namespace

const torch::Tensor& MlpImpl::forward_pass(const torch::Tensor& x) {
  torch::NoGradGuard no_grad;
  const long batch = x.size(0);
  outputs_.resize(layers_.size());
  input_ = x.contiguous();
  const torch::Tensor* in = &input_;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    torch::Tensor& out = sized(outputs_[i], batch, layers_[i]->weight.size(0), x);
    const Activation* activation = i + 1 < layers_.size() ? &activation_ : nullptr;
    AT_DISPATCH_FLOATING_TYPES(x.scalar_type(), "Mlp::forward_pass",
                               [&] { linear_forward<scalar_t>(*in, *layers_[i], out, activation); });
    in = &out;
  }
  return outputs_.back();
}

torch::Tensor MlpImpl::backward_pass(const torch::Tensor& grad_output, bool weight_gradients, bool input_gradient) {
  torch::NoGradGuard no_grad;
  const long batch = grad_output.size(0);
  input_grads_.resize(layers_.size());
  torch::Tensor grad = grad_output.contiguous();
  for (std::size_t i = layers_.size(); i-- > 0;) {
    torch::nn::LinearImpl& layer = *layers_[i];
    const torch::Tensor& input = i == 0 ? input_ : outputs_[i - 1];
    if (weight_gradients)
      AT_DISPATCH_FLOATING_TYPES(grad.scalar_type(), "Mlp::backward_pass", [&] {
        linear_weight_gradients<scalar_t>(grad, input, gradient_of(layer.weight), gradient_of(layer.bias));
      });
    if (i == 0 && !input_gradient) return {};
    torch::Tensor& grad_input = sized(input_grads_[i], batch, layer.weight.size(1), grad_output);
    // Through the activation before this layer, from its output as autograd does.
    const Activation* activation = i > 0 ? &activation_ : nullptr;
    AT_DISPATCH_FLOATING_TYPES(grad.scalar_type(), "Mlp::backward_pass",
                               [&] { linear_input_gradient<scalar_t>(grad, layer, input, grad_input, activation); });
    grad = grad_input;
  }
  return grad;
}

ActionScale::ActionScale(const std::vector<double>& low, const std::vector<double>& high) {
  std::vector<float> c, h;
  for (std::size_t i = 0; i < low.size(); ++i) {
    c.push_back(static_cast<float>((high[i] + low[i]) / 2));
    h.push_back(static_cast<float>((high[i] - low[i]) / 2));
  }
  center = torch::tensor(c);
  half_range = torch::tensor(h);
}

MlpActor::MlpActor(int obs_dim, int act_dim, const std::vector<int>& hidden, ActionScale scale)
    : net_(register_module("net", Mlp(obs_dim, hidden, act_dim, Activation::kRelu))), scale_(scale) {}

torch::Tensor MlpActor::forward(const torch::Tensor& obs) {
  return scale_.to_bounds(torch::tanh(net_->forward(obs)));
}

const torch::Tensor& MlpActor::forward_pass(const torch::Tensor& obs) {
  torch::NoGradGuard no_grad;
  const torch::Tensor& pre = net_->forward_pass(obs);
  at::tanh_out(sized(unit_, pre.size(0), pre.size(1), pre), pre);
  at::mul_out(sized(action_, pre.size(0), pre.size(1), pre), unit_, scale_.half_range);
  return action_.add_(scale_.center);
}

void MlpActor::backward_pass(const torch::Tensor& grad_action) {
  torch::NoGradGuard no_grad;
  torch::Tensor& grad = sized(grad_unit_, grad_action.size(0), grad_action.size(1), grad_action);
  at::mul_out(grad, grad_action, scale_.half_range);
  at::tanh_backward_out(grad, grad, unit_);
  net_->backward_pass(grad, /*weight_gradients=*/true, /*input_gradient=*/false);
}

MlpCritic::MlpCritic(int obs_dim, int act_dim, const std::vector<int>& hidden)
    : net_(register_module("net", Mlp(obs_dim + act_dim, hidden, 1, Activation::kRelu))),
      obs_dim_(obs_dim),
      act_dim_(act_dim) {}

torch::Tensor MlpCritic::forward(const torch::Tensor& obs, const torch::Tensor& act) {
  return net_->forward(torch::cat({obs, act}, -1)).squeeze(-1);
}

torch::Tensor MlpCritic::forward_pass(const torch::Tensor& obs, const torch::Tensor& act) {
  torch::NoGradGuard no_grad;
  const long batch = obs.size(0);
  torch::Tensor& input = sized(input_, batch, obs_dim_ + act_dim_, obs);
  const torch::Tensor o = obs.contiguous(), a = act.contiguous();
  AT_DISPATCH_FLOATING_TYPES(obs.scalar_type(), "MlpCritic::forward_pass", [&] {
    // The concatenation, row by row (two narrowed copies would be four libtorch calls).
    const scalar_t *from_o = data_of<scalar_t>(o), *from_a = data_of<scalar_t>(a);
    scalar_t* to = data_of<scalar_t>(input);
    for (long r = 0; r < batch; ++r) {
      to = std::copy(from_o + r * obs_dim_, from_o + (r + 1) * obs_dim_, to);
      to = std::copy(from_a + r * act_dim_, from_a + (r + 1) * act_dim_, to);
    }
  });
  const torch::Tensor& q = net_->forward_pass(input);  // (B x 1)
  // Its values as (B), a view made again only when the buffer is.
  if (!q_.defined() || !q_.is_alias_of(q) || q_.size(0) != batch) q_ = q.view({batch});
  return q_;
}

torch::Tensor MlpCritic::backward_pass(const torch::Tensor& grad_q, bool weight_gradients, bool action_gradient) {
  // The MLP reads dL/dQ (B) as the (B x 1) it stands for.
  const torch::Tensor grad_input = net_->backward_pass(grad_q, weight_gradients, action_gradient);
  return action_gradient ? grad_input.narrow(1, obs_dim_, act_dim_) : torch::Tensor();
}

SquashedGaussianActorImpl::SquashedGaussianActorImpl(int obs_dim, int act_dim,
                                                     const std::vector<int>& hidden, ActionScale scale)
    : scale_(scale) {
  const int last = hidden.back();
  std::vector<int> inner(hidden.begin(), hidden.end() - 1);
  // The trunk ends with an activation: its last layer is a hidden layer of its own.
  trunk_ = register_module("trunk", Mlp(obs_dim, inner, last, Activation::kRelu));
  mean_ = register_module("mean", torch::nn::Linear(last, act_dim));
  log_std_ = register_module("log_std", torch::nn::Linear(last, act_dim));
}

SquashedSample SquashedGaussianActorImpl::forward(torch::Tensor obs, torch::Tensor eps, bool deterministic) {
  const torch::Tensor features = torch::relu(trunk_->forward(obs));
  const torch::Tensor mean = mean_->forward(features);
  const torch::Tensor log_std = torch::clamp(log_std_->forward(features), -20.0, 2.0);
  const torch::Tensor u = deterministic ? mean : mean + torch::exp(log_std) * eps;
  return {scale_.to_bounds(torch::tanh(u)), squashed_gaussian_log_prob(u, mean, log_std)};
}

SquashedSample SquashedGaussianActorImpl::forward_pass(const torch::Tensor& obs, const torch::Tensor& eps) {
  torch::NoGradGuard no_grad;
  features_ = torch::relu(trunk_->forward_pass(obs));
  const torch::Tensor mean = mean_->forward(features_);
  raw_log_std_ = log_std_->forward(features_);
  const torch::Tensor log_std = torch::clamp(raw_log_std_, -20.0, 2.0);
  std_ = torch::exp(log_std);
  eps_ = eps;
  const torch::Tensor u = mean + std_ * eps;
  unit_ = torch::tanh(u);
  return {scale_.to_bounds(unit_), squashed_gaussian_log_prob(u, mean, log_std)};
}

void SquashedGaussianActorImpl::backward_pass(const torch::Tensor& grad_action, const torch::Tensor& grad_log_prob) {
  torch::NoGradGuard no_grad;
  // With u = mean + std eps, z = (u - mean) / std is eps whatever mean and log_std are, so the
  // Gaussian term of log_prob depends on them only through -log_std, and the tanh correction
  // contributes d log_prob / du = 2 tanh(u).
  const torch::Tensor g = grad_log_prob.unsqueeze(-1);
  const torch::Tensor grad_u = at::tanh_backward(grad_action * scale_.half_range, unit_) + 2.0 * g * unit_;
  const torch::Tensor inside = (raw_log_std_ >= -20.0).logical_and_(raw_log_std_ <= 2.0);  // clamp's gradient
  const torch::Tensor grad_log_std = (grad_u * std_ * eps_ - g) * inside;
  write_linear_gradients(mean_, grad_u, features_);
  write_linear_gradients(log_std_, grad_log_std, features_);
  torch::Tensor grad_features = grad_u.mm(mean_->weight).addmm_(grad_log_std, log_std_->weight);
  at::threshold_backward_out(grad_features, grad_features, features_, 0);
  trunk_->backward_pass(grad_features, /*weight_gradients=*/true, /*input_gradient=*/false);
}

// The autograd defaults record a graph only where grad mode is on (not for targets).
torch::Tensor ActorNetwork::forward_pass(const PolicyInput& input) {
  output_ = forward(input);
  return output_.detach();
}

void ActorNetwork::backward_pass(const torch::Tensor& grad_action) {
  zero_gradients(*this);  // written, not added to, as the written-out passes do
  output_.backward(grad_action);
  output_ = torch::Tensor();
}

torch::Tensor CriticNetwork::forward_pass(const PolicyInput& input, const torch::Tensor& action) {
  action_ = action.detach().requires_grad_(at::GradMode::is_enabled());
  output_ = forward(input, action_);
  return output_.detach();
}

torch::Tensor CriticNetwork::backward_pass(const torch::Tensor& grad_q, bool weight_gradients, bool action_gradient) {
  torch::Tensor grad_action;
  if (weight_gradients) {
    zero_gradients(*this);
    output_.backward(grad_q);
    if (action_gradient) grad_action = action_.grad();
  } else if (action_gradient) {
    // Only the path to the action: no parameter gradients for a critic held fixed.
    grad_action = torch::autograd::grad({output_}, {action_}, {grad_q})[0];
  }
  output_ = torch::Tensor();
  action_ = torch::Tensor();
  return grad_action;
}

torch::Tensor squashed_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                         const torch::Tensor& log_std) {
  const double half_log_two_pi = 0.5 * std::log(2.0 * M_PI);
  const torch::Tensor z = (u - mean) * torch::exp(-log_std);
  const torch::Tensor gaussian = (-0.5 * z * z - log_std - half_log_two_pi).sum(-1);
  // log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), stable for large |u|.
  const torch::Tensor correction = (2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u))).sum(-1);
  return gaussian - correction;
}

namespace {

std::vector<float> values_of(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

}  // namespace

ExportedLayer exported_linear(const torch::nn::Module& module, const std::string& prefix,
                              std::optional<Activation> activation) {
  const auto parameters = module.named_parameters(true);
  const torch::Tensor* weight = parameters.find(prefix + ".weight");
  const torch::Tensor* bias = parameters.find(prefix + ".bias");
  if (!weight || !bias) throw std::logic_error("export: the actor has no layer " + prefix);
  ExportedLayer layer;
  layer.outputs = static_cast<int>(weight->size(0));
  layer.inputs = static_cast<int>(weight->size(1));
  layer.weight = values_of(*weight);
  layer.bias = values_of(*bias);
  layer.activation = activation;
  return layer;
}

void append_mlp_layers(ExportedActor& actor, const torch::nn::Module& module, const std::string& prefix,
                       std::size_t count, Activation hidden, std::optional<Activation> last) {
  for (std::size_t i = 0; i < count; ++i)
    actor.layers.push_back(
        exported_linear(module, prefix + "linear" + std::to_string(i), i + 1 < count ? hidden : last));
}

}  // namespace learning
}  // namespace pomdp_rl
