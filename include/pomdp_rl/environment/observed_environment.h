// An environment seen through the agent's observer (degradation/observers.h): what the agent's
// networks read. It wraps any EnvironmentInterface (in-process or the ROS graph's), passes the
// observation the agent receives through the observer chain, and reports the observer's output
// layout; the true observation, rewards and flags pass unchanged. Its state is the wrapped
// environment's and the observer's episode, so a checkpoint taken mid-episode resumes exactly.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <memory>
#include <string>

#include "pomdp_rl/degradation/observers.h"
#include "pomdp_rl/environment/environment.h"

namespace pomdp_rl {
namespace environment {

class ObservedEnvironment : public EnvironmentInterface {
 public:
  // `observer`: a spec of observer_table() other than "none". Its streams are seeded from
  // `run_seed` with `role`. Throws std::invalid_argument naming "observer" (an unknown observer,
  // a parameter out of range, a layout it cannot take: fd without positions).
  ObservedEnvironment(std::unique_ptr<EnvironmentInterface> inner, const std::string& observer,
                      std::uint64_t run_seed, const std::string& role);

  const TaskSpec& task_spec() const override { return inner_->task_spec(); }
  const ObservationLayout& observation_layout() const override { return observer_.output_layout(); }
  const std::vector<double>& reset() override;
  const Transition& step(const std::vector<double>& action) override;
  const Transition& last() const override { return last_; }
  std::string save_state() const override;
  void load_state(const std::string& state) override;

  EnvironmentInterface& inner() { return *inner_; }
  const EnvironmentInterface& inner() const { return *inner_; }
  const DegradationChain& observer() const { return observer_; }

 private:
  std::unique_ptr<EnvironmentInterface> inner_;
  DegradationChain observer_;
  Transition last_;  // the inner transition, its observation the observer's output
};

// `env` itself for the observer "none", else `env` seen through the observer.
std::unique_ptr<EnvironmentInterface> with_observer(std::unique_ptr<EnvironmentInterface> env,
                                                    const std::string& observer, std::uint64_t run_seed,
                                                    const std::string& role);

}  // namespace environment
}  // namespace pomdp_rl
