// Neural network modules shared by the agents (libtorch). Shapes are noted as (batch x dim).
#pragma once

#include "pomdp_rl/base/layers.h"

#include <torch/torch.h>

#include <optional>
#include <string>
#include <vector>

#include "pomdp_rl/learning/policy_input.h"

namespace pomdp_rl {
namespace learning {

enum class Activation { kRelu, kTanh };

// The update of TD3 and SAC runs its networks through forward_pass and backward_pass, which the
// MLPs write out as BLAS products and loops on buffers kept between calls instead of recording
// an autograd graph: at the paper's sizes autograd's bookkeeping and allocations, and libtorch's
// dispatch of each small op, cost almost as much as the matrix products themselves. The
// written-out passes compute what autograd computes, product for product, to float rounding
// (test_agents.cpp checks them against autograd). A backward_pass writes the parameters'
// gradients; it does not add to them.

// A multilayer perceptron: Linear layers with `activation` between them, none after the last.
class MlpImpl : public torch::nn::Module {
 public:
  MlpImpl(int input, const std::vector<int>& hidden, int output, Activation activation);
  torch::Tensor forward(torch::Tensor x);  // (B x input) -> (B x output)

  // forward's values, the activations kept for backward_pass; `x` must stay unchanged until then.
  // The result is a buffer of this module, overwritten by the next forward_pass.
  const torch::Tensor& forward_pass(const torch::Tensor& x);
  // Given dL/d(output) of the last forward_pass (B x output; (B) when output is 1): the weight
  // and bias gradients written into the layers' .grad() when `weight_gradients`, and dL/d(input)
  // returned when `input_gradient` (undefined otherwise; a buffer of this module).
  torch::Tensor backward_pass(const torch::Tensor& grad_output, bool weight_gradients, bool input_gradient);

 private:
  std::vector<torch::nn::Linear> layers_;
  Activation activation_;
  torch::Tensor input_;                      // the last forward_pass's input
  std::vector<torch::Tensor> outputs_;       // (B x size of layer i), after the activation
  std::vector<torch::Tensor> input_grads_;   // (B x input size of layer i)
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

  // forward's sample, its intermediate values kept for backward_pass.
  SquashedSample forward_pass(const torch::Tensor& obs, const torch::Tensor& eps);
  // Given dL/d(action) (B x act_dim) and dL/d(log_prob) (B): writes the weights' gradients.
  void backward_pass(const torch::Tensor& grad_action, const torch::Tensor& grad_log_prob);

 private:
  Mlp trunk_{nullptr};
  torch::nn::Linear mean_{nullptr}, log_std_{nullptr};
  ActionScale scale_;
  // The last forward_pass: features (B x last hidden), the raw log_std before its clamp, the
  // standard deviation, the noise and tanh(u) (B x act_dim).
  torch::Tensor features_, raw_log_std_, std_, eps_, unit_;
};
TORCH_MODULE(SquashedGaussianActor);

// A deterministic policy mu(input) within the action bounds, and a critic Q(input, a): the
// interfaces TD3 learns through, so that LSTM-TD3 is TD3 with networks that read histories.
// forward_pass and backward_pass are an update's passes; by default through autograd (LSTM-TD3's
// networks), written out by the MLPs.
class ActorNetwork : public torch::nn::Module {
 public:
  virtual torch::Tensor forward(const PolicyInput& input) = 0;  // -> (B x act_dim)
  virtual torch::Tensor forward_pass(const PolicyInput& input);
  // Given dL/d(action) of the last forward_pass: writes the parameters' gradients.
  virtual void backward_pass(const torch::Tensor& grad_action);

 private:
  torch::Tensor output_;  // the autograd graph of the last forward_pass
};
class CriticNetwork : public torch::nn::Module {
 public:
  virtual torch::Tensor forward(const PolicyInput& input, const torch::Tensor& action) = 0;  // -> (B)
  virtual torch::Tensor forward_pass(const PolicyInput& input, const torch::Tensor& action);
  // Given dL/dQ (B) of the last forward_pass: the parameters' gradients written when
  // `weight_gradients`, dL/d(action) returned when `action_gradient`.
  virtual torch::Tensor backward_pass(const torch::Tensor& grad_q, bool weight_gradients, bool action_gradient);

