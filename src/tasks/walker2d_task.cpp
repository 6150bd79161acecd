#include "pomdp_rl/tasks/planar_walker_task.h"

namespace pomdp_rl {
namespace tasks {
namespace {

TaskDefinition walker2d_definition() {
  TaskDefinition d;
  d.name = "walker2d";
  d.frame_skip = 4;
  d.signature = {"walker2d", 9, 9, 6, std::vector<int>(9, mjJNT_HINGE),
                 {"torso", "thigh", "leg", "foot", "thigh_left", "leg_left", "foot_left"}};
  d.signature.joint_types[0] = d.signature.joint_types[1] = mjJNT_SLIDE;
  d.reward_terms = {"forward", "healthy", "ctrl_cost"};
  d.observed_qpos = index_range(1, 9);
  d.observed_qvel = index_range(0, 9);
  d.velocity_clip = 10.0;
  return d;
}

// Walker2d-v4: 17 observations (qpos[1:9], clip(qvel, -10, 10)).
class Walker2dTask : public PlanarWalkerTask {
 public:
  explicit Walker2dTask(const std::string& model_path) : PlanarWalkerTask(walker2d_definition(), model_path) {}

 private:
  // Healthy: height strictly inside (0.8, 2.0) and angle strictly inside (-1, 1).
  bool is_healthy() const override {
    const double z = data_->qpos[1];
    const double angle = data_->qpos[2];
    return z > 0.8 && z < 2.0 && angle > -1.0 && angle < 1.0;
  }
};

}  // namespace

std::unique_ptr<MujocoTask> make_walker2d_task(const std::string& model_path) {
  return std::make_unique<Walker2dTask>(model_path);
}

}  // namespace tasks
}  // namespace pomdp_rl
