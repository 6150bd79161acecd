// What a policy or critic reads: the observation and, for agents with memory, the episode's
// preceding (observation, action) pairs.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <torch/torch.h>

#include <deque>
#include <utility>
#include <vector>

namespace pomdp_rl {
namespace learning {

// The (observation, action) pairs of the ongoing episode, the newest last, at most `length`.
class EpisodeHistory {
 public:
  explicit EpisodeHistory(int length = 0) : length_(length) {}
  void clear() { pairs_.clear(); }
  void push(const std::vector<double>& observation, const std::vector<double>& action);
  int length() const { return length_; }
  const std::deque<std::pair<std::vector<double>, std::vector<double>>>& pairs() const { return pairs_; }

 private:
  int length_;
  std::deque<std::pair<std::vector<double>, std::vector<double>>> pairs_;
};

// What a policy or critic conditions on: the observation and, for agents with memory, the
// preceding (observation, action) pairs of its episode, oldest first, zero-padded at the end.
struct PolicyInput {
  torch::Tensor observation;          // (B x obs_dim)
  torch::Tensor history_observation;  // (B x H x obs_dim), undefined without memory
  torch::Tensor history_action;       // (B x H x act_dim)
  torch::Tensor history_length;       // (B) int64
};

// Builds the PolicyInput of one observation (and its history, when `history_length` > 0).
PolicyInput single_input(const std::vector<double>& observation, const EpisodeHistory& history,
                         int obs_dim, int act_dim);

}  // namespace learning
}  // namespace pomdp_rl
