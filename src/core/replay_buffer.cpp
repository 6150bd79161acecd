#include "pomdp_rl/core/replay_buffer.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace pomdp_rl {
namespace core {
namespace {

constexpr char kMagic[8] = {'P', 'R', 'L', 'R', 'E', 'P', '0', '1'};

template <typename T>
void write_vector(std::ofstream& out, const std::vector<T>& v, std::size_t count) {
  out.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(count * sizeof(T)));
}

template <typename T>
void read_vector(std::ifstream& in, std::vector<T>& v, std::size_t count) {
  in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(count * sizeof(T)));
}

}  // namespace

ReplayBuffer::ReplayBuffer(std::size_t capacity, int obs_dim, int act_dim)
    : capacity_(capacity), obs_dim_(obs_dim), act_dim_(act_dim) {
  if (capacity == 0) throw std::invalid_argument("replay_size: must be >= 1");
  observation_.resize(capacity * obs_dim);
  action_.resize(capacity * act_dim);
  reward_.resize(capacity);
  next_observation_.resize(capacity * obs_dim);
  terminated_.resize(capacity);
  episode_end_.resize(capacity);
  episode_step_.resize(capacity);
}

void ReplayBuffer::add(const Experience& e) {
  if (e.observation.size() != static_cast<std::size_t>(obs_dim_) ||
      e.next_observation.size() != static_cast<std::size_t>(obs_dim_) ||
      e.action.size() != static_cast<std::size_t>(act_dim_))
    throw std::invalid_argument("replay: transition of the wrong shape");
  const std::size_t s = next_;
  std::copy(e.observation.begin(), e.observation.end(), observation_.begin() + s * obs_dim_);
  std::copy(e.next_observation.begin(), e.next_observation.end(), next_observation_.begin() + s * obs_dim_);
  std::copy(e.action.begin(), e.action.end(), action_.begin() + s * act_dim_);
  reward_[s] = static_cast<float>(e.reward);
  terminated_[s] = e.terminated;
  episode_end_[s] = e.terminated || e.truncated;
  // Steps before this one in its episode: one more than the previous transition's, unless that
  // one ended its episode.
  const std::size_t previous = (s + capacity_ - 1) % capacity_;
  episode_step_[s] = size_ == 0 || episode_end_[previous] ? 0 : episode_step_[previous] + 1;
  next_ = (s + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
}

std::size_t ReplayBuffer::slot(std::size_t age) const {
  const std::size_t oldest = size_ < capacity_ ? 0 : next_;
  return (oldest + age) % capacity_;
}

void ReplayBuffer::fill_history(std::size_t newest_age, long length, int history, float* obs,
                                float* act) const {
  std::fill(obs, obs + static_cast<std::size_t>(history) * obs_dim_, 0.0f);
  std::fill(act, act + static_cast<std::size_t>(history) * act_dim_, 0.0f);
  for (long i = 0; i < length; ++i) {
    const std::size_t s = slot(newest_age - (length - 1 - i));
    std::copy_n(&observation_[s * obs_dim_], obs_dim_, obs + i * obs_dim_);
    std::copy_n(&action_[s * act_dim_], act_dim_, act + i * act_dim_);
  }
}

NStepBatch ReplayBuffer::sample(int batch, int n, double gamma, RandomStream& rng, int history) const {
  if (size_ == 0) throw std::logic_error("replay: sampling from an empty buffer");
  std::vector<std::size_t> starts(batch);
  for (auto& start : starts) start = rng.next_u64() % size_;
  return windows(starts, n, gamma, history);
}

NStepBatch ReplayBuffer::windows(const std::vector<std::size_t>& starts, int n, double gamma,
                                 int history) const {
  const long B = static_cast<long>(starts.size());
  const auto f32 = torch::TensorOptions().dtype(torch::kFloat32);
  NStepBatch b;
  b.observation = torch::empty({B, obs_dim_}, f32);
  b.action = torch::empty({B, act_dim_}, f32);
  b.reward = torch::empty({B}, f32);
  b.bootstrap_observation = torch::empty({B, obs_dim_}, f32);
  b.bootstrap_discount = torch::empty({B}, f32);
  const int H = std::max(history, 1);  // tensors keep a non-zero shape when unused
  if (history > 0) {
    b.history_observation = torch::empty({B, H, obs_dim_}, f32);
    b.history_action = torch::empty({B, H, act_dim_}, f32);
    b.history_length = torch::empty({B}, torch::kInt64);
    b.bootstrap_history_observation = torch::empty({B, H, obs_dim_}, f32);
    b.bootstrap_history_action = torch::empty({B, H, act_dim_}, f32);
    b.bootstrap_history_length = torch::empty({B}, torch::kInt64);
  }
  float* obs = b.observation.data_ptr<float>();
  float* act = b.action.data_ptr<float>();
  float* rew = b.reward.data_ptr<float>();
  float* boot = b.bootstrap_observation.data_ptr<float>();
  float* disc = b.bootstrap_discount.data_ptr<float>();

  for (long i = 0; i < B; ++i) {
    const std::size_t age = starts[i];
    if (age >= size_) throw std::out_of_range("replay: window start beyond the stored transitions");
    const std::size_t s = slot(age);
    std::copy_n(&observation_[s * obs_dim_], obs_dim_, obs + i * obs_dim_);
    std::copy_n(&action_[s * act_dim_], act_dim_, act + i * act_dim_);
    double discounted = 0.0, discount = 1.0, bootstrap = 0.0;
    std::size_t last_age = age;
    for (int k = 0; k < n; ++k) {
      last_age = age + k;
      const std::size_t j = slot(last_age);
      discounted += discount * reward_[j];  // a terminal transition keeps its reward
      discount *= gamma;
      if (terminated_[j]) break;  // bootstrap stays 0
      if (episode_end_[j] || k == n - 1 || last_age == size_ - 1) {
        bootstrap = discount;  // truncated, full window, or newest stored: bootstrap o_{t+n'}
        break;
      }
    }
    const std::size_t last = slot(last_age);
    rew[i] = static_cast<float>(discounted);
    disc[i] = static_cast<float>(bootstrap);
    std::copy_n(&next_observation_[last * obs_dim_], obs_dim_, boot + i * obs_dim_);

    if (history > 0) {
      // Only steps of the same episode that are still stored.
      const long length = std::min<long>({history, episode_step_[s], static_cast<long>(age)});
      const long boot_length = std::min<long>({history, episode_step_[last] + 1, static_cast<long>(last_age) + 1});
      // The pairs before o_t end at age - 1 (an empty history reads nothing, only pads).
      fill_history(length > 0 ? age - 1 : 0, length, H, b.history_observation.data_ptr<float>() + i * H * obs_dim_,
                   b.history_action.data_ptr<float>() + i * H * act_dim_);
      fill_history(last_age, boot_length, H,
                   b.bootstrap_history_observation.data_ptr<float>() + i * H * obs_dim_,
                   b.bootstrap_history_action.data_ptr<float>() + i * H * act_dim_);
      b.history_length.data_ptr<std::int64_t>()[i] = length;
      b.bootstrap_history_length.data_ptr<std::int64_t>()[i] = boot_length;
    }
  }
  return b;
}

void ReplayBuffer::save(const std::string& path) const {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("replay: cannot write " + path);
  out.write(kMagic, sizeof(kMagic));
  const std::uint64_t header[5] = {capacity_, static_cast<std::uint64_t>(obs_dim_),
                                   static_cast<std::uint64_t>(act_dim_), size_, next_};
  out.write(reinterpret_cast<const char*>(header), sizeof(header));
  write_vector(out, observation_, size_ * obs_dim_);
  write_vector(out, action_, size_ * act_dim_);
  write_vector(out, reward_, size_);
  write_vector(out, next_observation_, size_ * obs_dim_);
  write_vector(out, terminated_, size_);
  write_vector(out, episode_end_, size_);
  write_vector(out, episode_step_, size_);
  if (!out) throw std::runtime_error("replay: failed writing " + path);
}

void ReplayBuffer::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("replay: cannot read " + path);
  char magic[sizeof(kMagic)];
  std::uint64_t header[5];
  in.read(magic, sizeof(magic));
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  if (!in || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    throw std::invalid_argument("replay: " + path + " is not a replay file of this version");
  if (header[0] != capacity_ || header[1] != static_cast<std::uint64_t>(obs_dim_) ||
      header[2] != static_cast<std::uint64_t>(act_dim_))
    throw std::invalid_argument("replay: " + path + " holds another shape (capacity, obs, act)");
  size_ = header[3];
  next_ = header[4];
  read_vector(in, observation_, size_ * obs_dim_);
  read_vector(in, action_, size_ * act_dim_);
  read_vector(in, reward_, size_);
  read_vector(in, next_observation_, size_ * obs_dim_);
  read_vector(in, terminated_, size_);
  read_vector(in, episode_end_, size_);
  read_vector(in, episode_step_, size_);
  if (!in) throw std::invalid_argument("replay: " + path + " is truncated");
}

}  // namespace core
}  // namespace pomdp_rl
