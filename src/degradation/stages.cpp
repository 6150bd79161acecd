#include "pomdp_rl/degradation/stages.h"

#include "pomdp_rl/base/strict_number.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace pomdp_rl {
namespace degradation {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// A parameter as a canonical spec says it: exactly (base::shortest_text).
std::string format_number(double value) { return shortest_text(value); }

// "in [0, 1]", ">= 0", "an integer >= 0", "> 0", "in (0, 1]"
std::string range_text(const StageParameter& p) {
  const std::string kind = p.integer ? "an integer " : "";
  if (std::isinf(p.max)) return kind + (p.min_open ? "> " : ">= ") + format_number(p.min);
  return kind + "in " + (p.min_open ? "(" : "[") + format_number(p.min) + ", " + format_number(p.max) + "]";
}

// RV: drops the velocity entries, keeps positions (and any "other" entries), in order.
class RemoveVelocity : public DegradationStage {
 public:
  std::string name() const override { return "rv"; }
  ObservationLayout configure(const ObservationLayout& input) override {
    ObservationLayout output;
    kept_.clear();
    for (std::size_t i = 0; i < input.size(); ++i)
      if (input[i].kind != EntryKind::kVelocity) {
        kept_.push_back(static_cast<int>(i));
        output.push_back(input[i]);
      }
    return output;
  }
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    out.resize(kept_.size());
    for (std::size_t i = 0; i < kept_.size(); ++i) out[i] = in[kept_[i]];
  }

 private:
  std::vector<int> kept_;  // input indices that are not velocities
};

// FLK(p): with probability p the whole observation becomes zeros.
class Flicker : public ParameterizedStage {
 public:
  using ParameterizedStage::ParameterizedStage;
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    out.resize(in.size());
    if (rng_.bernoulli(value("p"))) std::fill(out.begin(), out.end(), 0.0);
    else std::copy(in.begin(), in.end(), out.begin());
  }
};

// RN(sigma): adds N(0, sigma^2) independently to every entry (sigma absolute).
class GaussianNoise : public ParameterizedStage {
 public:
  using ParameterizedStage::ParameterizedStage;
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    const double sigma = value("sigma");
    out.resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) out[i] = in[i] + sigma * rng_.normal();
  }
};

// RSM(p): each entry independently becomes 0 with probability p.
class SensorMissing : public ParameterizedStage {
 public:
  using ParameterizedStage::ParameterizedStage;
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    const double p = value("p");
    out.resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) out[i] = rng_.bernoulli(p) ? 0.0 : in[i];
  }
};

// DLY(k): the observation arrives k steps late. Until k observations of the episode have been
// seen, the episode's first observation is repeated (the sensor has nothing newer yet).
class Delay : public ParameterizedStage {
 public:
  explicit Delay(const StageSpec& spec)
      : ParameterizedStage(spec), ring_(static_cast<std::size_t>(spec.params.at("k")) + 1) {}
  void begin_episode() override { count_ = 0; }
  // Output t is input max(t - k, 0). Slot (t + 1) % (k + 1) holds input t - k, or, while t < k,
  // the episode's first input, written to every slot at t = 0.
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    const long slots = static_cast<long>(ring_.size());
    if (count_ == 0)
      for (auto& slot : ring_) slot = in;
    else
      ring_[count_ % slots] = in;
    out = ring_[(count_ + 1) % slots];
    ++count_;
  }
  void save_episode(StateWriter& out) const override {
    out.put(count_);
    out.put<std::uint64_t>(ring_.size());
    for (const auto& entry : ring_) out.put_vector(entry);
  }
  void load_episode(StateReader& in) override {
    count_ = in.get<long>();
    ring_.resize(in.get<std::uint64_t>());
    for (auto& entry : ring_) entry = in.get_vector<double>();
  }

 private:
  std::vector<std::vector<double>> ring_;  // (k + 1) x obs_dim: input t is kept at t % (k + 1)
  long count_ = 0;                         // inputs seen in this episode
};

// QNT(step): each entry is rounded to the nearest multiple of step, as an encoder or an ADC
// reports it (halves away from zero); step 0 passes the value through. Draws nothing.
class Quantize : public ParameterizedStage {
 public:
  using ParameterizedStage::ParameterizedStage;
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    const double step = value("step");
    out.resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) out[i] = step > 0 ? step * std::round(in[i] / step) : in[i];
  }
};

// BIAS(sigma, tau): adds to each entry an offset that drifts slowly, an Ornstein-Uhlenbeck
// process per entry with stationary standard deviation sigma and correlation time tau steps,
// sampled exactly: b' = a b + sigma sqrt(1 - a^2) N(0, 1), a = exp(-1 / tau). Each episode
// starts from the stationary law, b ~ N(0, sigma^2), like a sensor calibrated anew each time.
class Bias : public ParameterizedStage {
 public:
  using ParameterizedStage::ParameterizedStage;
  void begin_episode() override { offset_.clear(); }
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    const double sigma = value("sigma");
    if (offset_.size() != in.size()) {  // the episode's first observation
      offset_.resize(in.size());
      for (double& b : offset_) b = sigma * rng_.normal();
    }
    out.resize(in.size());
    const double a = std::exp(-1.0 / value("tau"));
    const double innovation = sigma * std::sqrt(1.0 - a * a);
    for (std::size_t i = 0; i < in.size(); ++i) {
      out[i] = in[i] + offset_[i];
      offset_[i] = a * offset_[i] + innovation * rng_.normal();
    }
  }
  void save_episode(StateWriter& out) const override { out.put_vector(offset_); }
  void load_episode(StateReader& in) override { offset_ = in.get_vector<double>(); }

 private:
  std::vector<double> offset_;  // the offsets of the next observation; empty before an episode's first
};

}  // namespace

