// sim_node: the core's MuJoCo task as a ROS node. It keeps two task instances, as the in-process
// trainer does: "train" and "eval" (an evaluation episode runs on its own instance with its own
// reset stream while the training episode waits). Each publishes through sim/observation.
//
// Lockstep (default): every observation is answered by exactly one Action with the same
// (evaluation, episode, step); the simulation then advances exactly frame_skip physics steps and
// publishes the next observation. A malformed action (wrong length, NaN, another step) is
// rejected on sim/rejected and the simulation does not advance. A missing answer times out.
// Real-time: the training instance runs at its own rate with the latest action held.
//
// Commands also come as std_msgs/Float64MultiArray on `command` (the ros_control effort-group
// convention, what the Policy node publishes): one torque per actuator, in the model's actuator
// order, checked as an Action's torques are. A command carries no (episode, step): in lockstep it
// answers the observation that awaits an answer. With episodes:=N the simulator drives its own
// episodes (lockstep or real time) on the instance `evaluation` names: it resets the first once a
// command publisher and an observation subscriber are connected, resets again after each episode
// ends, logs each episode's original return and length, and after N episodes stops the graph
// with exit code 0. Every finished episode's return and length are logged in every mode.
//
// Also published, by RobotStatePublishing (robot_state_publishing.h): sim/joint_states (with the
// applied torques as effort), sim/odometry for a free root, /tf and /tf_static as the robot's
// URDF has them (publish_tf:=false leaves them to a robot_state_publisher), sim/markers and
// /clock, each only while someone subscribes.
#include <mujoco/mujoco.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_msgs/String.h>

#include <cmath>
#include <memory>
#include <mutex>

#include "pomdp_rl/Action.h"
#include "pomdp_rl/Describe.h"
#include "pomdp_rl/Observation.h"
#include "pomdp_rl/Reset.h"
#include "pomdp_rl/environment/environment.h"
#include "pomdp_rl/ros/graph_exit.h"
#include "pomdp_rl/ros/messages.h"
#include "pomdp_rl/ros/robot_state_publishing.h"
#include "pomdp_rl/ros/served_queue.h"
#include "pomdp_rl/ros/single_publisher.h"
#include "pomdp_rl/ros/topic_setup.h"
#include "pomdp_rl/robot/urdf.h"

namespace pomdp_rl {
namespace ros_graph {

class SimNodelet : public nodelet::Nodelet {
 public:
  ~SimNodelet() override {
    stop_if_unloaded_from_outside(getName());
    inbox_.stop();
  }

