// A URDF of a MuJoCo model, so that ROS's tools (robot_state_publisher, rviz's RobotModel, tf)
// know the robot: a link per body with the body's mass and inertia and the visuals of its geoms,
// and per body the joints that move it, in the model's order.
//
// MuJoCo moves a body by each of its joints in turn, every hinge about its anchor (a point of the
// body's frame) and every slide along its axis, starting from the body's pose at qpos0 (each
// joint's ref). URDF rotates a child's frame about the joint's origin. So a joint whose anchor
// is not the body's origin becomes a joint at the anchor and a fixed joint back to the body's
// origin, and a body of several joints (the planar walkers' rootx, rootz, rooty) a chain through
// links named <joint>_link: each link's frame is MuJoCo's body frame, and a joint's value is its
// qpos entry. A free joint (Ant's, Humanoid's root) is a floating joint of the tree here, and in
// the XML the root body is the URDF's root, placed by the odometry as a mobile robot's base is;
// URDF has no ball joint, so a model with one is refused, naming it.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace pomdp_rl {
namespace robot {

struct Pose {
  double pos[3] = {0, 0, 0};
  double quat[4] = {1, 0, 0, 0};  // w, x, y, z
};

struct UrdfJoint {
  std::string name;
  std::string type;  // revolute, continuous, prismatic, fixed or floating
  std::string parent, child;
  Pose origin;       // the child's frame in the parent's at value 0
  double axis[3] = {1, 0, 0};
  bool limited = false;
  double lower = 0, upper = 0;  // in qpos units (radians, metres)
  double effort = 0;            // the largest torque or force its actuator applies (gear x control bound)
  int qpos_address = -1;        // where its value is in qpos; -1 for a fixed joint
};

struct UrdfVisual {
  std::string name;
  std::string shape;           // box, sphere or cylinder
  double size[3] = {0, 0, 0};  // box: full lengths; sphere: radius; cylinder: radius, length
  Pose origin;
  float rgba[4] = {0.8f, 0.6f, 0.4f, 1.0f};
};

struct UrdfLink {
  std::string name;
  bool has_inertial = false;  // the links a body's joints add between bodies have none
  double mass = 0;
  Pose inertial_origin;       // the centre of mass and the principal axes
  double inertia[3] = {0, 0, 0};
  std::vector<UrdfVisual> visuals;
};

struct UrdfRobot {
  std::string name;
  std::vector<UrdfLink> links;    // links[0]: "world", MuJoCo's world body
  std::vector<UrdfJoint> joints;  // parents before children
};

// The URDF of a compiled model. Throws std::invalid_argument naming the joint for a ball joint.
UrdfRobot urdf_of(const mjModel* model, const std::string& name);
// The robot as URDF XML (without a floating root's joint and the world link it hangs from).
std::string urdf_xml(const UrdfRobot& robot);
// Each joint's child frame in its parent's at `qpos` (the model's qpos vector), as
// robot_state_publisher computes it from the joint values (a floating joint: its qpos pose).
std::vector<Pose> joint_poses(const UrdfRobot& robot, const double* qpos);

}  // namespace robot
}  // namespace pomdp_rl
