#include "pomdp_rl/ros/simulator.h"

#include <cmath>
#include <utility>

namespace pomdp_rl {
namespace ros_graph {

using environment::role_of;

Simulator::Simulator(environment::EnvironmentConfig config, bool lockstep, int episodes, bool driven, Events events)
    : lockstep_(lockstep), episodes_(episodes), driven_(driven), events_(std::move(events)) {
  for (bool evaluation : {false, true}) {
    config.role = role_of(evaluation);
    instances_[evaluation].env = std::make_unique<environment::Environment>(config);
    instances_[evaluation].evaluation = evaluation;
  }
  latest_action_.assign(spec().action_size(), 0.0);
}

std::string Simulator::refused_torques(const std::vector<double>& torques, const std::string& field) const {
  const std::size_t size = spec().action_size();
  if (torques.size() != size)
    return field + " has " + std::to_string(torques.size()) + " values; " + spec().name + " takes " +
           std::to_string(size) + " (one per actuator, in the model's order)";
  for (std::size_t i = 0; i < torques.size(); ++i)
    if (!std::isfinite(torques[i])) return field + "[" + std::to_string(i) + "] is not finite";
  return "";
}

void Simulator::reset(bool evaluation) {
  if (!lockstep_) active_ = evaluation;
  start_episode(instances_[evaluation]);
}

std::string Simulator::act(bool evaluation, unsigned episode, unsigned step, const std::vector<double>& torques) {
  if (!lockstep_) {  // real time: the latest action is held until the next one, on the instance it is for
    latest_action_ = torques;
    // The agent acts on the episode it is in: back on the training instance after an evaluation,
    // which goes on from where it was (the trainer resumes its training episode without a reset).
    active_ = evaluation;
    return "";
  }
  Instance& instance = instances_[evaluation];
  const environment::Transition& last = instance.env->last();
  const std::string role = role_of(evaluation);
  if (!instance.awaiting_action)
    return "no " + role + " observation awaits an action (episode " + std::to_string(episode) + ", step " +
           std::to_string(step) + "); call sim/reset to start an episode";
  if (episode != static_cast<unsigned>(last.episode) || step != static_cast<unsigned>(last.step))
    return role + " action for episode " + std::to_string(episode) + " step " + std::to_string(step) +
           " answers no observation: the one awaiting an answer is episode " + std::to_string(last.episode) +
           " step " + std::to_string(last.step);
  advance(instance, torques);
  return "";
}

std::string Simulator::command(const std::vector<double>& torques) {
  if (!lockstep_) {
    latest_action_ = torques;
    return "";
  }
  Instance& instance = instances_[last_role_];  // the observation published last awaits this answer
  if (!instance.awaiting_action)
    return instance.started ? "command: no observation awaits an answer (the " + role_of(last_role_) + " episode " +
                                  std::to_string(instance.env->last().episode) +
                                  " has ended; call sim/reset to start one)"
                            : "command: no episode has started yet; call sim/reset to start one";
  advance(instance, torques);
  return "";
}

void Simulator::tick() {
  Instance& instance = instances_[active_];
  if (!instance.awaiting_action) {  // the episode ended (or none started yet): start the next
    start_episode(instance);
    return;
  }
  advance(instance, latest_action_);
}

void Simulator::start_driven() {
  active_ = driven_;
  start_episode(instances_[driven_]);
}

void Simulator::start_episode(Instance& instance) {
  instance.env->reset();
  sim_time_ += instance.env->task_spec().dt;  // a reset takes a tick, so no two stamps repeat
  instance.awaiting_action = true;
  instance.started = true;
  instance.episode_return = 0;
  publish(instance);
}

void Simulator::advance(Instance& instance, const std::vector<double>& torques) {
  const environment::Transition& t = instance.env->step(torques);
  sim_time_ += instance.env->task_spec().dt;
  instance.awaiting_action = !(t.terminated || t.truncated);
  instance.episode_return += t.original_reward;
  publish(instance);
  if (!instance.awaiting_action) episode_ended(instance);
}

// The episode's return to the listener; with self-driven episodes the next one, or the end after
// the last.
void Simulator::episode_ended(Instance& instance) {
  ++episodes_done_;
  returns_sum_ += instance.episode_return;
  if (events_.episode_ended) events_.episode_ended(*instance.env, instance.evaluation, instance.episode_return);
  if (episodes_ == 0 || instance.evaluation != driven_) return;
  if (episodes_done_ >= episodes_) {
    if (events_.finished) events_.finished(episodes_done_, returns_sum_ / episodes_done_);
    return;
  }
  if (lockstep_) start_episode(instance);  // real time starts it on its next tick
}

void Simulator::publish(Instance& instance) {
  last_role_ = instance.evaluation;
  if (events_.published) events_.published(*instance.env, instance.evaluation, sim_time_);
}

}  // namespace ros_graph
}  // namespace pomdp_rl
