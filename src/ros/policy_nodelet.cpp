// pomdp_rl/Policy: a trained actor deployed, with no libtorch and no learning. It loads a policy
// file (`rosrun pomdp_rl export RUN_DIR`), runs it with the core's EigenPolicy and publishes each
// action as pomdp_rl/Action (carrying the answered observation's episode, step and evaluation, so
// a lockstep sim_node steps on it) and as std_msgs/Float64MultiArray (what ros_control's effort
// controllers take).
//
// Input (~input): "observation", pomdp_rl/Observation on ~input_topic, whose layout must be the
// policy's; or "joint_states", sensor_msgs/JointState (and nav_msgs/Odometry for Ant) through
// JointStateInput, with the task of the policy file.
// Timing: ~rate 0 answers each input message; ~rate > 0 acts at that rate on the latest input.
// Observer: a policy exported with one (docs/observers.md) runs it on the input stream, each
// observation once (a rate tick on an observation already answered repeats its action), and
// starts it anew at each episode (an input of another episode, or of step 0). ~observer, when
// given, must be the file's (none for a file without one): a launch that expects an observer
// is refused a policy file that lacks it.
//
// A deploy node that is not sure of its input sends zero torque, never a stale or garbage action:
// an input of the wrong layout, with a non-finite value, or that cannot be read gets zero torque
// (and an error naming what is wrong); so does every tick while no input has come for
// ~timeout seconds (the watchdog; 0 turns it off, for lockstep runs whose simulator times out).
// Before the first input it sends zero torque too, without an error: nothing was due yet.
// Every zero command has the robot's actuator count: ~actuators when given (a policy that drives
// another number of actuators is refused at start), else, for an observation of another task's
// layout, that task's (the registered task whose observation it is), else the policy's own.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>

#include <map>
#include <memory>
#include <mutex>

#include "pomdp_rl/Action.h"
#include "pomdp_rl/Observation.h"
#include "pomdp_rl/degradation/observers.h"
#include "pomdp_rl/robot/eigen_policy.h"
#include "pomdp_rl/ros/graph_exit.h"
#include "pomdp_rl/ros/joint_state_input.h"
#include "pomdp_rl/ros/messages.h"
#include "pomdp_rl/ros/topic_setup.h"
#include "pomdp_rl/tasks/task_file.h"
#include "pomdp_rl/tasks/tasks.h"

