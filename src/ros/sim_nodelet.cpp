// sim_node: the core's MuJoCo task as a ROS node. Its rules (two task instances, "train" and
// "eval", on one simulation clock; lockstep, real time and self-driven episodes) are the
// Simulator's (simulator.h); this nodelet wires them to ROS and serialises the calls.
//
// Lockstep (default): every observation on sim/observation is answered by exactly one Action on
// agent/action with the same (evaluation, episode, step); the simulation then advances exactly
// frame_skip physics steps and publishes the next observation. A refused action (wrong length,
// NaN, another step) is said on sim/rejected and the simulation does not advance. A missing answer
// times out (action_timeout). Real time (lockstep:=false): the clock ticks at dt /
// real_time_factor with the latest action held.
//
// Commands also come as std_msgs/Float64MultiArray on `command` (the ros_control effort-group
// convention, what the Policy node publishes): one torque per actuator, in the model's actuator
// order, checked as an Action's torques are. With episodes:=N the simulator drives its own
// episodes on the instance `evaluation` names, from once a command publisher and an observation
// subscriber are connected; after N episodes it stops the graph with exit code 0. Every finished
// episode's original return and length are logged in every mode.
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
#include "pomdp_rl/ros/simulator.h"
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
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    environment::EnvironmentConfig config;
    int seed = 0, episodes = 0;
    bool lockstep = true, driven = false;
    pnh.param<std::string>("task", config.task.name, "hopper");
    pnh.param<std::string>("model_path", config.task.model_path, "");
    pnh.param<std::string>("reward", config.reward, "original");
    pnh.param("seed", seed, 0);
    pnh.param("lockstep", lockstep, true);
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
    pnh.param("episodes", episodes, 0);
    pnh.param("evaluation", driven, false);
    int spin_us = 0;
    pnh.param("spin_us", spin_us, kDefaultSpinMicroseconds);
    robot::UrdfRobot urdf;
    try {
      if (seed < 0) throw std::invalid_argument("seed: " + std::to_string(seed) + "; allowed: an integer >= 0");
      if (action_timeout_ < 0) throw std::invalid_argument("action_timeout: must be >= 0 seconds (0: wait forever)");
      if (!(real_time_factor_ > 0)) throw std::invalid_argument("real_time_factor: must be > 0");
      if (spin_us < 0) throw std::invalid_argument("spin_us: " + std::to_string(spin_us) + "; allowed: an integer >= 0");
      if (episodes < 0)
        throw std::invalid_argument("episodes: " + std::to_string(episodes) + "; allowed: 0 (sim/reset starts episodes) "
                                    "or the number of episodes the simulator runs itself");
      config.seed = static_cast<std::uint64_t>(seed);
      config.variant = "mdp";  // degradation happens downstream, in the nodelets
      Simulator::Events events;
      events.published = [this](const environment::Environment& env, bool evaluation, double sim_time) {
        publish(env, evaluation, sim_time);
      };
      events.episode_ended = [this](const environment::Environment& env, bool evaluation, double episode_return) {
        const environment::Transition& t = env.last();
        NODELET_INFO("sim: %s episode %d: return %.9g, length %d%s", role_of(evaluation).c_str(), t.episode,
                     episode_return, t.step, t.terminated ? " (terminated)" : " (truncated)");
      };
      events.finished = [this](int episodes_done, double mean_return) {
        NODELET_INFO("sim: %d episodes done: mean return %.9g", episodes_done, mean_return);
        real_time_timer_.stop();
        exit_graph(kGraphOk);
      };
      sim_ = std::make_unique<Simulator>(config, lockstep, episodes, driven, std::move(events));
      urdf = robot::urdf_of(sim_->instance(false).task().model(), config.task.name);  // names a joint URDF lacks
    } catch (const std::exception& e) {
      NODELET_ERROR("sim: %s", e.what());
      sim_.reset();
      exit_graph(kGraphBadInput);
      return;
    }
    config_ = config;
    const tasks::TaskSpec& spec = sim_->spec();
    NODELET_INFO("sim: %s, %zu observations, %zu actions, dt %.4f s, %s, seed %d", spec.name.c_str(),
                 spec.observation_size(), spec.action_size(), spec.dt, lockstep ? "lockstep" : "real time", seed);

    observation_pub_ = set_up_topic([&] { return nh.advertise<Observation>("sim/observation", 1000); });
    rejected_pub_ = set_up_topic([&] { return nh.advertise<std_msgs::String>("sim/rejected", 100); });
    robot_state_ = std::make_unique<RobotStatePublishing>(nh, sim_->instance(false).task().model(), std::move(urdf),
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
    if (lockstep) command_publisher_ = std::make_unique<SinglePublisher>(nh.resolveName(command_topic), agent_node_);
    command_sub_ = set_up_topic([&] {
      return inbox_nh.subscribe(command_topic, 1000, &SimNodelet::on_command, this, ros::TransportHints().tcpNoDelay());
    });
    reset_srv_ = inbox_nh.advertiseService("sim/reset", &SimNodelet::on_reset, this);
    describe_srv_ = inbox_nh.advertiseService("sim/describe", &SimNodelet::on_describe, this);
    inbox_.start(std::chrono::microseconds(spin_us));
    if (episodes > 0) {
      NODELET_INFO("sim: %d %s episodes, started once %s has a publisher and sim/observation a subscriber",
                   episodes, role_of(driven).c_str(), nh.resolveName(command_topic).c_str());
      start_timer_ = nh.createWallTimer(ros::WallDuration(0.05), &SimNodelet::on_start, this);
    }
    if (lockstep) {
      if (action_timeout_ > 0)
        watchdog_ = nh.createWallTimer(ros::WallDuration(std::min(1.0, action_timeout_ / 4)), &SimNodelet::on_watchdog, this);
    } else {
      // Self-driven or with an agent: from the first reset, once the graph is connected (an
      // observation published before the chain listens would be dropped); alone (commands from
      // outside): at once.
      real_time_timer_ = nh.createWallTimer(ros::WallDuration(spec.dt / real_time_factor_), &SimNodelet::on_real_time_tick, this,
                                            false, episodes == 0 && agent_node_.empty());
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
    sim_->start_driven();
    if (!sim_->lockstep()) real_time_timer_.start();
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
    if (!sim_) return false;
    sim_->reset(request.evaluation);
    response.episode = sim_->instance(request.evaluation).last().episode;
    if (!sim_->lockstep() && !real_time_timer_.hasStarted()) real_time_timer_.start();
    return true;
  }

  bool on_describe(Describe::Request&, Describe::Response& response) {
    if (!sim_) return false;
    const tasks::TaskSpec& spec = sim_->spec();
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
    response.lockstep = sim_->lockstep();
    return true;
  }

  void reject(const std::string& why) {
    NODELET_ERROR("sim: action rejected, %s: %s",
                  sim_->lockstep() ? "the simulation does not advance" : "the previous command is held", why.c_str());
    std_msgs::String message;
    message.data = why;
    rejected_pub_.publish(message);
  }

  void on_action(const ros::MessageEvent<Action const>& event) {
    if (!action_publisher_->accept(event.getPublisherName())) return;
    const Action::ConstPtr& action = event.getMessage();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!sim_) return;
    std::string refused = sim_->refused_torques(action->torques, "torques");
    if (refused.empty()) refused = sim_->act(action->evaluation, action->episode, action->step, action->torques);
    if (!refused.empty()) reject(refused);
  }

  void on_command(const ros::MessageEvent<std_msgs::Float64MultiArray const>& event) {
    if (command_publisher_ && !command_publisher_->accept(event.getPublisherName())) return;
    const std::vector<double>& torques = event.getMessage()->data;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!sim_) return;
    std::string refused = sim_->refused_torques(torques, "command data");
    if (refused.empty()) {
      warn_if_clipped(torques);
      refused = sim_->command(torques);
    }
    if (!refused.empty()) reject(refused);
  }

  // A command is an effort a person or a controller chose: one outside an actuator's control
  // range is clamped to it (as MuJoCo clamps ctrl), and said, at most every 5 s.
  void warn_if_clipped(const std::vector<double>& torques) const {
    const auto& spec = sim_->spec();
    for (std::size_t i = 0; i < torques.size(); ++i)
      if (torques[i] < spec.action_low[i] || torques[i] > spec.action_high[i]) {
        NODELET_WARN_THROTTLE(5.0, "sim: command data[%zu] = %g is outside its control range [%g, %g]: clipped to it",
                              i, torques[i], spec.action_low[i], spec.action_high[i]);
        return;
      }
  }

  void on_real_time_tick(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    sim_->tick();
  }

  void on_watchdog(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!sim_->awaiting_action()) return;
    const double waited = (ros::WallTime::now() - last_publish_).toSec();
    if (waited <= action_timeout_) return;
    const bool role = sim_->last_role();
    const environment::Transition& last = sim_->instance(role).last();
    NODELET_ERROR("sim: no action on agent/action (nor command on %s) for the %s observation of episode %d step %d "
                  "within %.1f s (action_timeout); is the agent running?",
                  command_sub_.getTopic().c_str(), role_of(role).c_str(), last.episode, last.step, action_timeout_);
    exit_graph(kGraphFailed);
  }

  // Called by the simulator (under mutex_) for each observation it publishes.
  void publish(const environment::Environment& env, bool evaluation, double sim_time) {
    const environment::Transition& t = env.last();
    const ros::Time stamp(sim_time);
    Observation::Ptr message(new Observation);
    message->header.stamp = stamp;
    message->header.frame_id = frame_id_;
    set_step_fields(t, *message);
    message->evaluation = evaluation;
    message->observation = t.true_observation;
    if (layout_cache_.entry_names.empty()) set_layout(env.task_spec().observation_layout, layout_cache_);
    message->entry_names = layout_cache_.entry_names;
    message->entry_kinds = layout_cache_.entry_kinds;
    last_publish_ = ros::WallTime::now();
    observation_pub_.publish(message);
    robot_state_->publish(env.task().model(), env.task().data(), stamp);
  }

  environment::EnvironmentConfig config_;
  std::unique_ptr<Simulator> sim_;  // null after bad input
  std::mutex mutex_;                // actions, resets and timers may arrive on several threads
  double action_timeout_ = 60, real_time_factor_ = 1;
  std::string frame_id_;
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
  ros::WallTime connected_since_;  // when on_start first saw both ends connected
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::SimNodelet, nodelet::Nodelet)
