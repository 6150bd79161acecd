// Replay of transitions stored in order, with their episode boundaries, sampled as n-step
// windows (MTD3(n), MSAC(n)) and, for LSTM-TD3, with the histories that precede them.
//
// The n-step target of a sample starting at transition t (the paper's multi-step bootstrap):
//   sum_{i < n'} gamma^i r_{t+i} + gamma^{n'} (1 - d) Q(o_{t+n'}, .)
// where the window stops early (n' < n) at the end of its own episode: a terminal transition
// contributes its reward and no bootstrap (d = 1); a truncated one bootstraps from its last
// observation; a window never runs into the next episode or past the newest transition.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

#include "pomdp_rl/base/random.h"

namespace pomdp_rl {
namespace learning {

struct Experience {
  std::vector<double> observation;       // o_t as the agent saw it (obs_dim)
  std::vector<double> action;            // a_t (act_dim)
  double reward = 0.0;                   // r_t, the learning reward
  std::vector<double> next_observation;  // o_{t+1} (obs_dim)
  bool terminated = false;               // o_{t+1} is terminal: nothing to bootstrap from
  bool truncated = false;                // the episode ended by its time limit after this step
};

struct NStepBatch {
  torch::Tensor observation;            // (B x obs_dim) o_t
  torch::Tensor action;                 // (B x act_dim) a_t
  torch::Tensor reward;                 // (B) sum_{i<n'} gamma^i r_{t+i}
  torch::Tensor bootstrap_observation;  // (B x obs_dim) o_{t+n'}
  torch::Tensor bootstrap_discount;     // (B) gamma^{n'} (1 - d): 0 when the window ends terminal
  // Histories (only when sampled with history > 0): the up to H (observation, action) pairs of
  // the same episode before o_t, and before o_{t+n'}, oldest first, zero-padded at the end.
  torch::Tensor history_observation;    // (B x H x obs_dim)
  torch::Tensor history_action;         // (B x H x act_dim)
  torch::Tensor history_length;         // (B) int64, 0..H
  torch::Tensor bootstrap_history_observation;  // (B x H x obs_dim)
  torch::Tensor bootstrap_history_action;       // (B x H x act_dim)
  torch::Tensor bootstrap_history_length;       // (B) int64
};

class ReplayBuffer {
 public:
  ReplayBuffer(std::size_t capacity, int obs_dim, int act_dim);

  // Appends one transition; episodes must be added in order, step by step.
  void add(const Experience& e);
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }

  // Samples `batch` windows uniformly over the stored transitions.
  NStepBatch sample(int batch, int n, double gamma, RandomStream& rng, int history = 0) const;
  // The window starting at the given transitions (0 = oldest stored); for tests.
  NStepBatch windows(const std::vector<std::size_t>& starts, int n, double gamma, int history = 0) const;

  // Checkpoints the replay into `directory` as append-only segments and an index
  // (replay.index). The segments already saved into `previous` (the last checkpoint's folder,
  // or "" for none) that still hold stored transitions are hard-linked (copied where links are
  // not possible), so a checkpoint writes only the transitions added since the last one. A
  // segment stores a transition's next observation only where it is not the next transition's
  // observation (at episode ends), about half of a transition's bytes.
  void save(const std::string& directory, const std::string& previous) const;
  // Reads a checkpoint saved by save(); throws std::invalid_argument on another shape or a
  // missing or truncated segment.
  void load(const std::string& directory);

 private:
  std::size_t slot(std::size_t age) const;  // storage index of the age-th oldest transition
  void fill_history(std::size_t newest_slot, long length, int history, float* obs, float* act) const;

  // Writes the stored transitions [first, last) (global indices) to a segment file in `directory`.
  std::string write_segment(const std::string& directory, std::uint64_t first, std::uint64_t last) const;
  void read_segment(const std::string& path, std::uint64_t first, std::uint64_t last);

  std::size_t capacity_;
  int obs_dim_, act_dim_;
  std::size_t size_ = 0;
  std::size_t next_ = 0;            // storage index the next transition goes to
  std::uint64_t added_ = 0;         // transitions ever added: transition g is stored at g % capacity
  struct Segment {
    std::uint64_t first, last;      // the global indices it holds, [first, last)
    std::string name;
  };
  mutable std::vector<Segment> segments_;  // of the last checkpoint, oldest first
  mutable std::uint64_t saved_ = 0;        // transitions [0, saved_) are in segments_
  std::vector<float> observation_;       // (capacity x obs_dim)
  std::vector<float> action_;            // (capacity x act_dim)
  std::vector<float> reward_;            // (capacity)
  std::vector<float> next_observation_;  // (capacity x obs_dim)
  std::vector<std::uint8_t> terminated_, episode_end_;  // (capacity) flags
  std::vector<std::int64_t> episode_step_;  // (capacity) steps before this one in its episode
  std::vector<std::uint8_t> next_stored_;    // (capacity) scratch of load(): next observation read
};

}  // namespace learning
}  // namespace pomdp_rl
