#include "pomdp_rl/tasks/mujoco_task.h"

namespace pomdp_rl {
namespace tasks {
namespace {

TaskDefinition ant_definition() {
  TaskDefinition d;
  d.name = "ant";
  d.frame_skip = 5;
  d.signature = {"ant", 15, 14, 8, {mjJNT_FREE, mjJNT_HINGE, mjJNT_HINGE, mjJNT_HINGE, mjJNT_HINGE,
                                    mjJNT_HINGE, mjJNT_HINGE, mjJNT_HINGE, mjJNT_HINGE},
                 {"torso"}};
  d.reward_terms = {"forward", "healthy", "ctrl_cost"};
  d.observed_qpos = index_range(2, 15);  // x and y are hidden, as Ant-v4 does by default (27 entries)
  d.observed_qvel = index_range(0, 14);
  return d;
}

// Ant-v4 without contact forces: 27 observations (qpos[2:15], qvel), reward
// x-velocity of the torso + 1 - 0.5 |a|^2, terminated when torso z leaves [0.2, 1.0].
class AntTask : public MujocoTask {
 public:
  explicit AntTask(const std::string& model_path) : MujocoTask(ant_definition(), model_path) {
    torso_ = mj_name2id(model_.get(), mjOBJ_BODY, "torso");
  }

 private:
  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override {
    add_uniform_noise(rng, 0.1, model_->nq, qpos);
    add_normal_noise(rng, 0.1, model_->nv, qvel);
  }

  // Ant-v4 reads the torso position from mjData right after the mj_step calls: MuJoCo computed
  // it at the start of the last physics step, and v4 adds no mj_forward. We read it the same way.
  double forward_position() const override { return data_->xpos[3 * torso_]; }

  void score(double x_velocity, const std::vector<double>& action, StepResult& result) const override {
    // v4 also terminates on a non-finite state; MujocoTask ends such a step before scoring it.
    const double z = data_->qpos[2];
    result.reward_terms = {x_velocity, 1.0, -0.5 * squared_norm(action)};
    result.terminated = !(z >= 0.2 && z <= 1.0);
  }

  int torso_ = 0;  // body id
};

}  // namespace

std::unique_ptr<MujocoTask> make_ant_task(const std::string& model_path) {
  return std::make_unique<AntTask>(model_path);
}

}  // namespace tasks
}  // namespace pomdp_rl
