// The graph's nodelet manager (`rosrun pomdp_rl manager`): nodelet's own manager, whose exit
// code is the one a nodelet of this package recorded (0 when the run completed), so that a
// failure inside the manager reaches roslaunch and the shell.
#include <nodelet/loader.h>
#include <ros/ros.h>

#include <cstring>
#include <iostream>

#include "pomdp_rl/ros/graph_exit.h"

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
  ros::spin();
  loader->clear();  // every nodelet is unloaded here (the logger closes its bag)
  return pomdp_rl::ros_graph::end_process();
}
