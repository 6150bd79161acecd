// How a node of the graph ends its process with a meaningful exit code. Nodelets cannot call
// exit() (the bag logger in the same manager must close its bag first), so they record the code
// and request a ROS shutdown; the process's main (manager, sim_node, agent_node, ...) returns
// the recorded code once spinning stops and every nodelet has been unloaded.
#pragma once

namespace pomdp_rl {
namespace ros_graph {

constexpr int kGraphOk = 0;
constexpr int kGraphFailed = 1;
constexpr int kGraphBadInput = 2;
// The start of the line a process prints when it records a non-zero code; the experiment script
// reads the code from it (scripts/experiment, GRAPH_EXIT).
constexpr const char* kGraphExitLine = "pomdp_rl graph exit code ";

// Records `code` (the first non-zero code wins, and is printed as kGraphExitLine) and asks ROS to
// shut this process down.
void exit_graph(int code);
// The code to return from main.
int graph_exit_code();
// Ends the process once its nodelets are unloaded: shuts ROS down, flushes the output and exits
// with graph_exit_code() without running static destructors, which in a nodelet process race
// with threads of the loaded libraries (an abort in boost's mutexes on a quick shutdown).
int end_process();

}  // namespace ros_graph
}  // namespace pomdp_rl
