// LSTM-TD3 (Meng et al. 2021): TD3 whose actor and critics also read a history of the H
// previous (observation, action) pairs of the current episode. Memory branch:
// Linear(obs + act -> W) + ReLU + one LSTM layer of W, read at the history's true length
// (an empty history gives zeros); current branch: 2 x W ReLU on the observation (the actor) or
// the observation and action (the critic); combined: W ReLU, then the output (tanh for the actor).
// W is the paper's 128 unless the `width` option says otherwise.
#pragma once

#include "pomdp_rl/base/layers.h"

#include "pomdp_rl/agents/td3.h"

namespace pomdp_rl {
namespace agents {

// The memory branch: (B x H x obs), (B x H x act), lengths (B) -> (B x width).
class HistoryEncoderImpl : public torch::nn::Module {
 public:
  HistoryEncoderImpl(int obs_dim, int act_dim, int width);
  torch::Tensor forward(const PolicyInput& input);

 private:
  torch::nn::Linear pre_{nullptr};
  torch::nn::LSTM lstm_{nullptr};
};
TORCH_MODULE(HistoryEncoder);

class LstmActor : public ActorNetwork {
 public:
  LstmActor(int obs_dim, int act_dim, int width, ActionScale scale);
  torch::Tensor forward(const PolicyInput& input) override;

 private:
  HistoryEncoder memory_{nullptr};
  Mlp current_{nullptr}, combined_{nullptr};
  ActionScale scale_;
};

class LstmCritic : public CriticNetwork {
 public:
  LstmCritic(int obs_dim, int act_dim, int width);
  torch::Tensor forward(const PolicyInput& input, const torch::Tensor& action) override;

 private:
  HistoryEncoder memory_{nullptr};
  Mlp current_{nullptr}, combined_{nullptr};
};

Td3Networks lstm_td3_networks(const AgentShape& shape, int width);

}  // namespace agents
}  // namespace pomdp_rl
