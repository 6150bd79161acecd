// What the simulator publishes of the robot's state beside its observation, for rviz, the bag, a
// robot_state_publisher or the joint-state adapter: sim/joint_states (every hinge and slide joint,
// the applied actuator torque as effort), sim/odometry (a free root's pose and twist, the twist in
// the body frame, nav_msgs' conventions), /tf and /tf_static (the robot's tree as its URDF has it,
// as robot_state_publisher would publish it), sim/markers (the geoms) and /clock. Each message is
// built only while someone subscribes, so lockstep training pays nothing for them.
#pragma once

#include <mujoco/mujoco.h>
#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>

#include <string>

#include "pomdp_rl/robot/urdf.h"
#include "pomdp_rl/tasks/mujoco_task.h"

namespace pomdp_rl {
namespace ros_graph {

struct RobotStateOptions {
  std::string frame_id = "world";  // the world's frame
  bool publish_tf = true;          // false: /tf and /tf_static are left to a robot_state_publisher
  double marker_rate = 30;         // markers per second of simulated time; 0: none
};

class RobotStatePublishing {
 public:
  // Advertises the topics on `nh` (and latches /tf_static once) for the robot of `model`, whose
  // tree is `urdf` (robot::urdf_of of the same model).
  RobotStatePublishing(ros::NodeHandle& nh, const mjModel* model, robot::UrdfRobot urdf, RobotStateOptions options);

  // The state in `d` (as mj_step leaves it) at simulation time `stamp`.
  void publish(const mjModel* m, const mjData* d, const ros::Time& stamp);

 private:
  void publish_joint_states(const mjModel* m, const mjData* d, const ros::Time& stamp);
  void publish_odometry(const mjModel* m, const mjData* d, const ros::Time& stamp);
  void publish_static_transforms();
  geometry_msgs::TransformStamped transform(const robot::UrdfJoint& joint, const robot::Pose& pose,
                                            const ros::Time& stamp) const;

  robot::UrdfRobot urdf_;
  RobotStateOptions options_;
  int free_joint_ = -1;     // the model's free joint (Ant's and Humanoid's root), -1 for none
  tasks::DataPtr view_;     // the poses of the current state, for tf and the markers
  ros::Time last_markers_;  // simulation time of the last markers
  ros::Publisher joint_pub_, odometry_pub_, marker_pub_, tf_pub_, tf_static_pub_, clock_pub_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl
