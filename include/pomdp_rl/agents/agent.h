// The Agent interface that the trainer (in-process) and the ROS agent node drive, and what the
// agents share: the inputs of a policy with memory, checkpoint helpers.
#pragma once

#include <torch/torch.h>

#include <deque>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/learning/replay_buffer.h"

namespace pomdp_rl {
namespace core {

using Metrics = std::map<std::string, double>;

// The (observation, action) pairs of the ongoing episode, the newest last, at most `length`.
class EpisodeHistory {
 public:
  explicit EpisodeHistory(int length = 0) : length_(length) {}
  void clear() { pairs_.clear(); }
  void push(const std::vector<double>& observation, const std::vector<double>& action);
  int length() const { return length_; }
  const std::deque<std::pair<std::vector<double>, std::vector<double>>>& pairs() const { return pairs_; }

 private:
  int length_;
  std::deque<std::pair<std::vector<double>, std::vector<double>>> pairs_;
};

// What a policy or critic conditions on: the observation and, for agents with memory, the
// preceding (observation, action) pairs of its episode, oldest first, zero-padded at the end.
struct PolicyInput {
  torch::Tensor observation;          // (B x obs_dim)
  torch::Tensor history_observation;  // (B x H x obs_dim), undefined without memory
  torch::Tensor history_action;       // (B x H x act_dim)
  torch::Tensor history_length;       // (B) int64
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

// Prepares this process to run one training: one thread for torch and OpenBLAS (parallel runs
// are separate processes; a thread pool slows small updates down), and a malloc that keeps the
// tensors' buffers instead of returning them to the kernel after every update (each fresh
// mmap costs page faults and zeroing).
void configure_training_process();

// Builds the PolicyInput of one observation (and its history, when `history_length` > 0).
PolicyInput single_input(const std::vector<double>& observation, const EpisodeHistory& history,
                         int obs_dim, int act_dim);

// target <- polyak * target + (1 - polyak) * source, over parameters gathered into flat buffers
// of the same order (gather_into, FlatAdam::values): two passes instead of two per tensor.
void polyak_update(torch::Tensor& target, const torch::Tensor& source, double polyak);
// The parameters of a, then those of b (twin critics, optimised and averaged together).
std::vector<torch::Tensor> joined_parameters(const torch::nn::Module& a, const torch::nn::Module& b);
// target <- source, parameter by parameter.
void copy_parameters(torch::nn::Module& target, const torch::nn::Module& source);

// Checkpoint pieces.
void save_module(const torch::nn::Module& module, const std::string& path);
// Loads the saved values into the module's own parameter and buffer tensors (by name, sizes
// checked), so that views of them (flat buffers of optimisers and targets) stay valid.
void load_module(torch::nn::Module& module, const std::string& path);
template <typename Optimizer>
void save_optimizer(const Optimizer& optimizer, const std::string& path) {
  torch::serialize::OutputArchive archive;
  optimizer.save(archive);
  archive.save_to(path);
}
template <typename Optimizer>
void load_optimizer(Optimizer& optimizer, const std::string& path) {
  torch::serialize::InputArchive archive;
  archive.load_from(path);
  optimizer.load(archive);
}
void save_text(const std::string& text, const std::string& path);
std::string load_text(const std::string& path);
void save_generator(const at::Generator& generator, const std::string& path);
void load_generator(at::Generator& generator, const std::string& path);

}  // namespace core
}  // namespace pomdp_rl
