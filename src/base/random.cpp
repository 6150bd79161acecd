#include "pomdp_rl/base/random.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace pomdp_rl {
namespace base {
std::uint64_t fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

std::uint64_t derive_seed(std::uint64_t run_seed, const std::string& stream_name) {
  return splitmix64(run_seed ^ fnv1a64(stream_name));
}

RandomStream::RandomStream(std::uint64_t seed) : engine_(seed) {}

RandomStream RandomStream::derived(std::uint64_t run_seed, const std::string& stream_name) {
  return RandomStream(derive_seed(run_seed, stream_name));
}

std::uint64_t RandomStream::next_u64() { return engine_(); }

double RandomStream::uniform() {
  return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

double RandomStream::uniform(double low, double high) { return low + (high - low) * uniform(); }

double RandomStream::normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  double u, v, s;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double scale = std::sqrt(-2.0 * std::log(s) / s);
  spare_normal_ = v * scale;
  has_spare_normal_ = true;
  return u * scale;
}

bool RandomStream::bernoulli(double p) { return uniform() < p; }

std::string RandomStream::save_state() const {
  std::ostringstream out;
  out.precision(17);
  out << engine_ << ' ' << has_spare_normal_ << ' ' << std::hexfloat << spare_normal_;
  return out.str();
}

void RandomStream::load_state(const std::string& state) {
  std::istringstream in(state);
  std::string spare;
  in >> engine_ >> has_spare_normal_ >> spare;
  if (!in) throw std::invalid_argument("random stream state: malformed text");
  spare_normal_ = std::strtod(spare.c_str(), nullptr);
}

std::string task_reset_stream(const std::string& role) { return role + "/task/reset"; }

std::string stage_stream(const std::string& role, const std::string& table, std::size_t index,
                         const std::string& stage) {
  return role + "/" + table + "/" + std::to_string(index) + "/" + stage;
}

std::string degradation_stream(const std::string& role, std::size_t index, const std::string& stage) {
  return stage_stream(role, "degrade", index, stage);
}

std::string observer_stream(const std::string& role, std::size_t index, const std::string& stage) {
  return stage_stream(role, "observe", index, stage);
}

std::string rollout_policy_stream(const std::string& role) { return role + "/policy"; }

std::vector<std::string> stream_names() {
  std::string stage = degradation_stream("<role>", 0, "<stage>"), observer = observer_stream("<role>", 0, "<observer>");
  stage.replace(stage.find("/0/") + 1, 1, "<index>");
  observer.replace(observer.find("/0/") + 1, 1, "<index>");
  return {task_reset_stream("<role>"), stage, observer, rollout_policy_stream("<role>"), kRandomActionsStream,
          kExploreStream, kReplayStream, kUpdateNoiseStream, kNetworkInitStream};
}

}  // namespace base
}  // namespace pomdp_rl
