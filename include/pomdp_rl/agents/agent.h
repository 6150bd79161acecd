// The Agent interface that the trainer (in-process) and the ROS agent node drive, and the shape
// an agent is built for.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/learning/policy_input.h"
#include "pomdp_rl/learning/replay_buffer.h"

namespace pomdp_rl {
namespace agents {

using Metrics = std::map<std::string, double>;

// The observation and action sizes and bounds an agent is built for.
struct AgentShape {
  int obs_dim = 0;
  int act_dim = 0;
  std::vector<double> action_low, action_high;  // (act_dim)
};

class Agent {
 public:
  virtual ~Agent() = default;

  // An action within the bounds for `observation`, exploring unless `deterministic`.
  // `history` holds the episode's earlier pairs (agents without memory ignore it).
  virtual std::vector<double> act(const std::vector<double>& observation,
                                  const EpisodeHistory& history, bool deterministic) = 0;
  // Records one training transition.
  virtual void observe(const Experience& experience) = 0;
  // How many steps the loop takes uniformly random actions for before asking act().
  virtual long random_steps() const { return 0; }
  // Whether the loop should call update() now, `steps` environment steps into training.
  virtual bool update_due(long steps) const = 0;
  // Learns from what it has observed; returns losses and diagnostics (non-finite: a fault).
  virtual Metrics update() = 0;
  // The names of the metrics update() returns, in a fixed order (progress.csv's columns).
  virtual std::vector<std::string> metric_names() const = 0;
  // The history length the agent conditions on (0: none).
  virtual int history_length() const { return 0; }

  // Everything needed to continue exactly: networks, optimisers, replay, random streams.
  // `previous` is the folder of the last checkpoint this agent saved (or ""): what has not
  // changed since (the older part of a replay) is linked from there instead of written again.
  virtual void save(const std::string& directory, const std::string& previous) const = 0;
  virtual void load(const std::string& directory) = 0;
};

// Checks of config fields, for the configs' validate(): each throws std::invalid_argument
// naming the field and the value it got.
void require_positive(const std::string& field, double value);            // finite and > 0
void require_at_least(const std::string& field, long value, long least);  // >= least
void require_unit_interval(const std::string& field, double value);       // in [0, 1]
void require_in_range(const std::string& field, double value, double low, double high);  // in [low, high]
void require_layers(const std::vector<int>& hidden);                      // at least one, each >= 1 unit

}  // namespace agents
}  // namespace pomdp_rl
