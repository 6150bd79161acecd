// What TD3, SAC and LSTM-TD3 share (SB3's OffPolicyAlgorithm): the paper's loop settings, the
// replay, the random streams of exploration and sampling, and the checkpointing of all three.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <cstdint>
#include <string>
#include <vector>

#include "pomdp_rl/agents/agent.h"
#include "pomdp_rl/learning/flat_adam.h"
#include "pomdp_rl/learning/networks.h"

namespace pomdp_rl {
namespace agents {

struct OffPolicyConfig {
  long start_steps = 10000;        // uniformly random actions for the first start_steps steps
  long update_after = 1000;        // no updates before this many steps
  int update_every = 50;           // every update_every steps, as many gradient steps
  int batch_size = 64;
  std::size_t replay_size = 1000000;
  double gamma = 0.99;
  int n = 1;                       // n-step targets: MTD3(n) / MSAC(n) when n > 1
  double polyak = 0.995;           // target <- polyak * target + (1 - polyak) * online
  std::vector<int> hidden = {256, 256};
  // Throws std::invalid_argument naming the first bad field (the parser and the agents alike).
  void validate() const;
};

class OffPolicyAgent : public Agent {
 public:
  void observe(const Experience& experience) override { replay_.add(experience); }
  long random_steps() const override { return loop_.start_steps; }
  bool update_due(long steps) const override {
    return steps >= loop_.update_after && steps % loop_.update_every == 0;
  }
  void save(const std::string& directory, const std::string& previous) const override;
  void load(const std::string& directory) override;
  const ReplayBuffer& replay() const { return replay_; }

 protected:
  // Validates the loop settings (std::invalid_argument naming the field); seeds the streams
  // "<role>/explore", "<role>/replay" and the torch generator "<role>/update_noise".
  OffPolicyAgent(const AgentShape& shape, const OffPolicyConfig& loop, std::uint64_t seed);

  // The networks and optimisers to checkpoint, each with its file name (without ".pt").
  virtual std::vector<std::pair<std::string, torch::nn::Module*>> checkpointed_networks() const = 0;
  virtual std::vector<std::pair<std::string, FlatAdam*>> checkpointed_optimizers() const = 0;
  // Anything else an agent keeps (SAC's alpha); nothing by default.
  virtual void save_extra(const std::string& /*directory*/) const {}
  virtual void load_extra(const std::string& /*directory*/) {}

  // The twin critics' loss mean((Q1 - y)^2) + mean((Q2 - y)^2) over a batch, in one pass: its
  // value and the mean of Q1 (in double, for the metrics), and its gradients 2 (Qj - y) / B, as
  // libtorch's ops would round them. Each argument is (B), float.
  struct CriticLoss {
    double value = 0, q1_mean = 0;
    torch::Tensor grad1, grad2;
  };
  static CriticLoss critic_loss(const torch::Tensor& q1, const torch::Tensor& q2, const torch::Tensor& y);

  // Clips each entry to the action bounds.
  std::vector<double> clip_to_bounds(std::vector<double> action) const;
  // The action tensor (1 x act_dim) as a vector.
  static std::vector<double> to_vector(const torch::Tensor& action);

  AgentShape shape_;
  OffPolicyConfig loop_;
  ActionScale scale_;
  torch::Tensor low_, high_;       // (act_dim) bounds as tensors
  ReplayBuffer replay_;
  RandomStream explore_stream_;    // exploration noise of act()
  RandomStream replay_stream_;     // replay sampling
  at::Generator update_noise_;     // noise inside updates (target smoothing, SAC samples)
  long gradient_steps_ = 0;
};

}  // namespace agents
}  // namespace pomdp_rl
