// The Task interface: a simulated robot with the Gymnasium v4 episode semantics.
// A task's spec is immutable; its state changes only through reset() and step().
#pragma once

#include "pomdp_rl/base/layers.h"

#include <string>
#include <vector>

#include "pomdp_rl/base/observation_layout.h"
#include "pomdp_rl/base/random.h"

namespace pomdp_rl {
namespace tasks {

struct TaskSpec {
  std::string name;                       // "hopper", ...
  ObservationLayout observation_layout;   // (obs_dim)
  std::vector<double> action_low;         // (act_dim) the actuators' ctrlrange
  std::vector<double> action_high;        // (act_dim)
  std::vector<std::string> reward_terms;  // names of StepResult::reward_terms, in order
  double timestep = 0.0;                  // physics step, seconds
  int frame_skip = 1;                     // physics steps per task step
  double dt = 0.0;                        // timestep * frame_skip
  int max_episode_steps = 1000;           // truncation limit

  std::size_t observation_size() const { return observation_layout.size(); }
  std::size_t action_size() const { return action_low.size(); }
};

struct StepResult {
  std::vector<double> observation;   // (obs_dim) always finite
  double reward = 0.0;               // the task's v4 reward
  std::vector<double> reward_terms;  // values of spec().reward_terms (signed: reward = sum)
  bool terminated = false;           // a terminal state: no bootstrapping past it
  bool truncated = false;            // the episode hit max_episode_steps
  bool unstable = false;             // the simulation diverged; the episode ended (terminated)
};

class Task {
 public:
  virtual ~Task() = default;

  virtual const TaskSpec& spec() const = 0;

  // Starts an episode with fresh reset noise drawn from `rng`; returns the first observation.
  virtual const std::vector<double>& reset(RandomStream& rng) = 0;

  // Applies `action` (act_dim finite values, clipped to the action bounds for the physics; the
  // control cost is charged on the action as sent, as Gymnasium v4 does) for frame_skip
  // physics steps. Throws std::invalid_argument on a wrong length or a non-finite value,
  // before touching the simulation. The result stays valid until the next call.
  virtual const StepResult& step(const std::vector<double>& action) = 0;

  // Steps taken in the current episode.
  virtual int episode_step() const = 0;
};

}  // namespace tasks
}  // namespace pomdp_rl
