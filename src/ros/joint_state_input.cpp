#include "pomdp_rl/ros/joint_state_input.h"

#include <cmath>
#include <stdexcept>

#include "pomdp_rl/ros/messages.h"
#include "pomdp_rl/ros/topic_setup.h"

namespace pomdp_rl {
namespace ros_graph {

JointStateInput::JointStateInput(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& task,
                                 ObservationCallback on_observation, ErrorCallback on_error)
    : on_observation_(std::move(on_observation)), on_error_(std::move(on_error)) {
  tasks::TaskConfig config;
  pnh.param<std::string>("task", config.name, "hopper");
  if (!task.empty()) config.name = task;
  pnh.param<std::string>("model_path", config.model_path, "");
  pnh.param<std::string>("joint_states_topic", joint_topic_, "joint_states");
  pnh.param<std::string>("odometry_topic", odometry_topic_, "odometry");
  pnh.param("sync_tolerance", sync_tolerance_, 0.005);
  if (!(sync_tolerance_ >= 0))
    throw std::invalid_argument("sync_tolerance: must be >= 0 seconds, got " + std::to_string(sync_tolerance_));
  observer_ = std::make_unique<robot::JointStateObserver>(config);  // names "task" or "model_path"
  set_layout(observer_->spec().observation_layout, layout_);
  joint_topic_ = nh.resolveName(joint_topic_);
  odometry_topic_ = nh.resolveName(odometry_topic_);
  joint_sub_ = set_up_topic([&] {
    return nh.subscribe(joint_topic_, 100, &JointStateInput::on_joint_state, this, ros::TransportHints().tcpNoDelay());
  });
  if (observer_->needs_root())
    odometry_sub_ = set_up_topic([&] {
      return nh.subscribe(odometry_topic_, 100, &JointStateInput::on_odometry, this, ros::TransportHints().tcpNoDelay());
    });
}

bool JointStateInput::connected() const {
  return joint_sub_.getNumPublishers() > 0 && (!odometry_sub_ || odometry_sub_.getNumPublishers() > 0);
}

std::string JointStateInput::topics() const {
  return joint_topic_ + (observer_->needs_root() ? " + " + odometry_topic_ + " (root " + observer_->root_joint() + ")" : "");
}

void JointStateInput::begin_episode() {
  restart_ = true;  // no lock: the observation callback, which holds it, may be the caller
}

void JointStateInput::on_joint_state(const sensor_msgs::JointState::ConstPtr& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  joints_ = message;
  joints_used_ = false;
  emit_if_paired();
}

void JointStateInput::on_odometry(const nav_msgs::Odometry::ConstPtr& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  odometry_ = message;
  emit_if_paired();
}

void JointStateInput::emit_if_paired() {
  if (!joints_ || joints_used_) return;
  robot::RootState root;
  const bool needs_root = observer_->needs_root();
  if (needs_root) {
    if (!odometry_ || std::abs((odometry_->header.stamp - joints_->header.stamp).toSec()) > sync_tolerance_) return;
    const auto& pose = odometry_->pose.pose;
    const auto& twist = odometry_->twist.twist;
    root = {{pose.position.x, pose.position.y, pose.position.z},
            {pose.orientation.w, pose.orientation.x, pose.orientation.y, pose.orientation.z},
            {twist.linear.x, twist.linear.y, twist.linear.z},
            {twist.angular.x, twist.angular.y, twist.angular.z}};
  }
  joints_used_ = true;
  arrays_.name = joints_->name;
  arrays_.position = joints_->position;
  arrays_.velocity = joints_->velocity;
  arrays_.effort = joints_->effort;
  Observation::Ptr out(new Observation);
  try {
    out->observation = observer_->observe(arrays_, needs_root ? &root : nullptr);
  } catch (const std::exception& e) {
    on_error_("joint state of stamp " + std::to_string(joints_->header.stamp.toSec()) + " on " + joint_topic_ + ": " +
              e.what());
    return;
  }
  out->header = joints_->header;
  if (restart_.exchange(false)) ++episode_, step_ = 0;
  out->episode = episode_;
  out->step = step_++;
  out->evaluation = false;
  out->entry_names = layout_.entry_names;
  out->entry_kinds = layout_.entry_kinds;
  on_observation_(out);
}

}  // namespace ros_graph
}  // namespace pomdp_rl
