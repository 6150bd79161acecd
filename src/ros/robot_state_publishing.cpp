#include "pomdp_rl/ros/robot_state_publishing.h"

#include <nav_msgs/Odometry.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include "pomdp_rl/ros/markers.h"
#include "pomdp_rl/ros/topic_setup.h"

namespace pomdp_rl {
namespace ros_graph {

RobotStatePublishing::RobotStatePublishing(ros::NodeHandle& nh, const mjModel* model, robot::UrdfRobot urdf,
                                           RobotStateOptions options)
    : urdf_(std::move(urdf)), options_(std::move(options)) {
  joint_pub_ = set_up_topic([&] { return nh.advertise<sensor_msgs::JointState>("sim/joint_states", 1000); });
  for (int j = 0; j < model->njnt; ++j)
    if (model->jnt_type[j] == mjJNT_FREE) free_joint_ = j;
  if (free_joint_ >= 0)
    odometry_pub_ = set_up_topic([&] { return nh.advertise<nav_msgs::Odometry>("sim/odometry", 1000); });
  marker_pub_ = set_up_topic([&] { return nh.advertise<visualization_msgs::MarkerArray>("sim/markers", 10); });
  tf_pub_ = set_up_topic([&] { return nh.advertise<tf2_msgs::TFMessage>("/tf", 1000); });
  if (options_.publish_tf) {
    tf_static_pub_ = set_up_topic([&] { return nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true); });
    publish_static_transforms();
  }
  clock_pub_ = set_up_topic([&] { return nh.advertise<rosgraph_msgs::Clock>("/clock", 100); });
}

void RobotStatePublishing::publish(const mjModel* m, const mjData* d, const ros::Time& stamp) {
  if (clock_pub_.getNumSubscribers() > 0) {
    rosgraph_msgs::Clock clock;
    clock.clock = stamp;
    clock_pub_.publish(clock);
  }
  if (joint_pub_.getNumSubscribers() > 0) publish_joint_states(m, d, stamp);
  if (free_joint_ >= 0 && odometry_pub_.getNumSubscribers() > 0) publish_odometry(m, d, stamp);
  const bool want_markers =
      marker_pub_.getNumSubscribers() > 0 && options_.marker_rate > 0 &&
      (last_markers_.isZero() || (stamp - last_markers_).toSec() >= 1.0 / options_.marker_rate - 1e-9);
  if (tf_pub_.getNumSubscribers() == 0 && !want_markers) return;
  // The body and geom poses of the state as it is now: after mj_step, mjData's poses are those of
  // the start of the last physics step. The task's own data is left alone (its poses are part of
  // the state it steps on), so the kinematics run on a copy.
  if (!view_) view_.reset(mj_makeData(m));
  mju_copy(view_->qpos, d->qpos, m->nq);
  mj_kinematics(m, view_.get());
  if (options_.publish_tf && tf_pub_.getNumSubscribers() > 0) {
    tf2_msgs::TFMessage::Ptr transforms(new tf2_msgs::TFMessage);
    const std::vector<robot::Pose> poses = robot::joint_poses(urdf_, view_->qpos);
    for (std::size_t i = 0; i < poses.size(); ++i)
      if (urdf_.joints[i].type != "fixed") transforms->transforms.push_back(transform(urdf_.joints[i], poses[i], stamp));
    tf_pub_.publish(transforms);
  }
  // Markers at marker_rate of simulated time, so that a replay at physical speed shows them at it.
  if (want_markers) {
    last_markers_ = stamp;
    MarkerStyle style;
    style.frame_id = options_.frame_id;
    marker_pub_.publish(geom_markers(m, view_.get(), stamp, style));
  }
}

void RobotStatePublishing::publish_joint_states(const mjModel* m, const mjData* d, const ros::Time& stamp) {
  sensor_msgs::JointState::Ptr joints(new sensor_msgs::JointState);
  joints->header.stamp = stamp;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE) continue;  // one value each
    joints->name.push_back(mj_id2name(m, mjOBJ_JOINT, j));
    joints->position.push_back(d->qpos[m->jnt_qposadr[j]]);
    joints->velocity.push_back(d->qvel[m->jnt_dofadr[j]]);
    joints->effort.push_back(d->qfrc_actuator[m->jnt_dofadr[j]]);
  }
  joint_pub_.publish(joints);
}

void RobotStatePublishing::publish_odometry(const mjModel* m, const mjData* d, const ros::Time& stamp) {
  // The free joint's qpos is the root body's position and orientation in the world; its qvel is
  // the linear velocity in the world frame and the angular one in the body frame.
  const double* q = d->qpos + m->jnt_qposadr[free_joint_];
  const double* v = d->qvel + m->jnt_dofadr[free_joint_];
  double inverse[4], linear_body[3];
  mju_negQuat(inverse, q + 3);
  mju_rotVecQuat(linear_body, v, inverse);
  nav_msgs::Odometry::Ptr odometry(new nav_msgs::Odometry);
  odometry->header.stamp = stamp;
  odometry->header.frame_id = options_.frame_id;
  odometry->child_frame_id = mj_id2name(m, mjOBJ_BODY, m->jnt_bodyid[free_joint_]);
  odometry->pose.pose.position.x = q[0];
  odometry->pose.pose.position.y = q[1];
  odometry->pose.pose.position.z = q[2];
  odometry->pose.pose.orientation.w = q[3];
  odometry->pose.pose.orientation.x = q[4];
  odometry->pose.pose.orientation.y = q[5];
  odometry->pose.pose.orientation.z = q[6];
  odometry->twist.twist.linear.x = linear_body[0];
  odometry->twist.twist.linear.y = linear_body[1];
  odometry->twist.twist.linear.z = linear_body[2];
  odometry->twist.twist.angular.x = v[3];
  odometry->twist.twist.angular.y = v[4];
  odometry->twist.twist.angular.z = v[5];
  odometry_pub_.publish(odometry);
}

// The fixed joints' transforms, once, latched (robot_state_publisher's /tf_static).
void RobotStatePublishing::publish_static_transforms() {
  tf2_msgs::TFMessage transforms;
  for (const auto& joint : urdf_.joints)
    if (joint.type == "fixed") transforms.transforms.push_back(transform(joint, joint.origin, ros::Time(0)));
  tf_static_pub_.publish(transforms);
}

geometry_msgs::TransformStamped RobotStatePublishing::transform(const robot::UrdfJoint& joint, const robot::Pose& pose,
                                                                const ros::Time& stamp) const {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = stamp;
  tf.header.frame_id = joint.parent == "world" ? options_.frame_id : joint.parent;
  tf.child_frame_id = joint.child;
  tf.transform.translation.x = pose.pos[0];
  tf.transform.translation.y = pose.pos[1];
  tf.transform.translation.z = pose.pos[2];
  tf.transform.rotation.w = pose.quat[0];
  tf.transform.rotation.x = pose.quat[1];
  tf.transform.rotation.y = pose.quat[2];
  tf.transform.rotation.z = pose.quat[3];
  return tf;
}

}  // namespace ros_graph
}  // namespace pomdp_rl
