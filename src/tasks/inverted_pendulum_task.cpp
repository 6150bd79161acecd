#include <cmath>

#include "pomdp_rl/tasks/tasks.h"

namespace pomdp_rl {
namespace core {
namespace {

TaskDefinition inverted_pendulum_definition() {
  TaskDefinition d;
  d.name = "inverted_pendulum";
  d.frame_skip = 2;
  d.signature = {"inverted_pendulum", 2, 2, 1, {mjJNT_SLIDE, mjJNT_HINGE}, {"cart", "pole"}};
  d.reward_terms = {"alive"};
  d.observed_qpos_from = 0;
  return d;
}

}  // namespace

InvertedPendulumTask::InvertedPendulumTask(const std::string& model_path)
    : MujocoTask(inverted_pendulum_definition(), model_path) {}

void InvertedPendulumTask::add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const {
  add_uniform_noise(rng, 0.01, model_->nq, qpos);
  add_uniform_noise(rng, 0.01, model_->nv, qvel);
}

void InvertedPendulumTask::score(double /*x_velocity*/, const std::vector<double>& /*action*/,
                                 StepResult& result) const {
  result.reward_terms = {1.0};
  result.terminated = !(std::abs(data_->qpos[1]) <= 0.2);  // NaN-safe: a NaN angle terminates
}

}  // namespace core
}  // namespace pomdp_rl
