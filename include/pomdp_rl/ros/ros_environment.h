// The agent's side of the ROS graph: the core's EnvironmentInterface over topics, so that the
// core trainer runs unchanged on the graph. A reset calls sim/reset; a step publishes an Action
// on agent/action and waits for the answering Observation on agent/observation (after the
// degradation chain). One SimLink is shared by the training and the evaluation environment.
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <string>

#include "pomdp_rl/Observation.h"
#include "pomdp_rl/environment/environment.h"
#include "pomdp_rl/ros/single_publisher.h"

namespace pomdp_rl {
namespace ros_graph {

// The graph stopped (shutdown or unload) while the agent waited.
class GraphStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class SimLink {
 public:
  // Waits up to `timeout` seconds for the simulator's services and reads its spec; throws
  // std::runtime_error naming the service when it is not there. While waiting for an
  // observation it polls for `spin` before it sleeps (served_queue.h).
  SimLink(ros::NodeHandle nh, double timeout, std::chrono::microseconds spin, const std::atomic<bool>& stopping);
  // Offers agent/action and waits until the simulator listens to it and the degradation chain
  // delivers agent/observation (each stage connects only once its input is connected).
  // `observation_publisher`: the node that must publish agent/observation ("": the first one).
  void connect(const std::string& observation_publisher = "");

  const tasks::TaskSpec& task_spec() const { return spec_; }
  const std::string& reward_shaping() const { return reward_shaping_; }
  std::uint64_t seed() const { return seed_; }
  bool lockstep() const { return lockstep_; }

  std::uint32_t reset(bool evaluation);
  void send(bool evaluation, std::uint32_t episode, std::uint32_t step, const std::vector<double>& torques,
            const ros::Time& stamp);
  // The observation of (evaluation, episode, step), or in real time the first one of the role
  // after it; older ones are skipped. Throws std::runtime_error after the timeout.
  Observation::ConstPtr wait_for(bool evaluation, std::uint32_t episode, std::uint32_t step);
  // The simulation time of the last observation wait_for returned (the run's one clock).
  ros::Time latest_stamp() const { return latest_stamp_; }

 private:
  ros::NodeHandle nh_;
  ros::CallbackQueue queue_;  // served by the waiting thread itself
  SinglePublisher observation_publisher_{"agent/observation"};
  ros::Subscriber observation_sub_;
  ros::Publisher action_pub_;
  ros::ServiceClient reset_client_;
  std::deque<Observation::ConstPtr> arrived_;
  ros::Time latest_stamp_;
  tasks::TaskSpec spec_;
  std::string reward_shaping_;
  std::uint64_t seed_ = 0;
  bool lockstep_ = true;
  double timeout_;
  std::chrono::microseconds spin_;
  const std::atomic<bool>& stopping_;
};

class RosEnvironment : public environment::EnvironmentInterface {
 public:
  // `layout` is what the agent expects after the degradation chain (the variant's output).
  RosEnvironment(std::shared_ptr<SimLink> link, bool evaluation, base::ObservationLayout layout);

  const tasks::TaskSpec& task_spec() const override { return link_->task_spec(); }
  const base::ObservationLayout& observation_layout() const override { return layout_; }
  const std::vector<double>& reset() override;
  const environment::Transition& step(const std::vector<double>& action) override;
  const environment::Transition& last() const override { return last_; }
  // The graph's random streams live in sim_node and the nodelets: a ROS run does not resume.
  std::string save_state() const override { return "ros graph"; }
  void load_state(const std::string& state) override;

 private:
  void take(const Observation& message);

  std::shared_ptr<SimLink> link_;
  bool evaluation_;
  base::ObservationLayout layout_;
  environment::Transition last_;
  ros::Time stamp_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl
