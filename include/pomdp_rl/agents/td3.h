// TD3 (Fujimoto et al. 2018) and its multi-step form MTD3(n): TD3 with n > 1, whose critic
// target is the paper's n-step bootstrap (see replay_buffer.h). LSTM-TD3 is TD3 with networks
// that read the episode's history (lstm_td3.h).
#pragma once

#include "pomdp_rl/base/layers.h"

#include <functional>
#include <memory>

#include "pomdp_rl/learning/flat_adam.h"
#include "pomdp_rl/agents/off_policy_agent.h"

namespace pomdp_rl {
namespace agents {

struct Td3Config {
  OffPolicyConfig loop;
  double pi_lr = 1e-3;
  double q_lr = 1e-3;
  double act_noise = 0.1;     // exploration noise sd, in units of the action half-range
  double target_noise = 0.2;  // target policy smoothing noise sd, same units
  double noise_clip = 0.5;    // ... clipped to +-noise_clip
  int policy_delay = 2;       // actor and targets updated every policy_delay critic updates
  int history = 0;            // H previous (observation, action) pairs the networks read (LSTM-TD3)
  int width = 128;            // LSTM-TD3: the width of every layer (the paper's 128)
  // Throws std::invalid_argument naming the first bad field (the parser and the agent alike).
  void validate() const;
};

// Builds the actor and critic networks (called for the online and the target copies).
struct Td3Networks {
  std::function<std::shared_ptr<ActorNetwork>()> make_actor;
  std::function<std::shared_ptr<CriticNetwork>()> make_critic;
};
// The MLP networks of TD3: config.loop.hidden ReLU layers, tanh on the actor output.
Td3Networks mlp_td3_networks(const AgentShape& shape, const Td3Config& config);

class Td3 : public OffPolicyAgent {
 public:
  Td3(const AgentShape& shape, const Td3Config& config, std::uint64_t seed);  // MLP networks
  Td3(const AgentShape& shape, const Td3Config& config, std::uint64_t seed, const Td3Networks& networks);

  std::vector<double> act(const std::vector<double>& observation, const EpisodeHistory& history,
                          bool deterministic) override;
  Metrics update() override;
  int history_length() const override { return config_.history; }
  // The deterministic actor of a checkpoint of the MLP networks, for a policy file (export).
  static ExportedActor exported_actor(const Td3Config& config, const AgentShape& shape, const std::string& checkpoint);
  std::vector<std::string> metric_names() const override { return {"loss_q", "loss_pi", "q_mean"}; }

  // The critic target y = R + gamma^{n'} (1 - d) min_j Q_targ_j(o_{t+n'}, a'), a' the smoothed
  // target action (exposed for tests).
  torch::Tensor critic_target(const NStepBatch& batch);

 private:
  std::vector<std::pair<std::string, torch::nn::Module*>> checkpointed_networks() const override;
  std::vector<std::pair<std::string, FlatAdam*>> checkpointed_optimizers() const override;

  Td3Config config_;
  std::shared_ptr<ActorNetwork> actor_, actor_target_;
  std::shared_ptr<CriticNetwork> q1_, q2_, q1_target_, q2_target_;
  std::unique_ptr<FlatAdam> pi_optimizer_, q_optimizer_;
  torch::Tensor actor_target_values_, critic_target_values_;  // the targets' parameters, gathered
};

}  // namespace agents
}  // namespace pomdp_rl
