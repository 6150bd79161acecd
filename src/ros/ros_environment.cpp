#include "pomdp_rl/ros/ros_environment.h"

#include "pomdp_rl/Action.h"
#include "pomdp_rl/Describe.h"
#include "pomdp_rl/Reset.h"
#include "pomdp_rl/ros/messages.h"
#include "pomdp_rl/ros/served_queue.h"
#include "pomdp_rl/ros/topic_setup.h"

namespace pomdp_rl {
namespace ros_graph {

SimLink::SimLink(ros::NodeHandle nh, double timeout, std::chrono::microseconds spin, const std::atomic<bool>& stopping)
    : nh_(nh), timeout_(timeout), spin_(spin), stopping_(stopping) {
  nh_.setCallbackQueue(&queue_);
  for (const char* service : {"sim/describe", "sim/reset"})
    if (!ros::service::waitForService(nh_.resolveName(service), ros::Duration(timeout)))
      throw std::runtime_error(std::string("the simulator's service ") + nh_.resolveName(service) +
                               " did not appear within " + seconds_text(timeout) + ": is sim_node running?");
  Describe describe;
  if (!ros::service::call(nh_.resolveName("sim/describe"), describe))
    throw std::runtime_error("sim/describe failed: the simulator did not start its task");
  const auto& r = describe.response;
  spec_.name = r.task;
  spec_.observation_layout = layout_of(r.entry_names, r.entry_kinds);
  spec_.action_low = r.action_low;
  spec_.action_high = r.action_high;
  spec_.reward_terms = r.reward_terms;
  spec_.timestep = r.timestep;
  spec_.frame_skip = r.frame_skip;
  spec_.dt = r.dt;
  spec_.max_episode_steps = r.max_episode_steps;
  reward_shaping_ = r.reward_shaping;
  seed_ = r.seed;
  lockstep_ = r.lockstep;
}

void SimLink::connect(const std::string& observation_publisher) {
  reset_client_ = nh_.serviceClient<Reset>("sim/reset", true);
  action_pub_ = set_up_topic([&] { return nh_.advertise<Action>("agent/action", 1000); });
  observation_publisher_ = SinglePublisher(
      nh_.resolveName("agent/observation"),
      observation_publisher.empty() ? "" : ros::names::resolve(nh_.getNamespace(), observation_publisher, false));
  const boost::function<void(const ros::MessageEvent<Observation const>&)> on_observation =
      [this](const ros::MessageEvent<Observation const>& event) {
        if (observation_publisher_.accept(event.getPublisherName())) arrived_.push_back(event.getMessage());
      };
  observation_sub_ = set_up_topic([&] {
    return nh_.subscribe<Observation>("agent/observation", 1000, on_observation, ros::VoidConstPtr(),
                                      ros::TransportHints().tcpNoDelay());
  });
  // Lockstep: the simulator's first observation must not be published before this end listens.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_);
  while (action_pub_.getNumSubscribers() == 0 || observation_sub_.getNumPublishers() == 0) {
    if (ros::WallTime::now() > deadline)
      throw std::runtime_error(std::string("no ") + (action_pub_.getNumSubscribers() == 0 ? "subscriber to agent/action"
                                                                                         : "publisher of agent/observation") +
                               " within " + seconds_text(timeout_) + ": is the degradation chain loaded?");
    if (stopping_ || !ros::ok()) throw GraphStopped("the graph stopped");
    ros::WallDuration(0.01).sleep();
  }
}

std::uint32_t SimLink::reset(bool evaluation) {
  Reset reset;
  reset.request.evaluation = evaluation;
  if (!reset_client_.call(reset))
    throw std::runtime_error("sim/reset failed: the simulator is gone (" + nh_.resolveName("sim/reset") + ")");
  return reset.response.episode;
}

void SimLink::send(bool evaluation, std::uint32_t episode, std::uint32_t step, const std::vector<double>& torques,
                   const ros::Time& stamp) {
  Action::Ptr action(new Action);
  action->header.stamp = stamp;
  action->evaluation = evaluation;
  action->episode = episode;
  action->step = step;
  action->torques = torques;
  action_pub_.publish(action);
}

Observation::ConstPtr SimLink::wait_for(bool evaluation, std::uint32_t episode, std::uint32_t step) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_);
  for (;;) {
    while (!arrived_.empty()) {
      Observation::ConstPtr m = arrived_.front();
      arrived_.pop_front();
      const bool match = m->evaluation == evaluation && m->episode == episode && m->step == step;
      const bool later = m->evaluation == evaluation && (m->episode > episode || (m->episode == episode && m->step > step));
      if (match || (!lockstep_ && later)) {
        latest_stamp_ = m->header.stamp;
        return m;
      }
      if (lockstep_)
        ROS_WARN("agent: ignored an observation nobody asked for (%s episode %u step %u; waiting for episode %u step %u)",
                 role_of(m->evaluation).c_str(), m->episode, m->step, episode, step);
    }
    if (stopping_ || !ros::ok()) throw GraphStopped("the graph stopped");
    if (ros::WallTime::now() > deadline)
      throw std::runtime_error("no " + role_of(evaluation) + " observation for episode " + std::to_string(episode) +
                               " step " + std::to_string(step) + " on agent/observation within " +
                               seconds_text(timeout_) + " (observation_timeout): is the simulator alive?");
    serve_arrivals(queue_, spin_, ros::WallDuration(0.05));
  }
}

RosEnvironment::RosEnvironment(std::shared_ptr<SimLink> link, bool evaluation, base::ObservationLayout layout)
    : link_(std::move(link)), evaluation_(evaluation), layout_(std::move(layout)) {}

void RosEnvironment::take(const Observation& m) {
  if (m.observation.size() != layout_.size())
    throw std::invalid_argument("agent/observation: " + std::to_string(m.observation.size()) + " entries where the " +
                                "variant gives " + std::to_string(layout_.size()) + " (a mismatched task or chain?)");
  last_.observation = m.observation;
  take_step_fields(m, last_);
  stamp_ = m.header.stamp;
}

const std::vector<double>& RosEnvironment::reset() {
  const std::uint32_t episode = link_->reset(evaluation_);
  Observation::ConstPtr m = link_->wait_for(evaluation_, episode, 0);
  const std::string mismatch = layout_mismatch(layout_, layout_of(m->entry_names, m->entry_kinds));
  if (!mismatch.empty())
    throw std::invalid_argument("agent/observation's layout is not the one the task and variant give: " + mismatch);
  take(*m);
  return last_.observation;
}

const environment::Transition& RosEnvironment::step(const std::vector<double>& action) {
  const auto episode = static_cast<std::uint32_t>(last_.episode), step = static_cast<std::uint32_t>(last_.step);
  link_->send(evaluation_, episode, step, action, stamp_);
  take(*link_->wait_for(evaluation_, episode, step + 1));
  return last_;
}

void RosEnvironment::load_state(const std::string&) {
  throw std::invalid_argument("resume: a run on the ROS graph does not resume (its random streams live in sim_node "
                              "and the nodelets); start it again, or train in-process with the train tool");
}

}  // namespace ros_graph
}  // namespace pomdp_rl