namespace pomdp_rl {
namespace ros_graph {

class PolicyNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string path, input, input_topic, action_topic, command_topic;
    pnh.param<std::string>("policy", path, "");
    pnh.param<std::string>("input", input, "observation");
    pnh.param<std::string>("input_topic", input_topic, "agent/observation");
    pnh.param<std::string>("action_topic", action_topic, "agent/action");
    pnh.param<std::string>("command_topic", command_topic, "command");
    pnh.param("rate", rate_, 0.0);
    pnh.param("timeout", timeout_, 0.5);
    int actuators = 0;
    pnh.param("actuators", actuators, 0);
    std::string robot_task;  // the robot's task, when the launch knows it: another task's policy is refused
    pnh.param<std::string>("task", robot_task, "");
    std::string robot_task_file;  // the robot's task given as a file: the policy's task is its name
    std::string observer;  // the observer the launch expects the policy to carry; empty: the file's
    pnh.param<std::string>("observer", observer, "");
    std::unique_lock<std::mutex> setting_up(mutex_);  // no input is answered before the publishers exist
    try {
      if (path.empty()) throw std::invalid_argument("policy: required (a file written by `rosrun pomdp_rl export`)");
      if (input != "observation" && input != "joint_states")
        throw std::invalid_argument("input: '" + input + "'; allowed: observation, joint_states");
      if (!(rate_ >= 0)) throw std::invalid_argument("rate: must be >= 0 (0: on each message)");
      if (!(timeout_ >= 0)) throw std::invalid_argument("timeout: must be >= 0 seconds (0: no watchdog)");
      policy_ = std::make_unique<robot::EigenPolicy>(robot::EigenPolicy::load(path));
      if (!observer.empty() && degradation::resolved_observer(observer) != policy_->file().observer)
        throw std::invalid_argument("observer: " + observer + " expected; the policy file " + path + " carries " +
                                    policy_->file().observer + " (allowed: " + policy_->file().observer +
                                    ", the observer its run was trained with)");
      Observation layout;
      set_layout(policy_->file().observation_layout, layout);
      expected_names_ = layout.entry_names;
      expected_kinds_ = layout.entry_kinds;
      if (tasks::is_task_file(robot_task)) {
        robot_task_file = robot_task;
        robot_task = tasks::read_task_file(robot_task_file).name;
      }
      if (!robot_task.empty() && robot_task != policy_->file().task)
        throw std::invalid_argument("task: the robot is " + robot_task + "; this policy (" + path + ") was trained on " +
                                    policy_->file().task + ": export a policy of a " + robot_task + " run");
      if (actuators < 0) throw std::invalid_argument("actuators: " + std::to_string(actuators) + "; allowed: the robot's "
                                                     "actuator count, or 0 (unknown: the policy's own)");
      if (actuators > 0 && static_cast<std::size_t>(actuators) != policy_->action_size())
        throw std::invalid_argument("actuators: the robot has " + std::to_string(actuators) + "; this policy (" +
                                    policy_->file().task + ") drives " + std::to_string(policy_->action_size()));
      robot_actuators_ = static_cast<std::size_t>(actuators);
      zero_.assign(policy_->action_size(), 0.0);  // equal to ~actuators when given
      if (input == "joint_states") {
        joint_input_ = std::make_unique<JointStateInput>(
            nh, pnh, robot_task_file.empty() ? policy_->file().task : robot_task_file,
            [this](const Observation::Ptr& o) { on_input(o); },
            [this](const std::string& error) { on_bad_input(error); });
        input_topic = joint_input_->topics();
      } else {
        input_sub_ = set_up_topic([&] {
          return nh.subscribe<Observation>(input_topic, 100, [this](const Observation::ConstPtr& o) { on_input(o); },
                                           ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
        });
        input_topic = nh.resolveName(input_topic);
      }
      // Advertised after the input is subscribed: a simulator that starts its episodes once the
      // command has a publisher (sim episodes:=N) then finds this node listening.
      action_pub_ = set_up_topic([&] { return nh.advertise<Action>(action_topic, 100); });
      command_pub_ = set_up_topic([&] { return nh.advertise<std_msgs::Float64MultiArray>(command_topic, 100); });
    } catch (const std::exception& e) {
      NODELET_ERROR("%s: %s", getName().c_str(), e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    setting_up.unlock();
    if (rate_ > 0) timer_ = nh.createWallTimer(ros::WallDuration(1.0 / rate_), &PolicyNodelet::on_tick, this);
    else if (timeout_ > 0)
      timer_ = nh.createWallTimer(ros::WallDuration(std::max(0.01, timeout_ / 4)), &PolicyNodelet::on_tick, this);
    const robot::PolicyFile& f = policy_->file();
    NODELET_INFO("%s: %s policy for %s (%s), %zu -> %zu; %s -> %s, %s; %s, watchdog %s", getName().c_str(),
                 f.algorithm.c_str(), f.task.c_str(), f.variant.c_str(), policy_->observation_size(),
                 policy_->action_size(), input_topic.c_str(), nh.resolveName(action_topic).c_str(),
                 nh.resolveName(command_topic).c_str(),
                 rate_ > 0 ? ("at " + std::to_string(rate_) + " Hz").c_str() : "on each message",
                 timeout_ > 0 ? seconds_text(timeout_).c_str() : "off");
  }

  void on_input(const Observation::ConstPtr& observation) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_input_ = ros::WallTime::now();
    latest_ = observation;
    if (rate_ == 0) answer(*observation);
  }

  void on_bad_input(const std::string& error) {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_.reset();  // nothing to act on until a good input comes
    NODELET_ERROR_THROTTLE(1.0, "%s: zero torque: %s", getName().c_str(), error.c_str());
    publish(nullptr, zero_);
  }

  // Rate mode: acts on the latest input. Both modes: zero torque while the input is stale.
  void on_tick(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool stale = timeout_ > 0 && (last_input_.isZero() || (ros::WallTime::now() - last_input_).toSec() > timeout_);
    if (stale) {
      if (last_input_.isZero()) {  // no input was due yet: zero torque until the first, not an error
        NODELET_INFO_ONCE("%s: zero torque until the first input", getName().c_str());
      } else {
        NODELET_ERROR_THROTTLE(5.0, "%s: zero torque: no input for more than %s (timeout)", getName().c_str(),
                               seconds_text(timeout_).c_str());
      }
      publish(latest_.get(), zero_);
      return;
    }
    if (rate_ > 0 && latest_) answer(*latest_);
  }

  // The policy's action for `o`, or zero torque when `o` is not what the policy reads. The last
  // observation of an episode (terminated or truncated) awaits no action: it gets none.
  void answer(const Observation& o) {
    if (o.terminated || o.truncated) return;
    try {
      if (o.entry_names != expected_names_ || o.entry_kinds != expected_kinds_)
        policy_->check_layout(layout_of(o.entry_names, o.entry_kinds));  // throws, naming the difference
      if (policy_->file().observer != "none") {  // the observer steps once per observation
        const bool episode = answered_ && o.evaluation == answered_evaluation_ && o.episode == answered_episode_;
        if (episode && o.step == answered_step_) return publish(&o, answered_action_);
        if (!episode || o.step == 0) policy_->begin_episode();
        answered_action_ = policy_->act(o.observation);
        answered_ = true, answered_evaluation_ = o.evaluation, answered_episode_ = o.episode, answered_step_ = o.step;
        return publish(&o, answered_action_);
      }
      publish(&o, policy_->act(o.observation));
    } catch (const std::exception& e) {
      const std::vector<double>& zero = zero_for(o);
      const auto robot = robot_of_.find(o.entry_names);
      const std::string whose = robot != robot_of_.end() && !robot->second.first.empty()
                                    ? ", the input is " + robot->second.first + "'s observation"
                                    : "";
      NODELET_ERROR_THROTTLE(1.0, "%s: zero torque (%zu actuators%s) for the observation of episode %u step %u: %s",
                             getName().c_str(), zero.size(), whose.c_str(), o.episode, o.step, e.what());
      publish(&o, zero);
    }
  }

  // The zero command for the robot that sent `o`: ~actuators', else that of the registered task
  // whose observation has o's layout (looked up once per layout), else the policy's own.
  const std::vector<double>& zero_for(const Observation& o) {
    if (robot_actuators_ > 0 || o.entry_names == expected_names_) return zero_;
    auto known = robot_of_.find(o.entry_names);
    if (known == robot_of_.end()) {
      std::pair<std::string, std::vector<double>> robot{"", zero_};
      const base::ObservationLayout layout = layout_of(o.entry_names, o.entry_kinds);
      for (const auto& name : tasks::task_names()) {
        try {
          const auto task = tasks::make_task({name, ""});
          if (base::layout_mismatch(task->spec().observation_layout, layout).empty()) {
            robot = {name, std::vector<double>(task->spec().action_size(), 0.0)};
            break;
          }
        } catch (const std::exception&) {  // a task whose model cannot load here is not the robot
        }
      }
      known = robot_of_.emplace(o.entry_names, robot).first;
    }
    return known->second.second;
  }

  void publish(const Observation* answered, const std::vector<double>& torques) {
    Action::Ptr action(new Action);
    if (answered) {
      action->header.stamp = answered->header.stamp;
      action->episode = answered->episode;
      action->step = answered->step;
      action->evaluation = answered->evaluation;
    }
    action->torques = torques;
    action_pub_.publish(action);
    std_msgs::Float64MultiArray::Ptr command(new std_msgs::Float64MultiArray);
    command->layout.dim.resize(1);
    command->layout.dim[0].label = "torques";
    command->layout.dim[0].size = static_cast<unsigned>(torques.size());
    command->layout.dim[0].stride = static_cast<unsigned>(torques.size());
    command->data = torques;
    command_pub_.publish(command);
  }

  std::unique_ptr<robot::EigenPolicy> policy_;
  // With an observer: the observation it stepped on last (episode, step) and its action.
  bool answered_ = false, answered_evaluation_ = false;
  std::uint32_t answered_episode_ = 0, answered_step_ = 0;
  std::vector<double> answered_action_;
  std::vector<std::string> expected_names_;  // the policy's layout, as messages carry it
  std::vector<std::uint8_t> expected_kinds_;
  std::vector<double> zero_;  // (the robot's actuators: ~actuators, else the policy's act_dim)
  std::size_t robot_actuators_ = 0;  // ~actuators; 0: not given
  // The task whose observation layout an input of another layout has (by its entry names): its
  // name ("" for none) and zero command.
  std::map<std::vector<std::string>, std::pair<std::string, std::vector<double>>> robot_of_;
  double rate_ = 0, timeout_ = 0.5;
  std::mutex mutex_;  // the input's and the timer's callbacks
  Observation::ConstPtr latest_;
  ros::WallTime last_input_;
  ros::Publisher action_pub_, command_pub_;
  ros::Subscriber input_sub_;
  std::unique_ptr<JointStateInput> joint_input_;
  ros::WallTimer timer_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::PolicyNodelet, nodelet::Nodelet)
