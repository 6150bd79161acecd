// The robot as the agent sees it: MuJoCo's forward kinematics on a copy of a task's model whose
// qpos comes from a (degraded) observation's position entries. Drawn next to the true robot it
// shows what a degradation does to the agent's picture: under RN the ghost jitters, under FLK it
// collapses on the flickered steps (every joint at 0), under RV it is the true robot.
//
// qpos of the ghost, coordinate by coordinate:
// - a coordinate the task's observation leaves out (the root's x; Ant's x and y) comes from the
//   true state, so the ghost stays beside the robot;
// - every other coordinate is the observation's position entry of that name ("rootz.pos",
//   "root.qw", ...), as the observation says it: a value the degradation zeroed stays zero, and
//   a coordinate whose entry the (degraded) layout lacks is 0.
// Velocities play no part in the pose. A zero quaternion (Ant's root under FLK) is taken as the
// identity, as MuJoCo normalises it.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

#include "pomdp_rl/tasks/tasks.h"

namespace pomdp_rl {
namespace robot {

class ObservationGhost {
 public:
  explicit ObservationGhost(const TaskConfig& task);  // throws as make_task does

  const TaskSpec& spec() const { return task_->spec(); }
  const mjModel* model() const { return task_->model(); }
  // The qpos indices the task's observation leaves out, taken from the true state.
  const std::vector<int>& unobserved() const { return unobserved_; }

  // Poses the ghost for an observation of `layout` (its values in `observation`), reading the
  // unobserved coordinates from `true_qpos` (nq values; the others are not read), and returns
  // the posed data (xpos, xquat, xmat, geom_xpos, geom_xmat), valid until the next call. Throws
  // std::invalid_argument when the lengths disagree or a position entry names no coordinate of
  // the task.
  const mjData& pose(const ObservationLayout& layout, const std::vector<double>& observation, const double* true_qpos);
  // The ghost's qpos (nq) of the last pose.
  const std::vector<double>& qpos() const { return qpos_; }

 private:
  std::unique_ptr<MujocoTask> task_;  // its model; its data is not touched
  DataPtr data_;                      // the ghost's own
  std::vector<int> unobserved_;
  std::vector<std::pair<std::string, int>> coordinates_;  // position entry name -> qpos index
  ObservationLayout mapped_layout_;   // the layout index_ was computed for
  std::vector<int> index_;            // observation entry -> qpos index (-1: not a position)
  std::vector<double> qpos_;
};

}  // namespace robot
}  // namespace pomdp_rl
