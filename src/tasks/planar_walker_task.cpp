#include "pomdp_rl/tasks/planar_walker_task.h"

namespace pomdp_rl {
namespace tasks {

void PlanarWalkerTask::add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const {
  add_uniform_noise(rng, 5e-3, model_->nq, qpos);
  add_uniform_noise(rng, 5e-3, model_->nv, qvel);
}

// The healthy reward is paid on the terminating step too.
void PlanarWalkerTask::score(double x_velocity, const std::vector<double>& action,
                             StepResult& result) const {
  result.reward_terms = {x_velocity, 1.0, -1e-3 * squared_norm(action)};
  result.terminated = !is_healthy();
}

}  // namespace tasks
}  // namespace pomdp_rl