 private:
  // One task instance and where its episode stands.
  struct Instance {
    std::unique_ptr<environment::Environment> env;
    bool evaluation = false;
    bool awaiting_action = false;  // its last observation has not been answered yet
    bool started = false;          // it has been reset at least once
    double episode_return = 0;     // original reward so far in its episode
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    environment::EnvironmentConfig config;
    int seed = 0;
    pnh.param<std::string>("task", config.task.name, "hopper");
    pnh.param<std::string>("model_path", config.task.model_path, "");
    pnh.param<std::string>("reward", config.reward, "original");
    pnh.param("seed", seed, 0);
    pnh.param("lockstep", lockstep_, true);
    pnh.param("action_timeout", action_timeout_, 60.0);
    pnh.param("real_time_factor", real_time_factor_, 1.0);
    RobotStateOptions state_options;
    pnh.param("marker_rate", state_options.marker_rate, 30.0);
    pnh.param<std::string>("frame_id", frame_id_, "world");
    state_options.frame_id = frame_id_;
    pnh.param("publish_tf", state_options.publish_tf, true);
    pnh.param<std::string>("agent_node", agent_node_, "");
    if (!agent_node_.empty()) agent_node_ = ros::names::resolve(nh.getNamespace(), agent_node_, false);
    std::string command_topic;
    pnh.param<std::string>("command_topic", command_topic, "command");
    pnh.param("episodes", episodes_, 0);
    pnh.param("evaluation", driven_, false);
    int spin_us = 0;
    pnh.param("spin_us", spin_us, kDefaultSpinMicroseconds);
    robot::UrdfRobot urdf;
    try {
      if (seed < 0) throw std::invalid_argument("seed: " + std::to_string(seed) + "; allowed: an integer >= 0");
      if (action_timeout_ < 0) throw std::invalid_argument("action_timeout: must be >= 0 seconds (0: wait forever)");
      if (!(real_time_factor_ > 0)) throw std::invalid_argument("real_time_factor: must be > 0");
      if (spin_us < 0) throw std::invalid_argument("spin_us: " + std::to_string(spin_us) + "; allowed: an integer >= 0");
      if (episodes_ < 0)
        throw std::invalid_argument("episodes: " + std::to_string(episodes_) + "; allowed: 0 (sim/reset starts episodes) "
                                    "or the number of episodes the simulator runs itself");
      config.seed = static_cast<std::uint64_t>(seed);
      config.variant = "mdp";  // degradation happens downstream, in the nodelets
      for (bool evaluation : {false, true}) {
        config.role = role_of(evaluation);
        instances_[evaluation].env = std::make_unique<environment::Environment>(config);
        instances_[evaluation].evaluation = evaluation;
      }
      urdf = robot::urdf_of(instances_[0].env->task().model(), config.task.name);  // names a joint URDF lacks
    } catch (const std::exception& e) {
      NODELET_ERROR("sim: %s", e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    config_ = config;
    const tasks::TaskSpec& spec = instances_[0].env->task_spec();
    NODELET_INFO("sim: %s, %zu observations, %zu actions, dt %.4f s, %s, seed %d", spec.name.c_str(),
                 spec.observation_size(), spec.action_size(), spec.dt, lockstep_ ? "lockstep" : "real time", seed);

    observation_pub_ = set_up_topic([&] { return nh.advertise<Observation>("sim/observation", 1000); });
    rejected_pub_ = set_up_topic([&] { return nh.advertise<std_msgs::String>("sim/rejected", 100); });
    robot_state_ = std::make_unique<RobotStatePublishing>(nh, instances_[0].env->task().model(), std::move(urdf),
                                                          state_options);
    // Actions and resets, the lockstep input, are served one at a time by the inbox's own thread.
    ros::NodeHandle inbox_nh = nh;
    inbox_nh.setCallbackQueue(inbox_.get());
    action_publisher_ = std::make_unique<SinglePublisher>(nh.resolveName("agent/action"), agent_node_);
    action_sub_ = set_up_topic([&] {
      return inbox_nh.subscribe("agent/action", 1000, &SimNodelet::on_action, this, ros::TransportHints().tcpNoDelay());
    });
    // Commands: in lockstep each one answers an observation, so the topic has one publisher (in a
    // run with an agent, the agent alone steps the simulator: any /command is an intruder's); in
    // real time any number of nodes may command it and the latest command holds, as with an
    // effort controller (rostopic pub, then rqt, then a teleop node).
    if (lockstep_) command_publisher_ = std::make_unique<SinglePublisher>(nh.resolveName(command_topic), agent_node_);
    command_sub_ = set_up_topic([&] {
      return inbox_nh.subscribe(command_topic, 1000, &SimNodelet::on_command, this, ros::TransportHints().tcpNoDelay());
    });
    reset_srv_ = inbox_nh.advertiseService("sim/reset", &SimNodelet::on_reset, this);
    describe_srv_ = inbox_nh.advertiseService("sim/describe", &SimNodelet::on_describe, this);
    inbox_.start(std::chrono::microseconds(spin_us));
    if (episodes_ > 0) {
      NODELET_INFO("sim: %d %s episodes, started once %s has a publisher and sim/observation a subscriber",
                   episodes_, role_of(driven_).c_str(), nh.resolveName(command_topic).c_str());
      start_timer_ = nh.createWallTimer(ros::WallDuration(0.05), &SimNodelet::on_start, this);
    }
    if (lockstep_) {
      if (action_timeout_ > 0)
        watchdog_ = nh.createWallTimer(ros::WallDuration(std::min(1.0, action_timeout_ / 4)), &SimNodelet::on_watchdog, this);
    } else {
      latest_action_.assign(spec.action_size(), 0.0);
      // Self-driven or with an agent: from the first reset, once the graph is connected (an
      // observation published before the chain listens would be dropped); alone (commands from
      // outside): at once.
      real_time_timer_ = nh.createWallTimer(ros::WallDuration(spec.dt / real_time_factor_), &SimNodelet::on_real_time_tick, this,
                                            false, episodes_ == 0 && agent_node_.empty());
    }
  }

  // episodes:=N: the first episode starts once the driver can hear it and answer. In lockstep a
  // lost first observation would wait forever, and the simulator sees only the first node after
  // it (a stage, say) and the last (the command's publisher), so it also gives the nodes between
  // a second to connect.
  void on_start(const ros::WallTimerEvent&) {
    if (observation_pub_.getNumSubscribers() == 0 || command_sub_.getNumPublishers() == 0) {
      connected_since_ = ros::WallTime();
      return;
    }
    if (connected_since_.isZero()) connected_since_ = ros::WallTime::now();
    if ((ros::WallTime::now() - connected_since_).toSec() < 1.0) return;
    start_timer_.stop();
    std::lock_guard<std::mutex> lock(mutex_);
    Instance& instance = instances_[driven_];
    instance.env->reset();
    sim_time_ += instance.env->task_spec().dt;
    active_ = driven_;
    publish(instance);
    if (!lockstep_) real_time_timer_.start();
  }

  bool on_reset(ros::ServiceEvent<Reset::Request, Reset::Response>& event) {
    const Reset::Request& request = event.getRequest();
    Reset::Response& response = event.getResponse();
    // A reset changes the run: with ~agent_node only the run's agent (its node, or its nodelet
    // manager's) may call it; anyone else's call is refused and changes nothing.
    if (!agent_node_.empty() && event.getCallerName() != agent_node_) {
      NODELET_ERROR("sim: sim/reset refused from %s: only %s (the run's agent) resets this simulator",
                    event.getCallerName().c_str(), agent_node_.c_str());
      return false;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!instances_[0].env) return false;
    Instance& instance = instances_[request.evaluation];
    instance.env->reset();
    sim_time_ += instance.env->task_spec().dt;  // a reset takes a tick, so no two stamps repeat
    response.episode = instance.env->last().episode;
    if (!lockstep_) {
      active_ = request.evaluation;
      if (!real_time_timer_.hasStarted()) real_time_timer_.start();
    }
    publish(instance);
    return true;
  }

  bool on_describe(Describe::Request&, Describe::Response& response) {
    if (!instances_[0].env) return false;
    const tasks::TaskSpec& spec = instances_[0].env->task_spec();
    Observation layout;
    set_layout(spec.observation_layout, layout);
    response.task = spec.name;
    response.entry_names = layout.entry_names;
    response.entry_kinds = layout.entry_kinds;
    response.action_low = spec.action_low;
    response.action_high = spec.action_high;
    response.reward_terms = spec.reward_terms;
    response.timestep = spec.timestep;
    response.frame_skip = spec.frame_skip;
    response.dt = spec.dt;
    response.max_episode_steps = spec.max_episode_steps;
    response.reward_shaping = config_.reward;
    response.seed = config_.seed;
    response.lockstep = lockstep_;
    return true;
  }

  void reject(const std::string& why) {
    NODELET_ERROR("sim: action rejected, %s: %s",
                  lockstep_ ? "the simulation does not advance" : "the previous command is held", why.c_str());
    std_msgs::String message;
    message.data = why;
    rejected_pub_.publish(message);
  }

  void on_action(const ros::MessageEvent<Action const>& event) {
    if (!action_publisher_->accept(event.getPublisherName())) return;
    const Action::ConstPtr& action = event.getMessage();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!instances_[0].env) return;
    Instance& instance = instances_[action->evaluation];
    const environment::Transition& last = instance.env->last();
    const std::string role = role_of(action->evaluation);
    const std::string refused = refused_torques(action->torques, "torques");
    if (!refused.empty()) {
      reject(refused);
      return;
    }
    if (!lockstep_) {  // real time: the latest action is held until the next one, on the instance it is for
      latest_action_ = action->torques;
      // The agent acts on the episode it is in: back on the training instance after an evaluation,
      // which goes on from where it was (the trainer resumes its training episode without a reset).
      active_ = action->evaluation;
      return;
    }
    if (!instance.awaiting_action) {
      reject("no " + role + " observation awaits an action (episode " + std::to_string(action->episode) + ", step " +
             std::to_string(action->step) + "); call sim/reset to start an episode");
      return;
    }
    if (action->episode != static_cast<unsigned>(last.episode) || action->step != static_cast<unsigned>(last.step)) {
      reject(role + " action for episode " + std::to_string(action->episode) + " step " + std::to_string(action->step) +
             " answers no observation: the one awaiting an answer is episode " + std::to_string(last.episode) +
             " step " + std::to_string(last.step));
      return;
    }
    advance(instance, action->torques);
  }

