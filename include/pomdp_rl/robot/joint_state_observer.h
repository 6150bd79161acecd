// A task's observation from a robot's joint states and the root's pose and twist, so that a
// user's own simulator or robot can stand in for the package's simulator.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/degradation/joint_states.h"
#include "pomdp_rl/tasks/tasks.h"

namespace pomdp_rl {
namespace robot {

// The root of a floating-base robot (Ant's free joint): what nav_msgs/Odometry carries, in its
// conventions. Position and orientation in the world frame; the twist in the body frame.
struct RootState {
  double position[3] = {0, 0, 0};
  double orientation[4] = {1, 0, 0, 0};  // w, x, y, z
  double linear_velocity[3] = {0, 0, 0};   // body frame
  double angular_velocity[3] = {0, 0, 0};  // body frame
};

// A task's observation from its joints' states (every hinge and slide joint of the model, by
// name, in any order) and, for a task with a free joint, the root's state. The observation is
// the task's own (MujocoTask::observation_of the given state: the same entries, the same velocity
// clipping), so it equals what the package's simulator reports for that state.
class JointStateObserver {
 public:
  explicit JointStateObserver(const TaskConfig& task);

  const TaskSpec& spec() const { return task_->spec(); }
  // The hinge and slide joints, in model order: the names a JointState must carry.
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  // Whether the task needs the root's state (a free joint, Ant); its name ("root").
  bool needs_root() const { return free_joint_ >= 0; }
  std::string root_joint() const;

  // The observation (obs_dim), valid until the next call. `root` must be given when
  // needs_root(). Throws std::invalid_argument naming the missing and the unexpected joints, an
  // array whose length disagrees, an empty position or velocity array, a missing root, or a
  // non-finite value.
  const std::vector<double>& observe(const JointArrays& joints, const RootState* root);
  // The state (nq) the last successful observe() read: every hinge and slide joint's position and
  // the free joint's pose, in MuJoCo's qpos order (what the ghost takes the unobserved root from).
  const std::vector<double>& qpos() const { return qpos_; }
  // The velocity of the joint each actuator drives (act_dim, the action's order) as the last
  // successful observe() read it: what a damping fault action (-kd velocity) needs.
  std::vector<double> actuator_velocities() const;

 private:
  void map_names(const std::vector<std::string>& names);

  std::unique_ptr<MujocoTask> task_;
  std::vector<std::string> joint_names_;  // hinge and slide joints, model order
  std::vector<int> qpos_address_, dof_address_;  // (joints) of each of joint_names_
  int free_joint_ = -1;
  std::vector<std::string> mapped_names_;  // the names order_ was computed for
  std::vector<int> order_;                 // message index -> joint_names_ index
  std::vector<double> qpos_, qvel_;        // (nq), (nv) scratch
  std::vector<int> actuator_dof_;          // (nu) the dof each actuator drives, -1: none
  std::vector<double> observation_;        // (obs_dim)
};

}  // namespace robot
}  // namespace pomdp_rl
