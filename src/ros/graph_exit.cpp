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
  if (code != kGraphOk && exit_code.compare_exchange_strong(expected, code)) {
    // Said at once: the shutdown asked for here can make another node of the graph die first
    // (a nodelet's loader, when its manager goes), and roslaunch then stops this process before
    // its exit code is reported.
    std::fprintf(stderr, "%s%d\n", kGraphExitLine, code);
    std::fflush(stderr);
  }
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
