// PPO-clip (Schulman et al. 2017) as the paper runs it (Spinning Up): full-batch epochs of
// steps_per_epoch steps, GAE(lambda) advantages with normalisation, Monte-Carlo value targets,
// a state-independent log-std, target-KL early stopping of the policy iterations. The policy
// mean is squashed by tanh into the action bounds as the authors' code does
// (pi_output_activation=nn.Tanh); pi_output "linear" leaves it unbounded.
// PPO(R(n), R(n)) (the paper's Hypothesis 2): the n-step bootstrapped return replaces both the
// lambda-return of the advantage and the value target; n = 1 gives one-step returns.
// Paths cut by the epoch boundary or a truncation are bootstrapped from V of their last
// observation; only terminal transitions bootstrap nothing.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <memory>

#include "pomdp_rl/agents/agent.h"
#include "pomdp_rl/learning/networks.h"

namespace pomdp_rl {
namespace agents {

enum class PpoReturns { kGae, kNStep };

struct PpoConfig {
  int steps_per_epoch = 4000;
  int pi_iters = 80;
  int vf_iters = 80;
  double target_kl = 0.01;     // policy iterations stop once KL > 1.5 target_kl
  double pi_lr = 3e-4;
  double vf_lr = 1e-3;
  double clip = 0.2;
  double gamma = 0.99;
  double lam = 0.97;           // GAE lambda
  double log_std_init = -0.5;
  std::vector<int> hidden = {256, 256};  // tanh layers
  PpoReturns returns = PpoReturns::kGae;
  int n = 5;                   // the n of R(n), with PpoReturns::kNStep
  std::string pi_output = "tanh";  // the policy mean's output: "tanh" (into the bounds) or "linear"
  // Throws std::invalid_argument naming the first bad field (the parser and the agent alike).
  void validate() const;
};

// The advantages and value targets of one epoch (exposed for tests). Inputs per step t (T):
// rewards, V(o_t), V(o_{t+1}) of the stored next observation, terminated, and whether the
// path ends after t (terminated, truncated, or the last step of the epoch).
struct AdvantageInputs {
  std::vector<double> reward, value, next_value;
  std::vector<bool> terminated, path_end;
};
struct Advantages {
  std::vector<double> advantage;  // before normalisation
  std::vector<double> target;     // the value targets
};
Advantages gae_advantages(const AdvantageInputs& in, double gamma, double lam);
Advantages n_step_advantages(const AdvantageInputs& in, double gamma, int n);

class Ppo : public Agent {
 public:
  Ppo(const AgentShape& shape, const PpoConfig& config, std::uint64_t seed);

  // A Gaussian sample (the task clips it to the bounds); the mean when deterministic.
  std::vector<double> act(const std::vector<double>& observation, const EpisodeHistory& history,
                          bool deterministic) override;
  void observe(const Experience& experience) override;
  bool update_due(long steps) const override { return steps % config_.steps_per_epoch == 0 && !reward_.empty(); }
  Metrics update() override;
  std::vector<std::string> metric_names() const override {
    return {"loss_pi", "loss_v", "kl", "pi_iters", "entropy"};
  }
  // The deterministic actor (the policy mean) of a checkpoint, for a policy file (export).
  static ExportedActor exported_actor(const PpoConfig& config, const AgentShape& shape, const std::string& checkpoint);
  void save(const std::string& directory, const std::string& previous) const override;
  void load(const std::string& directory) override;

  // log pi(a | o) of the Gaussian policy, (B x obs), (B x act) -> (B).
  torch::Tensor log_prob(const torch::Tensor& observation, const torch::Tensor& action);
  // The Gaussian's mean, (B x obs) -> (B x act): tanh-squashed into the bounds or linear.
  torch::Tensor mean_action(const torch::Tensor& observation);

 private:
  AgentShape shape_;
  PpoConfig config_;
  Mlp mean_{nullptr};           // o -> mean action (before the output squashing)
  ActionScale scale_;           // maps tanh's [-1, 1] to the bounds
  bool tanh_mean_ = true;       // pi_output == "tanh"
  torch::Tensor log_std_;       // (act_dim) state-independent
  Mlp value_{nullptr};          // o -> V(o)
  std::unique_ptr<torch::optim::Adam> pi_optimizer_, vf_optimizer_;
  RandomStream explore_stream_;
  // The epoch so far, one entry per step.
  std::vector<float> observation_, action_, next_observation_;  // (T x obs), (T x act), (T x obs)
  std::vector<double> reward_;
  std::vector<bool> terminated_, path_end_;
};

}  // namespace agents
}  // namespace pomdp_rl
