#include "pomdp_rl/tasks/mujoco_task.h"

namespace pomdp_rl {
namespace tasks {
namespace {

TaskDefinition half_cheetah_definition() {
  TaskDefinition d;
  d.name = "half_cheetah";
  d.frame_skip = 5;
  d.signature = {"half_cheetah", 9, 9, 6, std::vector<int>(9, mjJNT_HINGE), {"torso", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"}};
  d.signature.joint_types[0] = d.signature.joint_types[1] = mjJNT_SLIDE;
  d.reward_terms = {"forward", "ctrl_cost"};
  d.observed_qpos = index_range(1, 9);
  d.observed_qvel = index_range(0, 9);
  return d;
}

// HalfCheetah-v4: 17 observations (qpos[1:9], qvel), reward x-velocity - 0.1 |a|^2, never terminates.
class HalfCheetahTask : public MujocoTask {
 public:
  explicit HalfCheetahTask(const std::string& model_path)
      : MujocoTask(half_cheetah_definition(), model_path) {}

 private:
  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override {
    add_uniform_noise(rng, 0.1, model_->nq, qpos);
    add_normal_noise(rng, 0.1, model_->nv, qvel);
  }

  void score(double x_velocity, const std::vector<double>& action, StepResult& result) const override {
    result.reward_terms = {x_velocity, -0.1 * squared_norm(action)};
    result.terminated = false;
  }
};

}  // namespace

std::unique_ptr<MujocoTask> make_half_cheetah_task(const std::string& model_path) {
  return std::make_unique<HalfCheetahTask>(model_path);
}

}  // namespace tasks
}  // namespace pomdp_rl
