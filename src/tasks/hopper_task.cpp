#include <cmath>

#include "pomdp_rl/tasks/tasks.h"

namespace pomdp_rl {
namespace core {
namespace {

TaskDefinition hopper_definition() {
  TaskDefinition d;
  d.name = "hopper";
  d.frame_skip = 4;
  d.signature = {"hopper", 6, 6, 3, std::vector<int>(6, mjJNT_HINGE), {"torso", "thigh", "leg", "foot"}};
  d.signature.joint_types[0] = d.signature.joint_types[1] = mjJNT_SLIDE;
  d.reward_terms = {"forward", "healthy", "ctrl_cost"};
  d.observed_qpos_from = 1;
  d.velocity_clip = 10.0;
  return d;
}

}  // namespace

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

HopperTask::HopperTask(const std::string& model_path)
    : PlanarWalkerTask(hopper_definition(), model_path) {}

// Healthy: every entry of qpos[2:] and of the unclipped qvel strictly inside (-100, 100),
// height z > 0.7 and |angle| < 0.2.
bool HopperTask::is_healthy() const {
  const double z = data_->qpos[1];
  const double angle = data_->qpos[2];
  bool in_range = true;
  for (int i = 2; i < model_->nq; ++i) in_range = in_range && std::abs(data_->qpos[i]) < 100.0;
  for (int i = 0; i < model_->nv; ++i) in_range = in_range && std::abs(data_->qvel[i]) < 100.0;
  return in_range && z > 0.7 && std::abs(angle) < 0.2;
}

}  // namespace core
}  // namespace pomdp_rl