  // Torques of the length the model takes, all finite; or why not (the `field` named).
  std::string refused_torques(const std::vector<double>& torques, const std::string& field) const {
    if (torques.size() != latest_size())
      return field + " has " + std::to_string(torques.size()) + " values; " + config_.task.name + " takes " +
             std::to_string(latest_size()) + " (one per actuator, in the model's order)";
    for (std::size_t i = 0; i < torques.size(); ++i)
      if (!std::isfinite(torques[i])) return field + "[" + std::to_string(i) + "] is not finite";
    return "";
  }

  void on_command(const ros::MessageEvent<std_msgs::Float64MultiArray const>& event) {
    if (command_publisher_ && !command_publisher_->accept(event.getPublisherName())) return;
    const std::vector<double>& torques = event.getMessage()->data;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!instances_[0].env) return;
    const std::string refused = refused_torques(torques, "command data");
    if (!refused.empty()) {
      reject(refused);
      return;
    }
    warn_if_clipped(torques);
    if (!lockstep_) {
      latest_action_ = torques;
      return;
    }
    Instance& instance = instances_[last_role_];  // the observation published last awaits this answer
    if (!instance.awaiting_action) {
      reject(instance.started ? "command: no observation awaits an answer (the " + role_of(last_role_) + " episode " +
                                    std::to_string(instance.env->last().episode) +
                                    " has ended; call sim/reset to start one)"
                              : "command: no episode has started yet; call sim/reset to start one");
      return;
    }
    advance(instance, torques);
  }

