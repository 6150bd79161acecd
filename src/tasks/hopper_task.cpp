#include <cmath>

#include "pomdp_rl/tasks/planar_walker_task.h"

namespace pomdp_rl {
namespace tasks {
namespace {

TaskDefinition hopper_definition() {
  TaskDefinition d;
  d.name = "hopper";
  d.frame_skip = 4;
  d.signature = {"hopper", 6, 6, 3, std::vector<int>(6, mjJNT_HINGE), {"torso", "thigh", "leg", "foot"}};
  d.signature.joint_types[0] = d.signature.joint_types[1] = mjJNT_SLIDE;
  d.reward_terms = {"forward", "healthy", "ctrl_cost"};
  d.observed_qpos = index_range(1, 6);
  d.observed_qvel = index_range(0, 6);
  d.velocity_clip = 10.0;
  return d;
}

// Hopper-v4: 11 observations (qpos[1:6], clip(qvel, -10, 10)).
class HopperTask : public PlanarWalkerTask {
 public:
  explicit HopperTask(const std::string& model_path) : PlanarWalkerTask(hopper_definition(), model_path) {}

 private:
  // Healthy: every entry of qpos[2:] and of the unclipped qvel strictly inside (-100, 100),
  // height z > 0.7 and |angle| < 0.2.
  bool is_healthy() const override {
    const double z = data_->qpos[1];
    const double angle = data_->qpos[2];
    bool in_range = true;
    for (int i = 2; i < model_->nq; ++i) in_range = in_range && std::abs(data_->qpos[i]) < 100.0;
    for (int i = 0; i < model_->nv; ++i) in_range = in_range && std::abs(data_->qvel[i]) < 100.0;
    return in_range && z > 0.7 && std::abs(angle) < 0.2;
  }
};

}  // namespace

std::unique_ptr<MujocoTask> make_hopper_task(const std::string& model_path) {
  return std::make_unique<HopperTask>(model_path);
}

}  // namespace tasks
}  // namespace pomdp_rl
