// degradation_chain: builds a variant's chain of degradation nodelets, in order, between
// ~input_topic (sim/observation) and ~output_topic (agent/observation). The variant is the
// core's spec ("rv+flk:p=0.2", see degradation/chain.h); each stage gets the run ~seed and its
// index, so its random stream is the one the in-process chain uses. The fully observed variant
// ("mdp") gets a pass-through. With ~message:=joint_states the stages act on
// sensor_msgs/JointState (its ~arrays) instead of Observation.
//
// With ~manager (default pomdp_rl_manager) the stages are loaded into that nodelet manager and
// this node stays until it is stopped (SIGINT, as roslaunch stops it); with ~manager:="" each
// stage runs as its own process (nodelet standalone), which this node watches and stops with
// itself. A stage process also dies with this node when this node is killed (SIGKILL included):
// it is never left behind to publish into a later run.
#include <nodelet/NodeletLoad.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <iostream>

#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/degradation/joint_states.h"
#include "pomdp_rl/ros/chain_names.h"
#include "pomdp_rl/ros/graph_exit.h"
#include "pomdp_rl/ros/served_queue.h"

namespace {

using pomdp_rl::degradation::StageSpec;

// Every stage runs in the one registry-driven nodelet; ~stage says which.
const char* const kStageNodelet = "pomdp_rl/DegradationStage";

volatile sig_atomic_t stop_signal = 0;
void on_signal(int signal) { stop_signal = signal; }

// Starts `args` (args[0] a path) as a child that the kernel sends SIGTERM when this process
// dies, however it dies; returns its PID, or -1.
pid_t spawn_bound_to_this_process(std::vector<std::string> args) {
  std::vector<char*> c_args;
  for (auto& a : args) c_args.push_back(a.data());
  c_args.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // In the child, only async-signal-safe calls until exec.
  if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(127);  // parent already gone
  execv(c_args[0], c_args.data());
  _exit(127);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      std::cout << "Usage: rosrun pomdp_rl degradation_chain _variant:=rv+flk:p=0.2 [_seed:=0]\n"
                   "           [_manager:=pomdp_rl_manager | _manager:=\"\"] [_input_topic:=sim/observation]\n"
                   "           [_output_topic:=agent/observation] [_spin_us:=100]\n"
                   "           [_message:=observation | _message:=joint_states] [_arrays:=position,velocity,effort]\n"
                   "Loads one degradation nodelet (pomdp_rl/DegradationStage) per stage of the variant, in\n"
                   "order (stages: " << pomdp_rl::degradation::allowed_stage_names() << "; mdp: a pass-through;\n"
                   "their parameters: train --describe). An empty manager runs each stage as its own process. spin_us: microseconds each stage polls for its next message\n"
                   "before it sleeps (0: never polls). message:=joint_states: the stages act on\n"
                   "sensor_msgs/JointState, on the listed arrays. reconfigure:=false: the stages refuse\n"
                   "dynamic_reconfigure (a training run's stages are its config's).\n";
      return 0;
    }
  ros::init(argc, argv, "degradation_chain", ros::init_options::NoSigintHandler);
  ros::NodeHandle pnh("~"), nh;
  std::string variant, manager, input, output, message, arrays;
  int seed = 0, spin_us = 0;
  bool reconfigure = true;
  pnh.param<std::string>("variant", variant, "mdp");
  pnh.param("reconfigure", reconfigure, true);
  pnh.param<std::string>("manager", manager, "pomdp_rl_manager");
  pnh.param<std::string>("input_topic", input, "sim/observation");
  pnh.param<std::string>("output_topic", output, "agent/observation");
  pnh.param("seed", seed, 0);
  pnh.param<std::string>("message", message, "observation");
  pnh.param<std::string>("arrays", arrays, "position,velocity,effort");
  pnh.param("spin_us", spin_us, pomdp_rl::ros_graph::kDefaultSpinMicroseconds);
  input = nh.resolveName(input);  // the stages live in the degradation/ namespace
  output = nh.resolveName(output);
  std::vector<StageSpec> stages;
  try {
    stages = pomdp_rl::degradation::parse_variant(variant);
    for (const auto& stage : stages) {
      pomdp_rl::degradation::make_stage(stage);  // checks each value's range
    }
    if (seed < 0) throw std::invalid_argument("seed: " + std::to_string(seed) + "; allowed: an integer >= 0");
    if (message != "observation" && message != "joint_states")
      throw std::invalid_argument("message: '" + message + "'; allowed: observation, joint_states");
    pomdp_rl::degradation::parse_joint_arrays(arrays);
    if (spin_us < 0) throw std::invalid_argument("spin_us: " + std::to_string(spin_us) + "; allowed: an integer >= 0");
  } catch (const std::exception& e) {
    ROS_ERROR("degradation_chain: %s", e.what());
    return pomdp_rl::ros_graph::kGraphBadInput;
  }
  if (stages.empty()) stages.push_back(StageSpec{"mdp", {}});  // pass the observation through

