#include "pomdp_rl/ros/topic_setup.h"

namespace pomdp_rl {
namespace ros_graph {

std::mutex& topic_setup_mutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace ros_graph
}  // namespace pomdp_rl
