// One nodelet of the package as its own process (sim_node, agent_node, bag_logger): the nodelet
// POMDP_RL_NODELET runs under the node's name; the process exits with the code the nodelet
// recorded (see graph_exit.h).
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <cstring>
#include <iostream>

#include "pomdp_rl/ros/graph_exit.h"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::cout << "Usage: rosrun pomdp_rl " << POMDP_RL_NODE_NAME << " [_param:=value ...] [topic:=remapped ...]\n"
                << "Runs the nodelet " << POMDP_RL_NODELET << " as its own node (default name /" << POMDP_RL_NODE_NAME
                << "). Its parameters are listed in the package's docs/ros.md.\n";
      return 0;
    }
  ros::init(argc, argv, POMDP_RL_NODE_NAME);
  nodelet::Loader loader(false);
  nodelet::V_string my_argv(argv + 1, argv + argc);
  if (!loader.load(ros::this_node::getName(), POMDP_RL_NODELET, ros::names::getRemappings(), my_argv)) {
    ROS_ERROR("%s: could not load the nodelet %s", ros::this_node::getName().c_str(), POMDP_RL_NODELET);
    return pomdp_rl::ros_graph::kGraphFailed;
  }
  ros::spin();
  loader.clear();  // the nodelet is unloaded here (the logger closes its bag)
  return pomdp_rl::ros_graph::end_process();
}