  // Joint-state stages get a namespace of their own, so that both chains can run beside each other.
  const std::string group = pomdp_rl::ros_graph::chain_group(message == "joint_states");
  std::vector<pid_t> children;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const StageSpec& stage = stages[i];
    const std::string name = pomdp_rl::ros_graph::chain_stage_name(i, stage.name, message == "joint_states");
    const std::string node = nh.resolveName(name);
    ros::NodeHandle params(node);
    params.setParam("seed", seed);
    params.setParam("index", static_cast<int>(i));
    params.setParam("spin_us", spin_us);
    params.setParam("message", message);
    params.setParam("arrays", arrays);
    params.setParam("input_topic", i == 0 ? input : nh.resolveName(group + "stage_" + std::to_string(i - 1)));
    params.setParam("output_topic", i + 1 == stages.size() ? output : nh.resolveName(group + "stage_" + std::to_string(i)));
    params.setParam("stage", stage.name);
    params.setParam("reconfigure", reconfigure);
    if (stage.name != "mdp")
      for (const auto& p : pomdp_rl::degradation::stage_type(stage.name).parameters) {
        if (p.integer) params.setParam(p.name, static_cast<int>(stage.params.at(p.name)));
        else params.setParam(p.name, stage.params.at(p.name));
      }
    const std::string type = kStageNodelet;
    if (manager.empty()) {
      const pid_t pid = spawn_bound_to_this_process(
          {"/usr/lib/nodelet/nodelet", "standalone", type, "__name:=" + node.substr(node.rfind('/') + 1),
           "__ns:=" + node.substr(0, node.rfind('/'))});
      if (pid < 0) {
        ROS_ERROR("degradation_chain: could not start /usr/lib/nodelet/nodelet for %s", node.c_str());
        return pomdp_rl::ros_graph::kGraphFailed;
      }
      children.push_back(pid);
      ROS_INFO("degradation_chain: %s (%s) runs as process %d", node.c_str(), type.c_str(), pid);
      continue;
    }
    nodelet::NodeletLoad load;
    load.request.name = node;
    load.request.type = type;
    const std::string service = nh.resolveName(manager) + "/load_nodelet";
    if (!ros::service::waitForService(service, ros::Duration(30))) {
      ROS_ERROR("degradation_chain: no nodelet manager %s (its service %s did not appear within 30 s)",
                manager.c_str(), service.c_str());
      return pomdp_rl::ros_graph::kGraphFailed;
    }
    if (!ros::service::call(service, load) || !load.response.success) {
      ROS_ERROR("degradation_chain: could not load %s (%s) into the manager %s; see the manager's log",
                node.c_str(), type.c_str(), manager.c_str());
      return pomdp_rl::ros_graph::kGraphFailed;
    }
    ROS_INFO("degradation_chain: loaded %s (%s) into %s", node.c_str(), type.c_str(), manager.c_str());
  }
  if (children.empty()) {
    // In a manager: stay until stopped, as a nodelet's loader does, so that roslaunch's list of
    // processes (and roswtf, which reads it) shows the chain alive while its stages run.
    ros::spin();
    return pomdp_rl::ros_graph::kGraphOk;
  }

  // Separate processes: stay with them; a stage that dies ends the chain.
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  int code = pomdp_rl::ros_graph::kGraphOk;
  while (!stop_signal) {
    int status = 0;
    const pid_t done = waitpid(-1, &status, WNOHANG);
    if (done > 0) {
      ROS_ERROR("degradation_chain: stage process %d ended (status %d); stopping the chain", done, status);
      code = pomdp_rl::ros_graph::kGraphFailed;
      break;
    }
    usleep(100000);
  }
  for (pid_t pid : children) kill(pid, SIGINT);
  for (pid_t pid : children) waitpid(pid, nullptr, 0);
  return code;
}
