#include <cmath>

#include "pomdp_rl/tasks/mujoco_task.h"

namespace pomdp_rl {
namespace tasks {
namespace {

TaskDefinition inverted_pendulum_definition() {
  TaskDefinition d;
  d.name = "inverted_pendulum";
  d.frame_skip = 2;
  d.signature = {"inverted_pendulum", 2, 2, 1, {mjJNT_SLIDE, mjJNT_HINGE}, {"cart", "pole"}};
  d.reward_terms = {"alive"};
  d.observed_qpos = index_range(0, 2);
  d.observed_qvel = index_range(0, 2);
  return d;
}

// InvertedPendulum-v4 (a smoke task, not in the paper): 4 observations (qpos, qvel), reward 1
// per step, terminated when |pole angle| > 0.2.
class InvertedPendulumTask : public MujocoTask {
 public:
  explicit InvertedPendulumTask(const std::string& model_path)
      : MujocoTask(inverted_pendulum_definition(), model_path) {}

 private:
  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override {
    add_uniform_noise(rng, 0.01, model_->nq, qpos);
    add_uniform_noise(rng, 0.01, model_->nv, qvel);
  }

  void score(double /*x_velocity*/, const std::vector<double>& /*action*/, StepResult& result) const override {
    result.reward_terms = {1.0};
    result.terminated = !(std::abs(data_->qpos[1]) <= 0.2);  // NaN-safe: a NaN angle terminates
  }
};

}  // namespace

std::unique_ptr<MujocoTask> make_inverted_pendulum_task(const std::string& model_path) {
  return std::make_unique<InvertedPendulumTask>(model_path);
}

}  // namespace tasks
}  // namespace pomdp_rl
