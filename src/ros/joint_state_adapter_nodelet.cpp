// pomdp_rl/JointStateAdapter: a task's Observation from a robot's joint states (and, for Ant,
// its root's odometry), so that a user's own simulator or robot can stand in for sim_node: its
// output feeds the degradation chain, the agent or the Policy nodelet as sim/observation does.
// The observation is the core task's own for that state (the same entries, order, clipping).
//
// Parameters (private): those of JointStateInput (task, model_path, joint_states_topic,
// odometry_topic, sync_tolerance) and output_topic (sim/observation). The Observation carries the
// joint state's header, episode 0 and a step that counts the observations from 0; its rewards
// are 0. A joint state that does not fit the task (names missing or unexpected, arrays of the
// wrong length, no velocities, non-finite values) is dropped with an error naming what is wrong.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>

#include <memory>

#include "pomdp_rl/ros/graph_exit.h"
#include "pomdp_rl/ros/joint_state_input.h"
#include "pomdp_rl/ros/topic_setup.h"

namespace pomdp_rl {
namespace ros_graph {

class JointStateAdapterNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string output;
    pnh.param<std::string>("output_topic", output, "sim/observation");
    output_pub_ = set_up_topic([&] { return nh.advertise<Observation>(output, 1000); });
    try {
      input_ = std::make_unique<JointStateInput>(
          nh, pnh, "", [this](const Observation::Ptr& observation) { output_pub_.publish(observation); },
          [this](const std::string& error) {
            NODELET_ERROR_THROTTLE(1.0, "%s: dropped a %s", getName().c_str(), error.c_str());
          });
    } catch (const std::exception& e) {
      NODELET_ERROR("%s: %s", getName().c_str(), e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    NODELET_INFO("%s: %s observations from %s -> %s", getName().c_str(), input_->observer().spec().name.c_str(),
                 input_->topics().c_str(), nh.resolveName(output).c_str());
  }

  ros::Publisher output_pub_;
  std::unique_ptr<JointStateInput> input_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::JointStateAdapterNodelet, nodelet::Nodelet)
