// Accumulated reward (the paper's Hypothesis 3): learning may use r_avg(n) or r_sum(n), the mean
// or the sum of the last min(n, t) rewards of the current episode (t counts steps from 1), while
// evaluation reports the original reward. The window is cleared at every episode start, so no
// reward leaks across episodes. (The paper's formula sums k = 0..min(n, t), one term more than
// it divides by; we take the min(n, t) most recent rewards for both.)
#pragma once

#include "pomdp_rl/base/layers.h"

#include <string>
#include <vector>

#include "pomdp_rl/base/state_io.h"

namespace pomdp_rl {
namespace environment {

enum class RewardMode { kOriginal, kAverage, kSum };

struct RewardShaping {
  RewardMode mode = RewardMode::kOriginal;
  int n = 1;  // window length, >= 1
};

// The longest reward window: an episode's length (a window over more steps than an episode holds
// only zeros beyond it, and its ring would take memory for nothing).
constexpr int kMaxRewardWindow = 1000;

// The forms a reward is written in: "original", "avg:N", "sum:N" (N an integer >= 1).
const std::vector<std::string>& reward_forms();
// Parses one of reward_forms(); throws std::invalid_argument naming the field "reward".
RewardShaping parse_reward_shaping(const std::string& text);
std::string to_string(const RewardShaping& shaping);

class RewardAccumulator {
 public:
  explicit RewardAccumulator(const RewardShaping& shaping = {});
  void begin_episode();
  // Adds this step's original reward; returns the reward to learn from.
  double push(double reward);
  // The window of the episode in progress, for checkpoints.
  void save_episode(StateWriter& out) const;
  void load_episode(StateReader& in);

 private:
  RewardShaping shaping_;
  std::vector<double> window_;  // (n) the last n rewards, ring buffer
  int count_ = 0;               // rewards seen in this episode
  double sum_ = 0.0;            // sum of the rewards in the window
};

}  // namespace environment
}  // namespace pomdp_rl
