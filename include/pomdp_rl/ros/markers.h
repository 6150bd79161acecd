// A MuJoCo state as a visualization_msgs/MarkerArray, one marker (a capsule: three) per geom, so
// that rviz draws the robot with no URDF. Shared by the simulator (the true robot) and the Ghost
// (the robot posed from the agent's observation).
#pragma once

#include <mujoco/mujoco.h>
#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <string>

namespace pomdp_rl {
namespace ros_graph {

struct MarkerStyle {
  std::string frame_id = "world";
  std::string ns = "geoms";
  bool floor = true;       // the plane geoms (a thin box); false leaves them out (their ids stay unused)
  bool recolour = false;   // true: every marker in `rgba`; false: the geom's colour
  float rgba[4] = {1, 1, 1, 1};
  double offset[3] = {0, 0, 0};  // added to every position
};

// Marker ids count the markers of the full list (the floor included), so the same geom has the
// same id in the true robot's and the ghost's arrays.
visualization_msgs::MarkerArray::Ptr geom_markers(const mjModel* m, const mjData* d, const ros::Time& stamp,
                                                  const MarkerStyle& style);

}  // namespace ros_graph
}  // namespace pomdp_rl