 private:
  torch::Tensor action_, output_;  // the autograd graph of the last forward_pass, from its action
};

// TD3's actor, an MLP of the observation that ignores histories: mu(o) = scale(tanh(MLP(o))).
class MlpActor : public ActorNetwork {
 public:
  MlpActor(int obs_dim, int act_dim, const std::vector<int>& hidden, ActionScale scale);
  torch::Tensor forward(const torch::Tensor& obs);  // (B x obs_dim) -> (B x act_dim), within bounds
  torch::Tensor forward(const PolicyInput& input) override { return forward(input.observation); }
  const torch::Tensor& forward_pass(const torch::Tensor& obs);  // a buffer, as Mlp's
  torch::Tensor forward_pass(const PolicyInput& input) override { return forward_pass(input.observation); }
  void backward_pass(const torch::Tensor& grad_action) override;  // writes the weights' gradients

 private:
  Mlp net_{nullptr};
  ActionScale scale_;
  torch::Tensor unit_, action_, grad_unit_;  // (B x act_dim): tanh output, action, dL/d(unit)
};

// Q(o, a) of TD3 and SAC: an MLP on the concatenation, ignoring histories.
class MlpCritic : public CriticNetwork {
 public:
  MlpCritic(int obs_dim, int act_dim, const std::vector<int>& hidden);
  torch::Tensor forward(const torch::Tensor& obs, const torch::Tensor& act);  // -> (B)
  torch::Tensor forward(const PolicyInput& input, const torch::Tensor& action) override {
    return forward(input.observation, action);
  }
  torch::Tensor forward_pass(const torch::Tensor& obs, const torch::Tensor& act);  // -> (B)
  torch::Tensor forward_pass(const PolicyInput& input, const torch::Tensor& action) override {
    return forward_pass(input.observation, action);
  }
  // Given dL/dQ (B): the weights' gradients when `weight_gradients`, dL/d(act) returned
  // (B x act_dim) when `action_gradient`.
  torch::Tensor backward_pass(const torch::Tensor& grad_q, bool weight_gradients, bool action_gradient) override;

 private:
  Mlp net_{nullptr};
  int obs_dim_, act_dim_;
  torch::Tensor input_;  // (B x (obs_dim + act_dim)) the concatenation
  torch::Tensor q_;      // (B) a view of the MLP's output buffer
};

// log N(u; mean, std) - sum log(1 - tanh(u)^2), in a numerically stable form. (B x d) -> (B)
torch::Tensor squashed_gaussian_log_prob(const torch::Tensor& u, const torch::Tensor& mean,
                                         const torch::Tensor& log_std);

// A deterministic actor as plain values, what a deployable policy file holds (export): its
// Linear layers in order, each with the activation that follows it, and whether tanh maps the
// last output into the action bounds. Each agent says how its checkpoint gives one.
struct ExportedLayer {
  int inputs = 0, outputs = 0;
  std::vector<float> weight;             // (outputs x inputs), row-major
  std::vector<float> bias;               // (outputs)
  std::optional<Activation> activation;  // none: linear
};
struct ExportedActor {
  std::vector<ExportedLayer> layers;
  bool tanh_output = true;
};
// The Linear layer registered as `prefix`.weight and `prefix`.bias in `module`; throws
// std::logic_error when it has none.
ExportedLayer exported_linear(const torch::nn::Module& module, const std::string& prefix,
                              std::optional<Activation> activation);
// The `count` layers of an Mlp registered in `module` as `prefix`linear0, linear1, ...: `hidden`
// after each but the last, `last` after the last.
void append_mlp_layers(ExportedActor& actor, const torch::nn::Module& module, const std::string& prefix,
                       std::size_t count, Activation hidden, std::optional<Activation> last);

}  // namespace learning
}  // namespace pomdp_rl
