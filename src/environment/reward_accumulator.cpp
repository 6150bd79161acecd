#include "pomdp_rl/environment/reward_accumulator.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/text.h"

namespace pomdp_rl {
namespace environment {

const std::vector<std::string>& reward_forms() {
  static const std::vector<std::string> forms = {"original", "avg:N", "sum:N"};
  return forms;
}

RewardShaping parse_reward_shaping(const std::string& text) {
  const std::string allowed = " (allowed: " + joined(reward_forms()) + " with N an integer in [1, " +
                              std::to_string(kMaxRewardWindow) + "])";
  if (text == "original") return {};
  RewardShaping shaping;
  const std::string kind = text.substr(0, 3);
  if (kind == "avg") shaping.mode = RewardMode::kAverage;
  else if (kind == "sum") shaping.mode = RewardMode::kSum;
  else throw std::invalid_argument("reward: unknown reward '" + text + "'" + allowed);
  // Exactly "avg:N" or "sum:N": one grammar, the one the docs and --describe give.
  const auto window = strict_unsigned(text.size() > 4 && text[3] == ':' ? text.substr(4) : "");
  if (!window || *window < 1 || *window > static_cast<std::uint64_t>(kMaxRewardWindow))
    throw std::invalid_argument("reward: bad window in '" + text + "'" + allowed);
  const int n = static_cast<int>(*window);
  shaping.n = n;
  return shaping;
}

std::string to_string(const RewardShaping& shaping) {
  switch (shaping.mode) {
    case RewardMode::kAverage: return "avg:" + std::to_string(shaping.n);
    case RewardMode::kSum: return "sum:" + std::to_string(shaping.n);
    default: return "original";
  }
}

RewardAccumulator::RewardAccumulator(const RewardShaping& shaping)
    : shaping_(shaping), window_(std::max(1, shaping.n), 0.0) {
  if (shaping.n < 1) throw std::invalid_argument("reward: window n must be >= 1");
}

void RewardAccumulator::begin_episode() {
  std::fill(window_.begin(), window_.end(), 0.0);
  count_ = 0;
  sum_ = 0.0;
}

void RewardAccumulator::save_episode(StateWriter& out) const {
  out.put_vector(window_);
  out.put(count_);
  out.put(sum_);
}

void RewardAccumulator::load_episode(StateReader& in) {
  std::vector<double> window = in.get_vector<double>();
  if (window.size() != window_.size()) in.fail("of another reward window");
  window_ = std::move(window);
  count_ = in.get<int>();
  sum_ = in.get<double>();
}

double RewardAccumulator::push(double reward) {
  if (shaping_.mode == RewardMode::kOriginal) return reward;
  const int n = shaping_.n;
  double& slot = window_[count_ % n];
  sum_ += reward - slot;  // drops the reward that leaves the window (0 while it fills)
  slot = reward;
  ++count_;
  // Recompute exactly every n steps so that rounding cannot drift over a long episode.
  if (count_ % n == 0) {
    sum_ = 0.0;
    for (double r : window_) sum_ += r;
  }
  if (shaping_.mode == RewardMode::kSum) return sum_;
  return sum_ / std::min(count_, n);
}

}  // namespace environment
}  // namespace pomdp_rl