  // A command is an effort a person or a controller chose: one outside an actuator's control
  // range is clamped to it (as MuJoCo clamps ctrl), and said, at most every 5 s.
  void warn_if_clipped(const std::vector<double>& torques) const {
    const auto& spec = instances_[0].env->task_spec();
    for (std::size_t i = 0; i < torques.size(); ++i)
      if (torques[i] < spec.action_low[i] || torques[i] > spec.action_high[i]) {
        NODELET_WARN_THROTTLE(5.0, "sim: command data[%zu] = %g is outside its control range [%g, %g]: clipped to it",
                              i, torques[i], spec.action_low[i], spec.action_high[i]);
        return;
      }
  }

  void advance(Instance& instance, const std::vector<double>& torques) {
    const environment::Transition& t = instance.env->step(torques);
    sim_time_ += instance.env->task_spec().dt;
    instance.awaiting_action = !(t.terminated || t.truncated);
    instance.episode_return += t.original_reward;
    publish(instance);
    if (!instance.awaiting_action) episode_ended(instance);
  }

  // Logs the episode's return; with episodes:=N starts the next one, or stops after the last.
  void episode_ended(Instance& instance) {
    const environment::Transition& t = instance.env->last();
    ++episodes_done_;
    returns_sum_ += instance.episode_return;
    NODELET_INFO("sim: %s episode %d: return %.9g, length %d%s", role_of(instance.evaluation).c_str(), t.episode,
                 instance.episode_return, t.step, t.terminated ? " (terminated)" : " (truncated)");
    if (episodes_ == 0 || instance.evaluation != driven_) return;
    if (episodes_done_ >= episodes_) {
      NODELET_INFO("sim: %d episodes done: mean return %.9g", episodes_done_, returns_sum_ / episodes_done_);
      real_time_timer_.stop();
      exit_graph(kGraphOk);
      return;
    }
    if (lockstep_) {  // real time resets on its next tick
      instance.env->reset();
      sim_time_ += instance.env->task_spec().dt;
      publish(instance);
    }
  }

