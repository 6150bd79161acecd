#include "pomdp_rl/ros/single_publisher.h"

#include <ros/ros.h>

#include "pomdp_rl/ros/graph_exit.h"

namespace pomdp_rl {
namespace ros_graph {

bool SinglePublisher::accept(const std::string& caller_id) {
  if (publisher_.empty()) publisher_ = caller_id;
  if (caller_id == publisher_) return true;
  ROS_ERROR("%s: a second publisher, %s, besides %s: a stray node, or a stage left running by another run on this "
            "roscore; its messages are ignored and the run stops",
            topic_.c_str(), caller_id.c_str(), publisher_.c_str());
  exit_graph(kGraphFailed);
  return false;
}

}  // namespace ros_graph
}  // namespace pomdp_rl
