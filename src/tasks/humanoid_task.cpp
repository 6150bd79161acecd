#include "pomdp_rl/tasks/mujoco_task.h"

namespace pomdp_rl {
namespace tasks {
namespace {

TaskDefinition humanoid_definition() {
  TaskDefinition d;
  d.name = "humanoid";
  d.frame_skip = 5;
  std::vector<int> joints(18, mjJNT_HINGE);  // the root, then 17 hinges
  joints[0] = mjJNT_FREE;
  d.signature = {"humanoid", 24, 23, 17, joints,
                 {"torso", "lwaist", "pelvis", "right_thigh", "left_shin", "right_upper_arm", "left_lower_arm"}};
  d.reward_terms = {"forward", "healthy", "ctrl_cost"};
  d.observed_qpos = index_range(2, 24);  // x and y are hidden, as Humanoid-v4 does by default
  d.observed_qvel = index_range(0, 23);
  d.observed_data = {DataBlock::kComInertia, DataBlock::kComVelocity, DataBlock::kActuatorForce,
                     DataBlock::kExternalForce};
  return d;
}

// Humanoid-v4: 376 observations (qpos[2:24], qvel, then cinert, cvel, qfrc_actuator and cfrc_ext
// of every body), reward 1.25 x-velocity of the centre of mass + 5 - 0.1 |a|^2, terminated when
// the torso's z leaves (1.0, 2.0). v4 has a contact cost weight but leaves the term out of the
// reward; so do we.
class HumanoidTask : public MujocoTask {
 public:
  explicit HumanoidTask(const std::string& model_path) : MujocoTask(humanoid_definition(), model_path) {
    for (int b = 0; b < model_->nbody; ++b) total_mass_ += model_->body_mass[b];
  }

 private:
  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override {
    add_uniform_noise(rng, 1e-2, model_->nq, qpos);
    add_uniform_noise(rng, 1e-2, model_->nv, qvel);
  }

  // The x of the centre of mass, from the bodies' centres of mass as mjData holds them right
  // after the mj_step calls (v4 adds no mj_forward).
  double forward_position() const override {
    double moment = 0.0;
    for (int b = 0; b < model_->nbody; ++b) moment += model_->body_mass[b] * data_->xipos[3 * b];
    return moment / total_mass_;
  }

  // The healthy reward is paid on the terminating step too (v4 with terminate_when_unhealthy).
  void score(double x_velocity, const std::vector<double>& action, StepResult& result) const override {
    const double z = data_->qpos[2];
    result.reward_terms = {1.25 * x_velocity, 5.0, -0.1 * squared_norm(action)};
    result.terminated = !(z > 1.0 && z < 2.0);
  }

  double total_mass_ = 0.0;
};

}  // namespace

std::unique_ptr<MujocoTask> make_humanoid_task(const std::string& model_path) {
  return std::make_unique<HumanoidTask>(model_path);
}

}  // namespace tasks
}  // namespace pomdp_rl