  void on_real_time_tick(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    Instance& instance = instances_[active_];
    if (!instance.awaiting_action) {  // the episode ended (or none started yet): start the next
      instance.env->reset();
      sim_time_ += instance.env->task_spec().dt;
      publish(instance);
      return;
    }
    advance(instance, latest_action_);
  }

  void on_watchdog(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!instances_[0].awaiting_action && !instances_[1].awaiting_action) return;
    const double waited = (ros::WallTime::now() - last_publish_).toSec();
    if (waited <= action_timeout_) return;
    const environment::Transition& last = instances_[last_role_].env->last();
    NODELET_ERROR("sim: no action on agent/action (nor command on %s) for the %s observation of episode %d step %d "
                  "within %.1f s (action_timeout); is the agent running?",
                  command_sub_.getTopic().c_str(), role_of(last_role_).c_str(), last.episode, last.step, action_timeout_);
    exit_graph(kGraphFailed);
  }

  std::size_t latest_size() const { return instances_[0].env->task_spec().action_size(); }

  void publish(Instance& instance) {
    const environment::Transition& t = instance.env->last();
    if (t.step == 0) {
      instance.awaiting_action = true;
      instance.started = true;
      instance.episode_return = 0;
    }
    const ros::Time stamp(sim_time_);
    Observation::Ptr message(new Observation);
    message->header.stamp = stamp;
    message->header.frame_id = frame_id_;
    set_step_fields(t, *message);
    message->evaluation = instance.evaluation;
    message->observation = t.true_observation;
    if (layout_cache_.entry_names.empty()) set_layout(instance.env->task_spec().observation_layout, layout_cache_);
    message->entry_names = layout_cache_.entry_names;
    message->entry_kinds = layout_cache_.entry_kinds;
    last_publish_ = ros::WallTime::now();
    last_role_ = instance.evaluation;
    observation_pub_.publish(message);
    robot_state_->publish(instance.env->task().model(), instance.env->task().data(), stamp);
  }

  environment::EnvironmentConfig config_;
  Instance instances_[2];  // [0] train, [1] eval
  std::mutex mutex_;       // actions, resets and timers may arrive on several threads
  bool lockstep_ = true;
  double action_timeout_ = 60, real_time_factor_ = 1;
  std::string frame_id_;
  double sim_time_ = 0;
  bool active_ = false;     // real time: the instance the timer steps
  bool last_role_ = false;  // the role of the last published observation
  std::vector<double> latest_action_;
  Observation layout_cache_;
  ros::WallTime last_publish_;
  ros::Publisher observation_pub_, rejected_pub_;
  std::unique_ptr<RobotStatePublishing> robot_state_;  // joint states, odometry, tf, markers, clock
  std::string agent_node_;  // the run's agent: the only caller of sim/reset and publisher of agent/action; "": anyone
  ServedQueue inbox_;  // before the subscriptions on it, which must go first
  std::unique_ptr<SinglePublisher> action_publisher_, command_publisher_;  // used by the inbox's thread only
  ros::Subscriber action_sub_, command_sub_;
  ros::ServiceServer reset_srv_, describe_srv_;
  ros::WallTimer watchdog_, real_time_timer_, start_timer_;
  int episodes_ = 0;      // episodes:=N, the simulator's own episodes; 0: sim/reset starts them
  bool driven_ = false;   // with episodes:=N, the instance they run on (evaluation)
  int episodes_done_ = 0;
  ros::WallTime connected_since_;  // when on_start first saw both ends connected
  double returns_sum_ = 0;
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::SimNodelet, nodelet::Nodelet)
