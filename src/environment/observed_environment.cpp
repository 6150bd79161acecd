#include "pomdp_rl/environment/observed_environment.h"

namespace pomdp_rl {
namespace environment {

ObservedEnvironment::ObservedEnvironment(std::unique_ptr<EnvironmentInterface> inner, const std::string& observer,
                                         std::uint64_t run_seed, const std::string& role)
    : inner_(std::move(inner)),
      observer_(parse_observer(observer), inner_->observation_layout(), run_seed, role, observer_table()) {}

const std::vector<double>& ObservedEnvironment::reset() {
  const std::vector<double>& first = inner_->reset();
  observer_.begin_episode();
  last_ = inner_->last();
  last_.observation = observer_.apply(first);
  return last_.observation;
}

const Transition& ObservedEnvironment::step(const std::vector<double>& action) {
  last_ = inner_->step(action);
  last_.observation = observer_.apply(last_.observation);
  return last_;
}

std::string ObservedEnvironment::save_state() const {
  StateWriter out;
  out.put_string(inner_->save_state());
  observer_.save_state(out);
  out.put_vector(last_.observation);
  return out.bytes();
}

void ObservedEnvironment::load_state(const std::string& state) {
  StateReader in(state, "the observed environment's state");
  inner_->load_state(in.get_string());
  observer_.load_state(in, "observer");
  last_ = inner_->last();
  last_.observation = in.get_vector<double>();
  in.expect_end();
}

std::unique_ptr<EnvironmentInterface> with_observer(std::unique_ptr<EnvironmentInterface> env,
                                                    const std::string& observer, std::uint64_t run_seed,
                                                    const std::string& role) {
  if (parse_observer(observer).empty()) return env;
  return std::make_unique<ObservedEnvironment>(std::move(env), observer, run_seed, role);
}

}  // namespace environment
}  // namespace pomdp_rl
