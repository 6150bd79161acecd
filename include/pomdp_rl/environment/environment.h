// Environment: a task seen through a degradation chain, with optional accumulated reward.
// This is what an agent interacts with, in-process or (through the ROS adapters) over topics.
// It reports what the agent sees next to the truth: the degraded and the true observation,
// the learning reward and the original reward.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/environment/reward_accumulator.h"
#include "pomdp_rl/tasks/tasks.h"

namespace pomdp_rl {
namespace environment {

struct EnvironmentConfig {
  TaskConfig task;
  std::string variant = "mdp";      // degradation spec, see degradation_chain.h
  std::string reward = "original";  // "original", "avg:N", "sum:N"
  std::uint64_t seed = 0;           // the run seed
  std::string role = "train";       // stream-name prefix: "train" or "eval" (separate instance)
};

// "train" or "eval": the stream-name prefix of a role, as the in-process trainer uses them.
inline std::string role_of(bool evaluation) { return evaluation ? "eval" : "train"; }

struct Transition {
  std::vector<double> observation;       // degraded, what the agent sees (chain output size)
  std::vector<double> true_observation;  // the task's observation (obs_dim)
  double reward = 0.0;                   // the learning reward (accumulated if configured)
  double original_reward = 0.0;          // the task's v4 reward, used for evaluation
  std::vector<double> reward_terms;      // the original reward's terms, see TaskSpec
  bool terminated = false;
  bool truncated = false;
  bool unstable = false;
  int episode = 0;                       // counts resets, from 0
  int step = 0;                          // steps taken in this episode
};

// What the trainer interacts with: the in-process Environment below, or the ROS graph (the
// agent node's adapter), which must give the same transitions for the same seed.
class EnvironmentInterface {
 public:
  virtual ~EnvironmentInterface() = default;
  virtual const TaskSpec& task_spec() const = 0;
  // The layout of the observations the agent sees (after the degradation chain).
  virtual const ObservationLayout& observation_layout() const = 0;
  // Starts the next episode: fresh reset noise from the role's reset stream, stages and reward
  // window cleared. Returns the degraded first observation; last() holds the rest.
  virtual const std::vector<double>& reset() = 0;
  // One step; see Task::step for the action's contract.
  virtual const Transition& step(const std::vector<double>& action) = 0;
  virtual const Transition& last() const = 0;
  // Everything a checkpoint needs to go on exactly: every random stream (reset noise,
  // degradation stages), the episode counter and the episode in progress (simulation state,
  // stage and reward-window contents, the last transition). Bytes, read back by load_state.
  virtual std::string save_state() const = 0;
  virtual void load_state(const std::string& state) = 0;
};

class Environment : public EnvironmentInterface {
 public:
  explicit Environment(const EnvironmentConfig& config);

  const TaskSpec& task_spec() const override { return task_->spec(); }
  const ObservationLayout& observation_layout() const override { return chain_.output_layout(); }
  std::string variant() const { return chain_.spec(); }

  const std::vector<double>& reset() override;
  const Transition& step(const std::vector<double>& action) override;
  const Transition& last() const override { return last_; }

  std::string save_state() const override;
  void load_state(const std::string& state) override;

  MujocoTask& task() { return *task_; }
  const MujocoTask& task() const { return *task_; }
  DegradationChain& chain() { return chain_; }

 private:
  std::unique_ptr<MujocoTask> task_;
  DegradationChain chain_;
  RewardAccumulator accumulator_;
  RandomStream reset_stream_;
  Transition last_;
  int episodes_started_ = 0;
};

}  // namespace environment
}  // namespace pomdp_rl
