#include "pomdp_rl/degradation/joint_states.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace pomdp_rl {
namespace core {
namespace {

const char* const kArrayNames[3] = {"position", "velocity", "effort"};
const char* const kEntrySuffix[3] = {".pos", ".vel", ".effort"};
const EntryKind kArrayKinds[3] = {EntryKind::kPosition, EntryKind::kVelocity, EntryKind::kOther};

const std::vector<double>& array_of(const JointArrays& j, int a) {
  return a == 0 ? j.position : a == 1 ? j.velocity : j.effort;
}
std::vector<double>& array_of(JointArrays& j, int a) { return a == 0 ? j.position : a == 1 ? j.velocity : j.effort; }

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

}  // namespace

void check_joint_arrays(const JointArrays& joints) {
  for (int a = 0; a < 3; ++a) {
    const std::size_t n = array_of(joints, a).size();
    if (n != 0 && n != joints.name.size())
      throw std::invalid_argument("joint state: " + std::string(kArrayNames[a]) + " has " + std::to_string(n) +
                                  " values but name has " + std::to_string(joints.name.size()) + " joints");
  }
}

JointArraySelection parse_joint_arrays(const std::string& text) {
  JointArraySelection s{false, false, false};
  std::stringstream in(text);
  std::string item;
  bool any = false;
  while (std::getline(in, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item == "position") s.position = true;
    else if (item == "velocity") s.velocity = true;
    else if (item == "effort") s.effort = true;
    else
      throw std::invalid_argument("arrays: unknown array '" + item +
                                  "' (allowed: position, velocity, effort, comma-separated)");
    any = true;
  }
  if (!any) throw std::invalid_argument("arrays: empty (allowed: position, velocity, effort, comma-separated)");
  return s;
}

JointStateStage::JointStateStage(std::unique_ptr<DegradationStage> stage, JointArraySelection arrays)
    : stage_(std::move(stage)), arrays_(arrays) {}

void JointStateStage::apply(const JointArrays& in, JointArrays& out) {
  check_joint_arrays(in);
  const bool selected[3] = {arrays_.position, arrays_.velocity, arrays_.effort};
  if (!configured_) {
    names_ = in.name;
    for (int a = 0; a < 3; ++a) {
      present_[a] = selected[a] && !array_of(in, a).empty();
      if (!present_[a]) continue;
      for (const auto& joint : names_) input_layout_.push_back({joint + kEntrySuffix[a], kArrayKinds[a]});
    }
    output_layout_ = stage_->configure(input_layout_);
    stage_->begin_episode();
    configured_ = true;
  } else {
    if (in.name != names_)
      throw std::invalid_argument("joint state: the names changed from [" + joined(names_) + "] to [" +
                                  joined(in.name) + "]; a stage keeps the layout of its first message");
    for (int a = 0; a < 3; ++a)
      if (selected[a] && present_[a] != !array_of(in, a).empty())
        throw std::invalid_argument("joint state: " + std::string(kArrayNames[a]) + " is " +
                                    (present_[a] ? "empty" : "present") + " where the first message had it " +
                                    (present_[a] ? "present" : "empty"));
  }
  entries_.clear();
  for (int a = 0; a < 3; ++a)
    if (present_[a]) entries_.insert(entries_.end(), array_of(in, a).begin(), array_of(in, a).end());
  stage_->apply(entries_, degraded_);

  // The output entries keep the input's order, so each array's entries are contiguous there;
  // RV has dropped the velocity entries, so that array comes back empty.
  out.name = in.name;
  std::size_t next = 0;
  for (int a = 0; a < 3; ++a) {
    std::vector<double>& target = array_of(out, a);
    if (!present_[a]) {
      target = array_of(in, a);  // not selected, or absent: passes unchanged
      continue;
    }
    const std::size_t n = next < output_layout_.size() && output_layout_[next].kind == kArrayKinds[a] ? names_.size() : 0;
    target.assign(degraded_.begin() + next, degraded_.begin() + next + n);
    next += n;
  }
}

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

}  // namespace core
}  // namespace pomdp_rl
