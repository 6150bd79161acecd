// Neural network modules shared by the agents (libtorch). Shapes are noted as (batch x dim).
#pragma once

#include <torch/torch.h>

#include <vector>

#include "pomdp_rl/core/agent.h"

namespace pomdp_rl {
namespace core {

enum class Activation { kRelu, kTanh };

// A multilayer perceptron: Linear layers with `activation` between them, none after the last.
class MlpImpl : public torch::nn::Module {
 public:
  MlpImpl(int input, const std::vector<int>& hidden, int output, Activation activation);
  torch::Tensor forward(torch::Tensor x);  // (B x input) -> (B x output)

 private:
  std::vector<torch::nn::Linear> layers_;
  Activation activation_;
};
TORCH_MODULE(Mlp);

// Maps tanh outputs in [-1, 1] to the action bounds [low, high] and back.
struct ActionScale {
  torch::Tensor center;      // (act_dim) (high + low) / 2
  torch::Tensor half_range;  // (act_dim) (high - low) / 2
  ActionScale() = default;
  ActionScale(const std::vector<double>& low, const std::vector<double>& high);
  torch::Tensor to_bounds(const torch::Tensor& unit) const { return center + half_range * unit; }
};

// TD3's actor: mu(o) = scale(tanh(MLP(o))).
class DeterministicActorImpl : public torch::nn::Module {
 public:
  DeterministicActorImpl(int obs_dim, int act_dim, const std::vector<int>& hidden, ActionScale scale);
  torch::Tensor forward(torch::Tensor obs);  // (B x obs_dim) -> (B x act_dim), within bounds

 private:
  Mlp net_{nullptr};
  ActionScale scale_;
};
TORCH_MODULE(DeterministicActor);

// Q(o, a): an MLP on the concatenation.
class QCriticImpl : public torch::nn::Module {
 public:
  QCriticImpl(int obs_dim, int act_dim, const std::vector<int>& hidden);
  torch::Tensor forward(torch::Tensor obs, torch::Tensor act);  // -> (B)

 private:
  Mlp net_{nullptr};
};
TORCH_MODULE(QCritic);

// SAC's actor: u ~ N(mean(o), std(o)), a = scale(tanh(u)), log_std clamped to [-20, 2].
struct SquashedSample {
  torch::Tensor action;    // (B x act_dim) within bounds
  torch::Tensor log_prob;  // (B) log density of the tanh-squashed action (of tanh(u), in [-1,1]^d)
};

class SquashedGaussianActorImpl : public torch::nn::Module {
 public:
  SquashedGaussianActorImpl(int obs_dim, int act_dim, const std::vector<int>& hidden, ActionScale scale);
  // A reparameterised sample with noise `eps` ~ N(0, I) (B x act_dim); deterministic: tanh(mean).
  SquashedSample forward(torch::Tensor obs, torch::Tensor eps, bool deterministic = false);

 private:
  Mlp trunk_{nullptr};
  torch::nn::Linear mean_{nullptr}, log_std_{nullptr};
  ActionScale scale_;
};
TORCH_MODULE(SquashedGaussianActor);

// A deterministic policy mu(input) within the action bounds, and a critic Q(input, a): the
// interfaces TD3 learns through, so that LSTM-TD3 is TD3 with networks that read histories.
class ActorNetwork : public torch::nn::Module {
 public:
  virtual torch::Tensor forward(const PolicyInput& input) = 0;  // -> (B x act_dim)
};
class CriticNetwork : public torch::nn::Module {
 public:
  virtual torch::Tensor forward(const PolicyInput& input, const torch::Tensor& action) = 0;  // -> (B)
};

// The MLP versions, which ignore histories.
class MlpActor : public ActorNetwork {
 public:
  MlpActor(int obs_dim, int act_dim, const std::vector<int>& hidden, ActionScale scale)
      : actor_(register_module("actor", DeterministicActor(obs_dim, act_dim, hidden, scale))) {}
  torch::Tensor forward(const PolicyInput& input) override { return actor_->forward(input.observation); }

 private:
  DeterministicActor actor_;
};
class MlpCritic : public CriticNetwork {
 public:
  MlpCritic(int obs_dim, int act_dim, const std::vector<int>& hidden)
      : critic_(register_module("critic", QCritic(obs_dim, act_dim, hidden))) {}
  torch::Tensor forward(const PolicyInput& input, const torch::Tensor& action) override {
    return critic_->forward(input.observation, action);
  }

 private:
  QCritic critic_;
};

// log N(u; mean, std) - sum log(1 - tanh(u)^2), in a numerically stable form. (B x d) -> (B)
torch::Tensor squashed_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                         const torch::Tensor& log_std);

}  // namespace core
}  // namespace pomdp_rl
