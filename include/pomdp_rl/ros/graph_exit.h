// How a node of the graph ends its process with a meaningful exit code. Nodelets cannot call
// exit() (the bag logger in the same manager must close its bag first), so they record the code
// and request a ROS shutdown; the process's main (manager, sim_node, agent_node, ...) returns
// the recorded code once spinning stops and every nodelet has been unloaded.
#pragma once

#include <string>

namespace pomdp_rl {
namespace ros_graph {

constexpr int kGraphOk = 0;
constexpr int kGraphFailed = 1;
constexpr int kGraphBadInput = 2;
// The start of the line a process prints when it records a non-zero code; the experiment script
// reads the code from it (scripts/experiment, GRAPH_EXIT).
constexpr const char* kGraphExitLine = "pomdp_rl graph exit code ";

// Records `code` (the first non-zero code wins, and is printed as kGraphExitLine) and asks ROS to
// shut this process down, or calls the process's end handler when it has one.
void exit_graph(int code);
// Lets a process end its graph itself (the manager: its nodelets unloaded while ROS still runs,
// so that their loaders see their bonds broken and exit on their own). Called from any thread.
void set_graph_end_handler(void (*handler)());
// For the destructor of a nodelet the graph cannot go on without (simulator, stages, agent,
// logger): one destroyed while ROS is still up was unloaded from outside (`rosrun nodelet nodelet
// unload NAME MANAGER`), since the graph's own ends shut ROS down first. Says so, naming it, and
// stops the graph (exit 1), instead of a timeout that later blames a silent topic.
void stop_if_unloaded_from_outside(const std::string& nodelet_name);
// The code to return from main.
int graph_exit_code();
// Ends the process once its nodelets are unloaded: shuts ROS down, flushes the output and exits
// with graph_exit_code() without running static destructors, which in a nodelet process race
// with threads of the loaded libraries (an abort in boost's mutexes on a quick shutdown).
int end_process();

}  // namespace ros_graph
}  // namespace pomdp_rl
