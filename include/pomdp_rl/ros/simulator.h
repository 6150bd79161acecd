// The simulator node's rules, without ROS (the nodelet, sim_nodelet.cpp, wires them to topics,
// services and timers, and serialises the calls). Two task instances, "train" and "eval", as the
// in-process trainer keeps them, on one simulation clock: every tick (a step or a reset) advances
// it by the task's dt, so that no two published observations share a stamp.
//
// The modes:
// - lockstep: each published observation awaits exactly one answer. An action answers the
//   observation of its (evaluation, episode, step), a command the observation published last; an
//   answer to no awaiting observation is refused with the reason, and nothing advances.
// - real time: the latest action or command is held, and each tick() advances the instance the
//   agent last acted on (or reset), starting its next episode once the last one has ended.
// - self-driven episodes (episodes > 0, lockstep or real time): start_driven() resets the
//   `driven` instance, each of its episodes is followed by the next, and after the last one
//   Events::finished is called.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/environment/environment.h"

namespace pomdp_rl {
namespace ros_graph {

class Simulator {
 public:
  struct Events {
    // An observation to publish: env.last() of the instance, at simulation time sim_time.
    std::function<void(const environment::Environment& env, bool evaluation, double sim_time)> published;
    // An episode ended (env.last() is its last transition), its original return.
    std::function<void(const environment::Environment& env, bool evaluation, double episode_return)> episode_ended;
    // The self-driven episodes are done: how many episodes ended in all, their mean return.
    std::function<void(int episodes, double mean_return)> finished;
  };

  // Throws std::invalid_argument (naming the field) for a config the environment refuses.
  Simulator(environment::EnvironmentConfig config, bool lockstep, int episodes, bool driven, Events events);

  const environment::Environment& instance(bool evaluation) const { return *instances_[evaluation].env; }
  const tasks::TaskSpec& spec() const { return instances_[0].env->task_spec(); }
  bool lockstep() const { return lockstep_; }

  // Why these torques are refused (one per actuator, all finite; `field` names them), or "".
  // The calls below take torques that passed this check.
  std::string refused_torques(const std::vector<double>& torques, const std::string& field) const;

  // Starts an episode on the instance (sim/reset); in real time the clock then steps it.
  void reset(bool evaluation);
  // An action for the observation of (evaluation, episode, step): "" when taken, or why refused.
  std::string act(bool evaluation, unsigned episode, unsigned step, const std::vector<double>& torques);
  // A command (no episode or step of its own): "" when taken, or why refused.
  std::string command(const std::vector<double>& torques);
  // Real time: one tick of the clock on the instance the agent is on.
  void tick();
  // Self-driven episodes: the first episode.
  void start_driven();

  // Lockstep: whether an observation of either instance awaits its answer.
  bool awaiting_action() const { return instances_[0].awaiting_action || instances_[1].awaiting_action; }
  // The role of the observation published last.
  bool last_role() const { return last_role_; }

 private:
  struct Instance {
    std::unique_ptr<environment::Environment> env;
    bool evaluation = false;
    bool awaiting_action = false;  // its last observation has not been answered yet
    bool started = false;          // it has been reset at least once
    double episode_return = 0;     // original reward so far in its episode
  };

  void start_episode(Instance& instance);
  void advance(Instance& instance, const std::vector<double>& torques);
  void episode_ended(Instance& instance);
  void publish(Instance& instance);

  Instance instances_[2];  // [0] train, [1] eval
  bool lockstep_ = true;
  int episodes_ = 0;     // the self-driven episodes; 0: reset() starts each
  bool driven_ = false;  // with episodes > 0, the instance they run on (evaluation)
  Events events_;
  double sim_time_ = 0;
  bool active_ = false;     // real time: the instance the clock steps
  bool last_role_ = false;  // the role of the last published observation
  std::vector<double> latest_action_;  // real time: held until the next action or command
  int episodes_done_ = 0;
  double returns_sum_ = 0;
};

}  // namespace ros_graph
}  // namespace pomdp_rl
