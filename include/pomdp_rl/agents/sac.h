// SAC (Haarnoja et al. 2018) and its multi-step form MSAC(n): SAC with n > 1, whose critic
// target is the paper's n-step bootstrap with the entropy term at o_{t+n'}:
//   y = R + gamma^{n'} (1 - d) [min_j Q_targ_j(o_{t+n'}, a') - alpha log pi(a' | o_{t+n'})],
// a' drawn from the current policy. Fixed alpha as in the paper; automatic alpha as an option.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <memory>

#include "pomdp_rl/learning/flat_adam.h"
#include "pomdp_rl/agents/off_policy_agent.h"

namespace pomdp_rl {
namespace agents {

struct SacConfig {
  OffPolicyConfig loop;
  double lr = 1e-3;             // actor, critics (and alpha when automatic)
  double alpha = 0.2;           // entropy coefficient (the initial one when automatic)
  bool automatic_alpha = false; // tune alpha towards the target entropy -act_dim
  // Throws std::invalid_argument naming the first bad field (the parser and the agent alike).
  void validate() const;
};

class Sac : public OffPolicyAgent {
 public:
  Sac(const AgentShape& shape, const SacConfig& config, std::uint64_t seed);

  std::vector<double> act(const std::vector<double>& observation, const EpisodeHistory& history,
                          bool deterministic) override;
  Metrics update() override;
  double alpha() const;
  // The deterministic actor (tanh of the mean) of a checkpoint, for a policy file (export).
  static ExportedActor exported_actor(const SacConfig& config, const AgentShape& shape, const std::string& checkpoint);
  std::vector<std::string> metric_names() const override { return {"loss_q", "loss_pi", "entropy", "alpha"}; }

  // The critic target y of the formula above (exposed for tests).
  torch::Tensor critic_target(const NStepBatch& batch);

 private:
  std::vector<std::pair<std::string, torch::nn::Module*>> checkpointed_networks() const override;
  std::vector<std::pair<std::string, FlatAdam*>> checkpointed_optimizers() const override;
  void save_extra(const std::string& directory) const override;
  void load_extra(const std::string& directory) override;

  SacConfig config_;
  SquashedGaussianActor actor_{nullptr};
  std::shared_ptr<MlpCritic> q1_, q2_, q1_target_, q2_target_;
  torch::Tensor log_alpha_;  // (1)
  std::unique_ptr<FlatAdam> pi_optimizer_, q_optimizer_;
  torch::Tensor critic_target_values_;  // the target critics' parameters, gathered
  std::unique_ptr<torch::optim::Adam> alpha_optimizer_;
};

}  // namespace agents
}  // namespace pomdp_rl
