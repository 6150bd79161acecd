// The graph's nodelet manager (`rosrun pomdp_rl manager`): nodelet's own manager, whose exit
// code is the one a nodelet of this package recorded (0 when the run completed), so that a
// failure inside the manager reaches roslaunch and the shell.
#include <nodelet/NodeletUnload.h>
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <iostream>
#include <thread>

#include "pomdp_rl/ros/graph_exit.h"

namespace {
std::atomic<bool> graph_ended{false};
}

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::cout << "Usage: rosrun pomdp_rl manager [__name:=pomdp_rl_manager] [_num_worker_threads:=N]\n"
                << "A nodelet manager (load nodelets into it with `rosrun nodelet nodelet load TYPE MANAGER`)\n"
                << "that exits with the code its pomdp_rl nodelets recorded.\n";
      return 0;
    }
  ros::init(argc, argv, "pomdp_rl_manager");
  // Offers the load_nodelet and unload_nodelet services. It is never destroyed: nodelet's
  // ~Loader can abort when bonds to `nodelet load` clients are still pending (a run that ends
  // moments after it started). The nodelets are unloaded explicitly instead.
  auto* loader = new nodelet::Loader(true);
  // The graph's end (a nodelet's exit_graph, or a signal): every nodelet is unloaded while ROS
  // still runs (the logger closes its bag), so that each `nodelet load` process sees its bond
  // broken and exits on its own, before roslaunch would stop it into an unload call to a manager
  // already gone.
  pomdp_rl::ros_graph::set_graph_end_handler([] { graph_ended = true; });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  while (ros::ok() && !graph_ended) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  // Not without a master (a roscore gone mid-run): the service lookup would wait for it forever.
  ros::master::setRetryTimeout(ros::WallDuration(2.0));
  if (graph_ended && ros::ok() && ros::master::check()) {
    // Through the manager's own unload service, which breaks each nodelet's bond (Loader::clear
    // leaves the bonds standing). Their loaders poll their bonds every 0.1 s: a moment for them to
    // go first (roslaunch then stops this process with SIGINT, or it goes on its own).
    const std::string unload_service = ros::this_node::getName() + "/unload_nodelet";
    for (const std::string& name : loader->listLoadedNodelets()) {
      nodelet::NodeletUnload unload;
      unload.request.name = name;
      ros::service::call(unload_service, unload);
    }
    for (int i = 0; i < 200 && ros::ok(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  loader->clear();
  spinner.stop();
  return pomdp_rl::ros_graph::end_process();
}
