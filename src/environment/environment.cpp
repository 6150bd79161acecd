#include "pomdp_rl/environment/environment.h"

#include <sstream>
#include <stdexcept>

namespace pomdp_rl {
namespace environment {

Environment::Environment(const EnvironmentConfig& config)
    : task_(make_task(config.task)),
      chain_(parse_variant(config.variant), task_->spec().observation_layout, config.seed,
             config.role),
      accumulator_(parse_reward_shaping(config.reward)),
      reset_stream_(RandomStream::derived(config.seed, task_reset_stream(config.role))) {}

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

std::string Environment::save_state() const {
  StateWriter out;
  out.put_string(reset_stream_.save_state());
  chain_.save_state(out);
  out.put(episodes_started_);
  task_->save_state(out);
  accumulator_.save_episode(out);
  out.put_vector(last_.observation);
  out.put_vector(last_.true_observation);
  out.put(last_.reward);
  out.put(last_.original_reward);
  out.put_vector(last_.reward_terms);
  out.put(last_.terminated);
  out.put(last_.truncated);
  out.put(last_.unstable);
  out.put(last_.episode);
  out.put(last_.step);
  return out.bytes();
}

void Environment::load_state(const std::string& state) {
  StateReader in(state, "the environment's state");
  reset_stream_.load_state(in.get_string());
  chain_.load_state(in, "variant");
  episodes_started_ = in.get<int>();
  task_->load_state(in);
  accumulator_.load_episode(in);
  last_.observation = in.get_vector<double>();
  last_.true_observation = in.get_vector<double>();
  last_.reward = in.get<double>();
  last_.original_reward = in.get<double>();
  last_.reward_terms = in.get_vector<double>();
  last_.terminated = in.get<bool>();
  last_.truncated = in.get<bool>();
  last_.unstable = in.get<bool>();
  last_.episode = in.get<int>();
  last_.step = in.get<int>();
  in.expect_end();
}

}  // namespace environment
}  // namespace pomdp_rl
