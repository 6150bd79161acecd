#include "pomdp_rl/robot/joint_state_observer.h"
#include "pomdp_rl/base/text.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace pomdp_rl {
namespace robot {
namespace {

}  // namespace

JointStateObserver::JointStateObserver(const TaskConfig& config) : task_(make_task(config)) {
  const mjModel* m = task_->model();
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] == mjJNT_FREE) {
      free_joint_ = j;
      continue;
    }
    // The package's robots have hinge, slide and free joints only (their signatures say so).
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    joint_names_.push_back(name ? name : "joint" + std::to_string(j));
    qpos_address_.push_back(m->jnt_qposadr[j]);
    dof_address_.push_back(m->jnt_dofadr[j]);
  }
  qpos_.assign(m->nq, 0.0);
  qvel_.assign(m->nv, 0.0);
  // The degree of freedom each actuator drives: its transmission's joint (the package's robots
  // and task files give every motor a hinge or slide joint); -1 for any other transmission.
  for (int u = 0; u < m->nu; ++u) {
    const int joint = m->actuator_trntype[u] == mjTRN_JOINT ? m->actuator_trnid[2 * u] : -1;
    actuator_dof_.push_back(joint >= 0 ? m->jnt_dofadr[joint] : -1);
  }
}

std::vector<double> JointStateObserver::actuator_velocities() const {
  std::vector<double> velocities;
  for (int dof : actuator_dof_) velocities.push_back(dof >= 0 ? qvel_[dof] : 0.0);
  return velocities;
}

std::string JointStateObserver::root_joint() const {
  if (free_joint_ < 0) return "";
  const char* name = mj_id2name(task_->model(), mjOBJ_JOINT, free_joint_);
  return name ? name : "joint" + std::to_string(free_joint_);
}

void JointStateObserver::map_names(const std::vector<std::string>& names) {
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < joint_names_.size(); ++i) index[joint_names_[i]] = static_cast<int>(i);
  std::vector<int> order(names.size(), -1);
  std::vector<bool> seen(joint_names_.size(), false);
  std::vector<std::string> unexpected, missing;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto it = index.find(names[i]);
    if (it == index.end() || seen[it->second]) {
      unexpected.push_back(names[i] + (it == index.end() ? "" : " (twice)"));
      continue;
    }
    seen[it->second] = true;
    order[i] = it->second;
  }
  for (std::size_t j = 0; j < joint_names_.size(); ++j)
    if (!seen[j]) missing.push_back(joint_names_[j]);
  if (!missing.empty() || !unexpected.empty()) {
    std::string text = "joint state: the names do not match " + spec().name + "'s joints [" + joined(joint_names_) + "]:";
    if (!missing.empty()) text += " missing " + joined(missing) + (unexpected.empty() ? "" : ";");
    if (!unexpected.empty()) text += " unexpected " + joined(unexpected);
    throw std::invalid_argument(text);
  }
  order_ = order;
  mapped_names_ = names;
}

const std::vector<double>& JointStateObserver::observe(const JointArrays& joints, const RootState* root) {
  check_joint_arrays(joints);
  if (joints.name != mapped_names_) map_names(joints.name);
  if (joints.position.empty() || joints.velocity.empty())
    throw std::invalid_argument(std::string("joint state: ") + (joints.position.empty() ? "position" : "velocity") +
                                " is empty; " + spec().name + "'s observation needs every joint's position and velocity");
  if (needs_root() && !root)
    throw std::invalid_argument("root: " + spec().name + " needs the pose and twist of its free joint '" +
                                root_joint() + "' (nav_msgs/Odometry)");
  for (std::size_t i = 0; i < order_.size(); ++i) {
    if (!std::isfinite(joints.position[i]) || !std::isfinite(joints.velocity[i]))
      throw std::invalid_argument("joint state: " + joints.name[i] + " has a non-finite position or velocity");
    qpos_[qpos_address_[order_[i]]] = joints.position[i];
    qvel_[dof_address_[order_[i]]] = joints.velocity[i];
  }
  if (needs_root()) {
    const mjModel* m = task_->model();
    double* qpos = qpos_.data() + m->jnt_qposadr[free_joint_];
    double* qvel = qvel_.data() + m->jnt_dofadr[free_joint_];
    std::copy(root->position, root->position + 3, qpos);
    std::copy(root->orientation, root->orientation + 4, qpos + 3);
    // MuJoCo's free joint takes the linear velocity in the world frame, the angular one in the
    // body frame; odometry gives both in the body frame.
    mju_rotVecQuat(qvel, root->linear_velocity, root->orientation);
    std::copy(root->angular_velocity, root->angular_velocity + 3, qvel + 3);
    for (int i = 0; i < 7; ++i)
      if (!std::isfinite(qpos[i]) || (i < 6 && !std::isfinite(qvel[i])))
        throw std::invalid_argument("root: a non-finite pose or twist");
  }
  task_->observation_of(qpos_.data(), qvel_.data(), observation_);
  return observation_;
}

}  // namespace robot
}  // namespace pomdp_rl
