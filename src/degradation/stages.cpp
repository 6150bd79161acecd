#include "pomdp_rl/degradation/stages.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace pomdp_rl {
namespace core {
namespace {

void check_probability(const std::string& field, double p) {
  if (!(p >= 0.0 && p <= 1.0))
    throw std::invalid_argument(field + " must be in [0, 1], got " + std::to_string(p));
}

std::string format_number(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

}  // namespace

ObservationLayout RemoveVelocity::configure(const ObservationLayout& input) {
  ObservationLayout output;
  kept_.clear();
  for (std::size_t i = 0; i < input.size(); ++i)
    if (input[i].kind != EntryKind::kVelocity) {
      kept_.push_back(static_cast<int>(i));
      output.push_back(input[i]);
    }
  return output;
}

void RemoveVelocity::apply(const std::vector<double>& in, std::vector<double>& out) {
  out.resize(kept_.size());
  for (std::size_t i = 0; i < kept_.size(); ++i) out[i] = in[kept_[i]];
}

Flicker::Flicker(double p) : p_(p) { check_probability("flk:p", p); }

std::string Flicker::spec() const { return "flk:p=" + format_number(p_); }

void Flicker::set_p(double p) {
  check_probability("flk:p", p);
  p_ = p;
}

void Flicker::apply(const std::vector<double>& in, std::vector<double>& out) {
  out.resize(in.size());
  if (rng_.bernoulli(p_)) std::fill(out.begin(), out.end(), 0.0);
  else std::copy(in.begin(), in.end(), out.begin());
}

GaussianNoise::GaussianNoise(double sigma) : sigma_(0.0) { set_sigma(sigma); }

std::string GaussianNoise::spec() const { return "rn:sigma=" + format_number(sigma_); }

void GaussianNoise::set_sigma(double sigma) {
  if (!(sigma >= 0.0))
    throw std::invalid_argument("rn:sigma must be >= 0, got " + std::to_string(sigma));
  sigma_ = sigma;
}

void GaussianNoise::apply(const std::vector<double>& in, std::vector<double>& out) {
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = in[i] + sigma_ * rng_.normal();
}

SensorMissing::SensorMissing(double p) : p_(p) { check_probability("rsm:p", p); }

std::string SensorMissing::spec() const { return "rsm:p=" + format_number(p_); }

void SensorMissing::set_p(double p) {
  check_probability("rsm:p", p);
  p_ = p;
}

void SensorMissing::apply(const std::vector<double>& in, std::vector<double>& out) {
  out.resize(in.size());
  for (std::size_t i = 0; i < in.size(); ++i) out[i] = rng_.bernoulli(p_) ? 0.0 : in[i];
}

Delay::Delay(int k) : k_(k) {
  if (k < 0) throw std::invalid_argument("dly:k must be an integer >= 0, got " + std::to_string(k));
  ring_.resize(k + 1);
}

std::string Delay::spec() const { return "dly:k=" + std::to_string(k_); }

void Delay::begin_episode() { count_ = 0; }

void Delay::save_episode(StateWriter& out) const {
  out.put(count_);
  out.put<std::uint64_t>(ring_.size());
  for (const auto& entry : ring_) out.put_vector(entry);
}

void Delay::load_episode(StateReader& in) {
  count_ = in.get<long>();
  ring_.resize(in.get<std::uint64_t>());
  for (auto& entry : ring_) entry = in.get_vector<double>();
}

// Output t is input max(t - k, 0). Slot (t + 1) % (k + 1) holds input t - k, or, while t < k,
// the episode's first input, written to every slot at t = 0.
void Delay::apply(const std::vector<double>& in, std::vector<double>& out) {
  const long slots = k_ + 1;
  if (count_ == 0)
    for (auto& slot : ring_) slot = in;
  else
    ring_[count_ % slots] = in;
  out = ring_[(count_ + 1) % slots];
  ++count_;
}

}  // namespace core
}  // namespace pomdp_rl
