#include "pomdp_rl/ros/graph_exit.h"

#include <ros/ros.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace pomdp_rl {
namespace ros_graph {
namespace {
std::atomic<int> exit_code{kGraphOk};
}

void exit_graph(int code) {
  int expected = kGraphOk;
  if (code != kGraphOk) exit_code.compare_exchange_strong(expected, code);
  ros::requestShutdown();
}

int graph_exit_code() { return exit_code.load(); }

int end_process() {
  ros::shutdown();
  std::fflush(stdout);
  std::fflush(stderr);
  std::_Exit(graph_exit_code());
}

}  // namespace ros_graph
}  // namespace pomdp_rl
