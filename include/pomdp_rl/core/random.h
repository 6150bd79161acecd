// Seeded random streams. One run seed derives every stream of a run by one rule, so any part
// (reset noise, a degradation stage, exploration) can be reproduced on its own:
//
//   stream seed = splitmix64(run_seed XOR fnv1a64(stream_name))
//
// Stream names in use: "<role>/task/reset" and "<role>/degrade/<index>/<stage>" where <role> is
// "train" or "eval" (the evaluation task instance), and "<role>/policy" for rollout policies.
// The distributions are written out here (not std::*_distribution) so that a seed gives the
// same numbers with any standard library.
#pragma once

#include <cstdint>
#include <random>
#include <string>

namespace pomdp_rl {
namespace core {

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

}  // namespace core
}  // namespace pomdp_rl
