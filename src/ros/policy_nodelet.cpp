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
//
// Fail safe (docs/ros.md, "Deploying a policy"): an input older than ~max_age seconds by its
// header stamp (default: 3 control periods of the policy's task; 0: off; a stamp more than a day
// from this node's clock is on another clock, and is not aged) is a fault, like the watchdog's
// timeout, a bad input and ~enable false. During a fault the node sends ~fault_action: zero
// (torque off), hold (the last command) or damp (-~damp_gain x the velocity of each actuated
// joint, from the last joint state; input:=joint_states), naming the fault in the log once. When
// good input comes back it ramps linearly from the fault's command to the policy's over
// ~ramp_time seconds, logged; after a watchdog gap the observer starts a new episode. Services:
// ~reset (std_srvs/Trigger) starts a new episode (the observer anew); ~enable (std_srvs/SetBool)
// turns the policy's commands on and off (~start_enabled, default true). /diagnostics
// (diagnostic_msgs/DiagnosticArray) at 1 Hz: the input's rate and age, the fault, the fault action.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include <algorithm>
#include <cmath>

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
    const bool max_age_given = pnh.hasParam("max_age");
    pnh.param("max_age", max_age_, 0.0);
    pnh.param<std::string>("fault_action", fault_action_, "zero");
    pnh.param("damp_gain", damp_gain_, 0.1);
    pnh.param("ramp_time", ramp_time_, 0.5);
    pnh.param("start_enabled", enabled_, true);
    std::unique_lock<std::mutex> setting_up(mutex_);  // no input is answered before the publishers exist
    try {
      if (path.empty()) throw std::invalid_argument("policy: required (a file written by `rosrun pomdp_rl export`)");
      if (input != "observation" && input != "joint_states")
        throw std::invalid_argument("input: '" + input + "'; allowed: observation, joint_states");
      if (!(rate_ >= 0)) throw std::invalid_argument("rate: must be >= 0 (0: on each message)");
      if (!(timeout_ >= 0)) throw std::invalid_argument("timeout: must be >= 0 seconds (0: no watchdog)");
      if (!(max_age_ >= 0) || !std::isfinite(max_age_))
        throw std::invalid_argument("max_age: must be >= 0 seconds (0: inputs are not aged), got " + std::to_string(max_age_));
      if (fault_action_ != "zero" && fault_action_ != "hold" && fault_action_ != "damp")
        throw std::invalid_argument("fault_action: '" + fault_action_ + "'; allowed: zero, hold, damp");
      if (!(ramp_time_ >= 0) || !std::isfinite(ramp_time_))
        throw std::invalid_argument("ramp_time: must be >= 0 seconds (0: no ramp), got " + std::to_string(ramp_time_));
      if (!(damp_gain_ >= 0) || !std::isfinite(damp_gain_))
        throw std::invalid_argument("damp_gain: must be >= 0, got " + std::to_string(damp_gain_));
      if (fault_action_ == "damp" && input != "joint_states")
        throw std::invalid_argument("fault_action: damp needs the joints' velocities: input:=joint_states (got input:=" +
                                    input + "); allowed with input:=observation: zero, hold");
      if (!enabled_) fault_ = kDisabled, fault_text_ = "~start_enabled false";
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
      last_command_ = zero_;
      if (input == "joint_states") {
        joint_input_ = std::make_unique<JointStateInput>(
            nh, pnh, robot_task_file.empty() ? policy_->file().task : robot_task_file,
            [this](const Observation::Ptr& o) { on_input(o); },
            [this](const std::string& error) { on_bad_input(error); });
        input_topic = joint_input_->topics();
        if (!max_age_given) max_age_ = 3 * joint_input_->observer().spec().dt;
      } else {
        input_sub_ = set_up_topic([&] {
          return nh.subscribe<Observation>(input_topic, 100, [this](const Observation::ConstPtr& o) { on_input(o); },
                                           ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
        });
        input_topic = nh.resolveName(input_topic);
      }
      // Advertised after the input is subscribed: a simulator that starts its episodes once the
      // command has a publisher (sim episodes:=N) then finds this node listening.
      if (!max_age_given && !joint_input_) max_age_ = control_period_of(policy_->file().task) * 3;
      action_pub_ = set_up_topic([&] { return nh.advertise<Action>(action_topic, 100); });
      command_pub_ = set_up_topic([&] { return nh.advertise<std_msgs::Float64MultiArray>(command_topic, 100); });
      diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10);
      reset_srv_ = pnh.advertiseService("reset", &PolicyNodelet::on_reset, this);
      enable_srv_ = pnh.advertiseService("enable", &PolicyNodelet::on_enable, this);
    } catch (const std::exception& e) {
      NODELET_ERROR("%s: %s", getName().c_str(), e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    setting_up.unlock();
    if (rate_ > 0) timer_ = nh.createWallTimer(ros::WallDuration(1.0 / rate_), &PolicyNodelet::on_tick, this);
    else if (timeout_ > 0)
      timer_ = nh.createWallTimer(ros::WallDuration(std::max(0.01, timeout_ / 4)), &PolicyNodelet::on_tick, this);
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), &PolicyNodelet::publish_diagnostics, this);
    const robot::PolicyFile& f = policy_->file();
    NODELET_INFO("%s: %s policy for %s (%s), observer %s, %zu -> %zu; %s -> %s, %s; %s, watchdog %s, max_age %s, "
                 "fault action %s, ramp %s, %s", getName().c_str(),
                 f.algorithm.c_str(), f.task.c_str(), f.variant.c_str(), f.observer.c_str(), policy_->observation_size(),
                 policy_->action_size(), input_topic.c_str(), nh.resolveName(action_topic).c_str(),
                 nh.resolveName(command_topic).c_str(),
                 rate_ > 0 ? ("at " + std::to_string(rate_) + " Hz").c_str() : "on each message",
                 timeout_ > 0 ? seconds_text(timeout_).c_str() : "off",
                 max_age_ > 0 ? seconds_text(max_age_).c_str() : "off",
                 (fault_action_ == "damp" ? "damp (gain " + std::to_string(damp_gain_) + ")" : fault_action_).c_str(),
                 ramp_time_ > 0 ? seconds_text(ramp_time_).c_str() : "off", enabled_ ? "enabled" : "disabled (~enable)");
  }

  void on_input(const Observation::ConstPtr& observation) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++inputs_;
    if (joint_input_) velocities_ = joint_input_->observer().actuator_velocities();  // under the input's lock
    // The input's age by its stamp, on this node's clock (a stamp more than a day away is on another clock).
    age_ = NAN;
    if (!observation->header.stamp.isZero()) {
      const double age = (ros::Time::now() - observation->header.stamp).toSec();
      if (std::abs(age) < 86400) age_ = age;
    }
    if (max_age_ > 0 && age_ > max_age_) {
      last_input_ = ros::WallTime::now();  // input is coming, late: a stale fault, not the watchdog's
      latest_.reset();  // never acted on
      enter_fault(kStale, "input stamped " + seconds_text(age_) + " ago, more than max_age " + seconds_text(max_age_));
      publish(observation.get(), fault_command());
      return;
    }
    const bool gap = fault_ == kTimeout;
    last_input_ = ros::WallTime::now();
    latest_ = observation;
    if (fault_ != kNone && fault_ != kDisabled) leave_fault(gap);
    if (rate_ == 0) answer(*observation);
  }

  void on_bad_input(const std::string& error) {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_.reset();  // nothing to act on until a good input comes
    NODELET_ERROR_THROTTLE(1.0, "%s: %s: %s", getName().c_str(), fault_action_text().c_str(), error.c_str());
    enter_fault(kBadInput, error);
    publish(nullptr, fault_command());
  }

  // Rate mode: acts on the latest input. Both modes: zero torque while the input is stale.
  void on_tick(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool stale = timeout_ > 0 && (last_input_.isZero() || (ros::WallTime::now() - last_input_).toSec() > timeout_);
    if (stale) {
      if (last_input_.isZero()) {  // no input was due yet: zero torque until the first, not an error
        NODELET_INFO_ONCE("%s: zero torque until the first input", getName().c_str());
        publish(latest_.get(), zero_);
        return;
      }
      enter_fault(kTimeout, "no input for more than " + seconds_text(timeout_) + " (timeout)");
      NODELET_ERROR_THROTTLE(5.0, "%s: %s: no input for more than %s (timeout)", getName().c_str(),
                             fault_action_text().c_str(), seconds_text(timeout_).c_str());
      publish(latest_.get(), fault_command());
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
        return publish(&o, commanded(answered_action_));
      }
      publish(&o, commanded(policy_->act(o.observation)));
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

  enum Fault { kNone, kNoInput, kTimeout, kStale, kBadInput, kDisabled };
  static const char* fault_name(Fault f) {
    static const char* const names[] = {"none", "no input yet", "timeout", "stale input", "bad input", "disabled"};
    return names[f];
  }

  // The control period of a registered task (0 when the task is not one: inputs are not aged).
  static double control_period_of(const std::string& task) {
    try {
      return tasks::make_task({task, ""})->spec().dt;
    } catch (const std::exception&) {
      return 0.0;
    }
  }

  // What a fault sends, as the log says it.
  std::string fault_action_text() const {
    return fault_action_ == "zero" ? "zero torque" : fault_action_ == "hold" ? "holding the last command" : "damping";
  }

  // The command of a fault: zero torque, the last command, or damping of each actuated joint.
  std::vector<double> fault_command() const {
    if (fault_action_ == "hold") return last_command_;
    if (fault_action_ == "damp" && velocities_.size() == zero_.size()) {
      std::vector<double> command(zero_.size());
      const auto& low = policy_->file().action_low;
      const auto& high = policy_->file().action_high;
      for (std::size_t i = 0; i < command.size(); ++i)
        command[i] = std::clamp(-damp_gain_ * velocities_[i], low[i], high[i]);
      return command;
    }
    return zero_;
  }

  // With mutex_ held: the fault starts (logged once, by name).
  void enter_fault(Fault fault, const std::string& why) {
    if (fault_ == kDisabled && fault != kDisabled) return;  // disabled stays disabled until enabled
    if (fault_ != fault)
      NODELET_WARN("%s: fault: %s (%s); sending %s", getName().c_str(), fault_name(fault), why.c_str(),
                   fault_action_.c_str());
    fault_ = fault;
    fault_text_ = why;
    ramp_until_ = ros::WallTime();  // a ramp in progress ends
  }

  // With mutex_ held: good input again; after a watchdog gap (`gap`) the observer starts anew.
  void leave_fault(bool gap) {
    if (gap) begin_episode("a watchdog gap");
    start_ramp(std::string("input back after ") + fault_name(fault_));
    fault_ = kNone;
    fault_text_.clear();
  }

  void start_ramp(const std::string& why) {
    ramp_from_ = last_command_;
    if (ramp_time_ > 0) ramp_until_ = ros::WallTime::now() + ros::WallDuration(ramp_time_);
    NODELET_WARN("%s: %s: ramping from the fault's command to the policy's over %s", getName().c_str(), why.c_str(),
                 ramp_time_ > 0 ? seconds_text(ramp_time_).c_str() : "0 s (no ramp)");
  }

  // The command for the policy's `action`: the fault's when disabled, along the ramp after a fault.
  std::vector<double> commanded(const std::vector<double>& action) const {
    if (fault_ == kDisabled) return fault_command();
    const ros::WallTime now = ros::WallTime::now();
    if (ramp_until_.isZero() || now >= ramp_until_ || ramp_from_.size() != action.size()) return action;
    const double share = 1.0 - (ramp_until_ - now).toSec() / ramp_time_;  // 0 at the ramp's start, 1 at its end
    std::vector<double> command(action.size());
    for (std::size_t i = 0; i < action.size(); ++i) command[i] = ramp_from_[i] + share * (action[i] - ramp_from_[i]);
    return command;
  }

  // With mutex_ held: a new episode for the observer. On joint states it starts at the next one
  // (step 0 of the input's next episode); on observations at once.
  void begin_episode(const std::string& why) {
    if (joint_input_) {
      joint_input_->begin_episode();
    } else {
      policy_->begin_episode();
      answered_ = false;
    }
    NODELET_INFO("%s: %s: the observer (%s) starts a new episode", getName().c_str(), why.c_str(),
                 policy_->file().observer.c_str());
  }

  bool on_reset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    begin_episode("~reset");
    response.success = true;
    response.message = "the observer (" + policy_->file().observer + ") starts a new episode";
    return true;
  }

  bool on_enable(std_srvs::SetBool::Request& request, std_srvs::SetBool::Response& response) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!request.data && fault_ != kDisabled) {
      enter_fault(kDisabled, "~enable false");
    } else if (request.data && fault_ == kDisabled) {
      fault_ = kNone;
      fault_text_.clear();
      start_ramp("~enable true");
    }
    enabled_ = request.data;
    response.success = true;
    response.message = request.data ? "enabled" : "disabled: sending " + fault_action_;
    return true;
  }

  void publish_diagnostics(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::WallTime now = ros::WallTime::now();
    const double window = rate_window_start_.isZero() ? 0.0 : (now - rate_window_start_).toSec();
    const double rate = window > 0 ? (inputs_ - inputs_at_window_) / window : 0.0;
    rate_window_start_ = now;
    inputs_at_window_ = inputs_;
    diagnostic_msgs::DiagnosticStatus status;
    status.name = getName() + ": policy";
    status.hardware_id = policy_->file().task;
    const Fault fault = last_input_.isZero() && fault_ == kNone ? kNoInput : fault_;
    status.level = fault == kNone ? diagnostic_msgs::DiagnosticStatus::OK
                   : (fault == kNoInput || fault == kDisabled) ? diagnostic_msgs::DiagnosticStatus::WARN
                                                                : diagnostic_msgs::DiagnosticStatus::ERROR;
    status.message = fault == kNone ? "acting" : std::string(fault_name(fault)) + (fault_text_.empty() ? "" : ": " + fault_text_);
    const auto value = [&](const std::string& key, const std::string& text) {
      diagnostic_msgs::KeyValue kv;
      kv.key = key;
      kv.value = text;
      status.values.push_back(kv);
    };
    value("input rate (Hz)", std::to_string(rate));
    value("input age (s)", std::isnan(age_) ? "unknown" : std::to_string(age_));
    value("fault", fault_name(fault));
    value("fault action", fault_action_);
    value("enabled", enabled_ ? "true" : "false");
    value("observer", policy_->file().observer);
    diagnostic_msgs::DiagnosticArray::Ptr array(new diagnostic_msgs::DiagnosticArray);
    array->header.stamp = ros::Time::now();
    array->status.push_back(status);
    diagnostics_pub_.publish(array);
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
    if (torques.size() == last_command_.size()) last_command_ = torques;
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
  // Fail safe: the fault and its action, the ramp back, the input's age and rate.
  double max_age_ = 0, damp_gain_ = 0.1, ramp_time_ = 0.5;
  std::string fault_action_ = "zero";
  bool enabled_ = true;
  Fault fault_ = kNone;
  std::string fault_text_;
  std::vector<double> last_command_, ramp_from_, velocities_;
  ros::WallTime ramp_until_, rate_window_start_;
  double age_ = NAN;
  unsigned long inputs_ = 0, inputs_at_window_ = 0;
  ros::Publisher diagnostics_pub_;
  ros::ServiceServer reset_srv_, enable_srv_;
  ros::WallTimer diagnostics_timer_;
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
