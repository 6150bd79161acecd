// Seeded random streams. One run seed derives every stream of a run by one rule, so any part
// (reset noise, a degradation stage, exploration) can be reproduced on its own:
//
//   stream seed = splitmix64(run_seed XOR fnv1a64(stream_name))
//
// Stream names are made by the functions at the end of this file alone (stream_names() lists
// them, and docs/training.md's list is tested against it).
// The distributions are written out here (not std::*_distribution) so that a seed gives the
// same numbers with any standard library.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace pomdp_rl {
namespace base {

// FNV-1a, 64 bits, of `bytes`: the hash in the seed rule, and the checksum of policy files.
std::uint64_t fnv1a64(const std::string& bytes);

// Derives the seed of the stream called `stream_name` from the run seed.
std::uint64_t derive_seed(std::uint64_t run_seed, const std::string& stream_name);

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed = 0);
  // The stream `stream_name` of a run seeded with `run_seed`.
  static RandomStream derived(std::uint64_t run_seed, const std::string& stream_name);

  std::uint64_t next_u64();
  double uniform();                     // in [0, 1), 53 random bits
  double uniform(double low, double high);  // in [low, high)
  double normal();                      // standard normal, Marsaglia's polar method
  bool bernoulli(double p);             // true with probability p

  // The full state as text (for checkpoints); load_state restores it exactly.
  std::string save_state() const;
  void load_state(const std::string& state);

 private:
  std::mt19937_64 engine_;
  double spare_normal_ = 0.0;  // the polar method yields normals in pairs
  bool has_spare_normal_ = false;
};

// The names of a run's streams. <role> is "train", or "eval" for the evaluation task instance.
// The in-process chain and the ROS stage nodelets name their stages' streams with the same
// function: that is what makes the graph give the in-process run's episodes bit for bit.
std::string task_reset_stream(const std::string& role);  // "<role>/task/reset"
std::string degradation_stream(const std::string& role, std::size_t index,
                               const std::string& stage);  // "<role>/degrade/<index>/<stage>"
std::string observer_stream(const std::string& role, std::size_t index,
                            const std::string& stage);  // "<role>/observe/<index>/<stage>"
// A stage's stream in the table whose streams are "<role>/<table>/...": "degrade" or "observe".
std::string stage_stream(const std::string& role, const std::string& table, std::size_t index,
                         const std::string& stage);
std::string rollout_policy_stream(const std::string& role);  // "<role>/policy": the rollout tool's policies
// The learner's streams, all of role "train".
constexpr const char* kRandomActionsStream = "train/random_actions";  // the first start_steps actions
constexpr const char* kExploreStream = "train/explore";               // exploration noise, PPO's samples
constexpr const char* kReplayStream = "train/replay";                 // minibatch sampling
constexpr const char* kUpdateNoiseStream = "train/update_noise";      // target smoothing, SAC's samples
constexpr const char* kNetworkInitStream = "train/network_init";      // torch's generator before networks
// Every stream name, with <role>, <index> and <stage> for the parts that vary.
std::vector<std::string> stream_names();

}  // namespace base
}  // namespace pomdp_rl
