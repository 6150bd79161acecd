#include "pomdp_rl/learning/policy_input.h"

#include <algorithm>

namespace pomdp_rl {
namespace learning {

void EpisodeHistory::push(const std::vector<double>& observation, const std::vector<double>& action) {
  if (length_ == 0) return;
  pairs_.emplace_back(observation, action);
  if (static_cast<int>(pairs_.size()) > length_) pairs_.pop_front();
}

PolicyInput single_input(const std::vector<double>& observation, const EpisodeHistory& history,
                         int obs_dim, int act_dim) {
  PolicyInput input;
  input.observation = torch::empty({1, obs_dim});
  std::copy(observation.begin(), observation.end(), input.observation.data_ptr<float>());
  const int H = history.length();
  if (H > 0) {
    input.history_observation = torch::zeros({1, H, obs_dim});
    input.history_action = torch::zeros({1, H, act_dim});
    float* o = input.history_observation.data_ptr<float>();
    float* a = input.history_action.data_ptr<float>();
    int i = 0;
    for (const auto& pair : history.pairs()) {
      std::copy(pair.first.begin(), pair.first.end(), o + i * obs_dim);
      std::copy(pair.second.begin(), pair.second.end(), a + i * act_dim);
      ++i;
    }
    input.history_length = torch::full({1}, static_cast<std::int64_t>(history.pairs().size()), torch::kInt64);
  }
  return input;
}

}  // namespace learning
}  // namespace pomdp_rl
