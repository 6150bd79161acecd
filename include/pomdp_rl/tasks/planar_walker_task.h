// The planar walkers of v4 (Hopper, Walker2d): reward x-velocity + 1 - 1e-3 |a|^2, reset noise
// U(-5e-3, 5e-3) on qpos and qvel; they differ in their healthy ranges only.
#pragma once

#include "pomdp_rl/base/layers.h"

#include "pomdp_rl/tasks/mujoco_task.h"

namespace pomdp_rl {
namespace tasks {

class PlanarWalkerTask : public MujocoTask {
 protected:
  using MujocoTask::MujocoTask;
  virtual bool is_healthy() const = 0;

 private:
  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override;
  void score(double x_velocity, const std::vector<double>& action,
             StepResult& result) const override;
};

}  // namespace tasks
}  // namespace pomdp_rl