StageParameter real_parameter(std::string name, std::string description, double default_value, double min,
                              double max) {
  StageParameter p;
  p.name = std::move(name);
  p.description = std::move(description);
  p.default_value = default_value;
  p.min = min;
  p.max = max;
  p.run_time = true;
  return p;
}

StageParameter integer_parameter(std::string name, std::string description, double default_value, double min,
                                 double max) {
  StageParameter p = real_parameter(std::move(name), std::move(description), default_value, min, max);
  p.integer = true;
  p.run_time = false;
  return p;
}

StageParameter open_parameter(std::string name, std::string description, double default_value, double min,
                              double max) {
  StageParameter p = real_parameter(std::move(name), std::move(description), default_value, min, max);
  p.min_open = true;
  return p;
}

void ParameterizedStage::set_parameter(const std::string& name, double value) {
  for (const auto& p : type().parameters)
    if (p.name == name && p.run_time) {
      values_[name] = value;
      changed();
      return;
    }
  DegradationStage::set_parameter(name, value);
}

const StageTable& degradation_table() {
  static const StageTable table{"variant", "mdp", "degrade", "rn", {
      {"rv", "remove velocity: keep the non-velocity entries, selected by the layout's kinds", {},
       [](const StageSpec&) { return std::make_unique<RemoveVelocity>(); }},
      {"flk", "flicker: with probability p the whole vector becomes zeros",
       {real_parameter("p", "probability of blanking the whole observation", 0.2, 0.0, 1.0)},
       factory<Flicker>()},
      {"rn", "random noise: add N(0, sigma^2) to every entry",
       {real_parameter("sigma", "standard deviation of the noise added to every entry", 0.1, 0.0, kInfinity)},
       factory<GaussianNoise>()},
      {"rsm", "random sensor missing: each entry becomes 0 with probability p",
       {real_parameter("p", "probability of zeroing each entry", 0.1, 0.0, 1.0)}, factory<SensorMissing>()},
      {"dly", "delay: the observation arrives k steps late (not in the paper)",
       // At most 1000 steps (an episode's length): the ring holds k + 1 observations, each copied
       // at every episode's start.
       {integer_parameter("k", "steps of delay", 1, 0.0, 1000.0)}, factory<Delay>()},
      {"qnt", "quantisation: each entry rounded to a multiple of step, as encoders report (not in the paper)",
       {real_parameter("step", "quantum of every entry (0: none)", 0.01, 0.0, kInfinity)}, factory<Quantize>()},
      {"bias", "drifting bias: an Ornstein-Uhlenbeck offset per entry, std sigma, correlation time tau steps "
               "(not in the paper)",
       {real_parameter("sigma", "stationary standard deviation of each offset", 0.1, 0.0, kInfinity),
        real_parameter("tau", "correlation time of the offsets, in steps", 100, 1.0, kInfinity)},
       factory<Bias>()},
  }};
  return table;
}

const std::vector<StageType>& stage_types() { return degradation_table().types; }
const StageType& stage_type(const std::string& name) { return degradation_table().type(name); }
std::string allowed_stage_names() { return degradation_table().allowed_names(); }
StageSpec check_stage_spec(StageSpec spec) { return degradation_table().check(std::move(spec)); }
std::unique_ptr<DegradationStage> make_stage(const StageSpec& spec) { return degradation_table().make(spec); }

std::string StageTable::allowed_names() const {
  std::string text = none;
  for (const auto& type : types) text += ", " + type.name;
  return text;
}

const StageType& StageTable::type(const std::string& name) const {
  for (const auto& type : types)
    if (type.name == name) return type;
  throw std::invalid_argument(field + ": unknown stage '" + name + "' (allowed: " + allowed_names() + ")");
}

StageSpec StageTable::check(StageSpec spec) const {
  const StageType& type = this->type(spec.name);
  for (const auto& given : spec.params) {
    const auto known = std::find_if(type.parameters.begin(), type.parameters.end(),
                                    [&](const StageParameter& p) { return p.name == given.first; });
    if (known == type.parameters.end()) {
      std::string names;
      for (const auto& p : type.parameters) names += (names.empty() ? "" : ", ") + p.name;
      throw std::invalid_argument(field + ": stage '" + spec.name + "' has no parameter '" + given.first +
                                  "' (allowed: " + (names.empty() ? "none" : names) + ")");
    }
  }
  for (const auto& p : type.parameters) {
    const double value = spec.params.emplace(p.name, p.default_value).first->second;
    if (!std::isfinite(value) || value < p.min || (p.min_open && value == p.min) || value > p.max ||
        (p.integer && value != std::floor(value)))
      throw std::invalid_argument(spec.name + ":" + p.name + " must be " + range_text(p) + ", got " +
                                  format_number(value));
  }
  return spec;
}

std::unique_ptr<DegradationStage> StageTable::make(const StageSpec& given) const {
  const StageSpec spec = check(given);
  const StageType& row = type(spec.name);
  std::unique_ptr<DegradationStage> stage = row.make(spec);
  stage->type_ = &row;
  return stage;
}

const StageType& DegradationStage::type() const {
  if (!type_) throw std::logic_error("stage '" + name() + "' was not made by its table (StageTable::make)");
  return *type_;
}

std::string DegradationStage::spec() const {
  const std::map<std::string, double> values = parameters();
  std::string text = name();
  char separator = ':';
  for (const auto& p : type().parameters) {
    text += separator + p.name + "=" + format_number(values.at(p.name));
    separator = ',';
  }
  return text;
}

void DegradationStage::set_parameter(const std::string& name, double) {
  throw std::logic_error("stage '" + this->name() + "' has no run-time parameter '" + name + "'");
}

}  // namespace degradation
}  // namespace pomdp_rl
