#include "pomdp_rl/core/environment.h"

#include <sstream>
#include <stdexcept>

namespace pomdp_rl {
namespace core {

Environment::Environment(const EnvironmentConfig& config)
    : task_(make_task(config.task)),
      chain_(parse_variant(config.variant), task_->spec().observation_layout, config.seed,
             config.role),
      accumulator_(parse_reward_shaping(config.reward)),
      reset_stream_(RandomStream::derived(config.seed, config.role + "/task/reset")) {}

const std::vector<double>& Environment::reset() {
  const std::vector<double>& first = task_->reset(reset_stream_);
  chain_.begin_episode();
  accumulator_.begin_episode();
  last_.true_observation = first;
  last_.observation = chain_.apply(first);
  last_.reward = last_.original_reward = 0.0;
  last_.reward_terms.assign(task_->spec().reward_terms.size(), 0.0);
  last_.terminated = last_.truncated = last_.unstable = false;
  last_.episode = episodes_started_++;
  last_.step = 0;
  return last_.observation;
}

const Transition& Environment::step(const std::vector<double>& action) {
  const StepResult& result = task_->step(action);
  last_.true_observation = result.observation;
  last_.observation = chain_.apply(result.observation);
  last_.original_reward = result.reward;
  last_.reward = accumulator_.push(result.reward);
  last_.reward_terms = result.reward_terms;
  last_.terminated = result.terminated;
  last_.truncated = result.truncated;
  last_.unstable = result.unstable;
  last_.step = task_->episode_step();
  return last_;
}

std::string Environment::random_state() const {
  std::string state = reset_stream_.save_state() + "\n";
  for (std::size_t i = 0; i < chain_.size(); ++i)
    state += chain_.stage(i).random_stream().save_state() + "\n";
  return state + std::to_string(episodes_started_) + "\n";
}

void Environment::load_random_state(const std::string& state) {
  std::istringstream in(state);
  std::string line;
  std::getline(in, line);
  reset_stream_.load_state(line);
  for (std::size_t i = 0; i < chain_.size(); ++i) {
    std::getline(in, line);
    chain_.stage(i).random_stream().load_state(line);
  }
  std::getline(in, line);
  if (!in) throw std::invalid_argument("environment state: malformed text");
  episodes_started_ = std::stoi(line);
}

}  // namespace core
}  // namespace pomdp_rl
