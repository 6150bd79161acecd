#include "pomdp_rl/ros/graph_exit.h"

#include <ros/ros.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>

namespace pomdp_rl {
namespace ros_graph {
namespace {
std::atomic<int> exit_code{kGraphOk};
std::atomic<bool> ending{false};  // exit_graph has been called: the graph ends on its own
std::atomic<void (*)()> end_handler{nullptr};
}

void set_graph_end_handler(void (*handler)()) { end_handler = handler; }

void exit_graph(int code) {
  ending = true;
  int expected = kGraphOk;
  if (code != kGraphOk && exit_code.compare_exchange_strong(expected, code)) {
    // Said at once: the shutdown asked for here can make another node of the graph die first
    // (a nodelet's loader, when its manager goes), and roslaunch then stops this process before
    // its exit code is reported.
    std::fprintf(stderr, "%s%d\n", kGraphExitLine, code);
    std::fflush(stderr);
  }
  if (auto* handler = end_handler.load()) handler();
  else ros::requestShutdown();
}

void stop_if_unloaded_from_outside(const std::string& nodelet_name) {
  if (ending || !ros::ok() || ros::isShuttingDown()) return;
  ROS_ERROR("%s: unloaded from outside the run (nodelet unload) while the graph runs: the graph stops",
            nodelet_name.c_str());
  exit_graph(kGraphFailed);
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
