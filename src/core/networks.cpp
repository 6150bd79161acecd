#include "pomdp_rl/core/networks.h"

#include <cmath>

namespace pomdp_rl {
namespace core {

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

ActionScale::ActionScale(const std::vector<double>& low, const std::vector<double>& high) {
  std::vector<float> c, h;
  for (std::size_t i = 0; i < low.size(); ++i) {
    c.push_back(static_cast<float>((high[i] + low[i]) / 2));
    h.push_back(static_cast<float>((high[i] - low[i]) / 2));
  }
  center = torch::tensor(c);
  half_range = torch::tensor(h);
}

DeterministicActorImpl::DeterministicActorImpl(int obs_dim, int act_dim, const std::vector<int>& hidden,
                                               ActionScale scale)
    : net_(register_module("net", Mlp(obs_dim, hidden, act_dim, Activation::kRelu))), scale_(scale) {}

torch::Tensor DeterministicActorImpl::forward(torch::Tensor obs) {
  return scale_.to_bounds(torch::tanh(net_->forward(obs)));
}

QCriticImpl::QCriticImpl(int obs_dim, int act_dim, const std::vector<int>& hidden)
    : net_(register_module("net", Mlp(obs_dim + act_dim, hidden, 1, Activation::kRelu))) {}

torch::Tensor QCriticImpl::forward(torch::Tensor obs, torch::Tensor act) {
  return net_->forward(torch::cat({obs, act}, -1)).squeeze(-1);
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

torch::Tensor squashed_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                         const torch::Tensor& log_std) {
  const double half_log_two_pi = 0.5 * std::log(2.0 * M_PI);
  const torch::Tensor z = (u - mean) * torch::exp(-log_std);
  const torch::Tensor gaussian = (-0.5 * z * z - log_std - half_log_two_pi).sum(-1);
  // log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), stable for large |u|.
  const torch::Tensor correction = (2.0 * (std::log(2.0) - u - torch::softplus(-2.0 * u))).sum(-1);
  return gaussian - correction;
}

}  // namespace core
}  // namespace pomdp_rl
