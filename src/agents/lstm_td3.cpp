#include "pomdp_rl/agents/lstm_td3.h"

#include "pomdp_rl/learning/lstm_sequence.h"

namespace pomdp_rl {
namespace agents {

HistoryEncoderImpl::HistoryEncoderImpl(int obs_dim, int act_dim, int width)
    : pre_(register_module("pre", torch::nn::Linear(obs_dim + act_dim, width))),
      lstm_(register_module("lstm", torch::nn::LSTM(torch::nn::LSTMOptions(width, width).batch_first(true)))) {}

torch::Tensor HistoryEncoderImpl::forward(const PolicyInput& input) {
  const torch::Tensor x = torch::relu(pre_->forward(torch::cat({input.history_observation, input.history_action}, -1)));
  // Histories are stored oldest first and zero-padded at the end: the output after the last real
  // step, so padding never enters it, and zeros for an empty history.
  return lstm_last_output(x, input.history_length, lstm_);
}

LstmActor::LstmActor(int obs_dim, int act_dim, int width, ActionScale scale)
    : memory_(register_module("memory", HistoryEncoder(obs_dim, act_dim, width))),
      current_(register_module("current", Mlp(obs_dim, std::vector<int>{width}, width, Activation::kRelu))),
      combined_(register_module("combined", Mlp(2 * width, std::vector<int>{width}, act_dim, Activation::kRelu))),
      scale_(scale) {}

torch::Tensor LstmActor::forward(const PolicyInput& input) {
  const torch::Tensor features = torch::cat({memory_->forward(input), torch::relu(current_->forward(input.observation))}, -1);
  return scale_.to_bounds(torch::tanh(combined_->forward(features)));
}

LstmCritic::LstmCritic(int obs_dim, int act_dim, int width)
    : memory_(register_module("memory", HistoryEncoder(obs_dim, act_dim, width))),
      current_(register_module("current", Mlp(obs_dim + act_dim, std::vector<int>{width}, width, Activation::kRelu))),
      combined_(register_module("combined", Mlp(2 * width, std::vector<int>{width}, 1, Activation::kRelu))) {}

torch::Tensor LstmCritic::forward(const PolicyInput& input, const torch::Tensor& action) {
  const torch::Tensor current = torch::relu(current_->forward(torch::cat({input.observation, action}, -1)));
  return combined_->forward(torch::cat({memory_->forward(input), current}, -1)).squeeze(-1);
}

Td3Networks lstm_td3_networks(const AgentShape& shape, int width) {
  const ActionScale scale(shape.action_low, shape.action_high);
  return {[=] { return std::make_shared<LstmActor>(shape.obs_dim, shape.act_dim, width, scale); },
          [=] { return std::make_shared<LstmCritic>(shape.obs_dim, shape.act_dim, width); }};
}

}  // namespace agents
}  // namespace pomdp_rl
