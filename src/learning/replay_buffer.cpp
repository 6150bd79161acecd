#include "pomdp_rl/learning/replay_buffer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/base/state_io.h"

namespace pomdp_rl {
namespace learning {
namespace {

constexpr char kIndexMagic[8] = {'P', 'R', 'L', 'R', 'I', 'X', '0', '2'};
constexpr char kSegmentMagic[8] = {'P', 'R', 'L', 'S', 'E', 'G', '0', '2'};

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
  next_stored_.resize(capacity);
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
  ++added_;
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

std::string ReplayBuffer::write_segment(const std::string& directory, std::uint64_t first,
                                        std::uint64_t last) const {
  char name[64];
  std::snprintf(name, sizeof(name), "replay_%012llu_%012llu.seg", static_cast<unsigned long long>(first),
                static_cast<unsigned long long>(last));
  const std::string path = directory + "/" + name;
  StateWriter out;
  out.put_bytes(kSegmentMagic, sizeof(kSegmentMagic));
  for (std::uint64_t value : {static_cast<std::uint64_t>(obs_dim_), static_cast<std::uint64_t>(act_dim_), first, last})
    out.put(value);
  std::vector<std::uint8_t> explicit_next;
  for (std::uint64_t g = first; g < last; ++g) {
    const std::size_t s = g % capacity_;
    out.put_bytes(&observation_[s * obs_dim_], obs_dim_ * sizeof(float));
    out.put_bytes(&action_[s * act_dim_], act_dim_ * sizeof(float));
    out.put(reward_[s]);
    out.put(terminated_[s]);
    out.put(episode_end_[s]);
    out.put(episode_step_[s]);
    // The next observation is the next transition's observation, but at an episode's end or the
    // segment's last transition (or wherever the two differ): then it is stored.
    const std::size_t n = (g + 1) % capacity_;
    const bool stored = g + 1 == last || episode_end_[s] ||
                        std::memcmp(&next_observation_[s * obs_dim_], &observation_[n * obs_dim_],
                                    obs_dim_ * sizeof(float)) != 0;
    out.put<std::uint8_t>(stored);
    if (stored) out.put_bytes(&next_observation_[s * obs_dim_], obs_dim_ * sizeof(float));
  }
  write_file(path, out.bytes());
  return name;
}

void ReplayBuffer::read_segment(const std::string& path, std::uint64_t first, std::uint64_t last) {
  StateReader in(load_text(path), path);
  char magic[sizeof(kSegmentMagic)];
  in.get_bytes(magic, sizeof(magic));
  if (std::memcmp(magic, kSegmentMagic, sizeof(magic)) != 0) in.fail("not a replay segment of this version");
  if (in.get<std::uint64_t>() != static_cast<std::uint64_t>(obs_dim_) ||
      in.get<std::uint64_t>() != static_cast<std::uint64_t>(act_dim_) || in.get<std::uint64_t>() != first ||
      in.get<std::uint64_t>() != last)
    in.fail("of another shape or range than its index says");
  std::vector<float> skipped(obs_dim_ + act_dim_);
  const std::uint64_t live = added_ - size_;  // older transitions are overwritten: read past them
  for (std::uint64_t g = first; g < last; ++g) {
    const std::size_t s = g % capacity_;
    const bool keep = g >= live;
    in.get_bytes(keep ? &observation_[s * obs_dim_] : skipped.data(), obs_dim_ * sizeof(float));
    in.get_bytes(keep ? &action_[s * act_dim_] : skipped.data(), act_dim_ * sizeof(float));
    const float reward = in.get<float>();
    const std::uint8_t terminated = in.get<std::uint8_t>(), episode_end = in.get<std::uint8_t>();
    const std::int64_t episode_step = in.get<std::int64_t>();
    const bool stored = in.get<std::uint8_t>();
    if (stored) in.get_bytes(keep ? &next_observation_[s * obs_dim_] : skipped.data(), obs_dim_ * sizeof(float));
    if (!keep) continue;
    reward_[s] = reward;
    terminated_[s] = terminated;
    episode_end_[s] = episode_end;
    episode_step_[s] = episode_step;
    next_stored_[s] = stored;
  }
  in.expect_end();
}

void ReplayBuffer::save(const std::string& directory, const std::string& previous) const {
  const std::uint64_t live = added_ - size_;
  std::vector<Segment> kept;
  bool linked = !previous.empty();
  for (const Segment& segment : segments_) {
    if (segment.last <= live || !linked) continue;  // overwritten since, or nothing to link from
    std::error_code error;
    std::filesystem::create_hard_link(previous + "/" + segment.name, directory + "/" + segment.name, error);
    if (error) std::filesystem::copy_file(previous + "/" + segment.name, directory + "/" + segment.name, error);
    if (error) {
      linked = false;  // rewrite everything stored below
      break;
    }
    kept.push_back(segment);
  }
  std::uint64_t from = std::max(saved_, live);
  if (!linked) {
    kept.clear();
    from = live;
  }
  if (added_ > from) kept.push_back({from, added_, write_segment(directory, from, added_)});

  StateWriter index;
  index.put_bytes(kIndexMagic, sizeof(kIndexMagic));
  for (std::uint64_t value : {static_cast<std::uint64_t>(capacity_), static_cast<std::uint64_t>(obs_dim_),
                              static_cast<std::uint64_t>(act_dim_), added_, static_cast<std::uint64_t>(size_)})
    index.put(value);
  index.put<std::uint64_t>(kept.size());
  for (const Segment& segment : kept) {
    index.put(segment.first);
    index.put(segment.last);
    index.put_string(segment.name);
  }
  write_file(directory + "/replay.index", index.bytes());
  segments_ = kept;
  saved_ = added_;
}

void ReplayBuffer::load(const std::string& directory) {
  const std::string path = directory + "/replay.index";
  StateReader in(load_text(path), path);
  char magic[sizeof(kIndexMagic)];
  in.get_bytes(magic, sizeof(magic));
  if (std::memcmp(magic, kIndexMagic, sizeof(magic)) != 0) in.fail("not a replay index of this version");
  if (in.get<std::uint64_t>() != capacity_ || in.get<std::uint64_t>() != static_cast<std::uint64_t>(obs_dim_) ||
      in.get<std::uint64_t>() != static_cast<std::uint64_t>(act_dim_))
    throw std::invalid_argument("replay: " + path + " holds another shape (capacity, obs, act)");
  added_ = in.get<std::uint64_t>();
  size_ = in.get<std::uint64_t>();
  if (size_ > capacity_ || size_ > added_) in.fail("inconsistent");
  next_ = added_ % capacity_;
  std::vector<Segment> segments(in.get<std::uint64_t>());
  for (Segment& segment : segments) {
    segment.first = in.get<std::uint64_t>();
    segment.last = in.get<std::uint64_t>();
    segment.name = in.get_string();
  }
  in.expect_end();
  std::uint64_t covered = added_ - size_;
  for (const Segment& segment : segments) {
    if (segment.first > covered || segment.last <= covered) in.fail("missing the segment of transition " + std::to_string(covered));
    read_segment(directory + "/" + segment.name, segment.first, segment.last);
    covered = segment.last;
  }
  if (covered != added_) in.fail("missing the newest transitions");
  // The next observations a segment leaves out are the next transitions' observations.
  for (std::uint64_t g = added_ - size_; g < added_; ++g) {
    const std::size_t s = g % capacity_, n = (g + 1) % capacity_;
    if (!next_stored_[s])
      std::copy_n(&observation_[n * obs_dim_], obs_dim_, &next_observation_[s * obs_dim_]);
  }
  segments_ = segments;
  saved_ = added_;
}

}  // namespace learning
}  // namespace pomdp_rl
