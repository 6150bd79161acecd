#include "pomdp_rl/degradation/observers.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace pomdp_rl {
namespace degradation {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// STACK(k): the last k observations side by side, oldest first; before the episode's first
// observation the slots hold zeros. Entry "x" of the observation t - j is named "x@t-j".
class Stack : public ParameterizedStage {
 public:
  explicit Stack(const StageSpec& spec) : ParameterizedStage(spec), k_(static_cast<std::size_t>(spec.params.at("k"))) {}
  ObservationLayout configure(const ObservationLayout& input) override {
    width_ = input.size();
    ObservationLayout output;
    for (std::size_t j = k_; j-- > 0;)
      for (const auto& entry : input)
        output.push_back({entry.name + "@t" + (j > 0 ? "-" + std::to_string(j) : ""), entry.kind});
    return output;
  }
  void begin_episode() override { window_.assign(k_ * width_, 0.0); }
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    if (window_.size() != k_ * in.size()) window_.assign(k_ * in.size(), 0.0);
    std::copy(window_.begin() + static_cast<long>(in.size()), window_.end(), window_.begin());  // drop the oldest
    std::copy(in.begin(), in.end(), window_.end() - static_cast<long>(in.size()));
    out = window_;
  }
  void save_episode(StateWriter& out) const override { out.put_vector(window_); }
  void load_episode(StateReader& in) override { window_ = in.get_vector<double>(); }

 private:
  std::size_t k_, width_ = 0;
  std::vector<double> window_;  // (k x obs_dim) the observations t-k+1 .. t, oldest first
};

// FD(dt): the observation, then for each position entry (by the layout's kinds) its finite
// difference (x_t - x_{t-1}) / dt, a velocity named "x.fd"; 0 at the episode's first observation.
class FiniteDifference : public ParameterizedStage {
 public:
  using ParameterizedStage::ParameterizedStage;
  ObservationLayout configure(const ObservationLayout& input) override {
    ObservationLayout output = input;
    positions_.clear();
    for (std::size_t i = 0; i < input.size(); ++i)
      if (input[i].kind == EntryKind::kPosition) {
        positions_.push_back(i);
        output.push_back({input[i].name + ".fd", EntryKind::kVelocity});
      }
    if (positions_.empty())
      throw std::invalid_argument("fd: the observation has no position entry (by its layout's kinds) to difference; "
                                  "fd needs positions, e.g. the variant rv keeps them");
    return output;
  }
  void begin_episode() override { previous_.clear(); }
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    if (previous_.size() != in.size()) previous_ = in;  // the episode's first observation
    out = in;
    const double dt = value("dt");
    for (std::size_t i : positions_) out.push_back((in[i] - previous_[i]) / dt);
    previous_ = in;
  }
  void save_episode(StateWriter& out) const override { out.put_vector(previous_); }
  void load_episode(StateReader& in) override { previous_ = in.get_vector<double>(); }

 private:
  std::vector<std::size_t> positions_;  // input indices of the position entries
  std::vector<double> previous_;        // the last observation; empty before the episode's first
};

// EMA(alpha): per entry y_t = alpha x_t + (1 - alpha) y_{t-1}, y_0 = x_0.
class ExponentialAverage : public ParameterizedStage {
 public:
  using ParameterizedStage::ParameterizedStage;
  void begin_episode() override { average_.clear(); }
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    if (average_.size() != in.size()) average_ = in;
    const double alpha = value("alpha");
    for (std::size_t i = 0; i < in.size(); ++i) average_[i] = alpha * in[i] + (1.0 - alpha) * average_[i];
    out = average_;
  }
  void save_episode(StateWriter& out) const override { out.put_vector(average_); }
  void load_episode(StateReader& in) override { average_ = in.get_vector<double>(); }

 private:
  std::vector<double> average_;  // y_{t-1}; empty before the episode's first observation
};

// KF(q, r): per entry a Kalman filter with a constant-velocity model in steps: state (x, v),
// x' = x + v, v' = v + w, w the white acceleration of variance q (process covariance
// q [[1/4, 1/2], [1/2, 1]]); the entry is x measured with noise of variance r. The first
// observation sets x = z, v = 0, P = diag(r, 2r) (two readings' difference); the output is x.
class KalmanFilter : public ParameterizedStage {
 public:
  using ParameterizedStage::ParameterizedStage;
  void begin_episode() override { state_.clear(); }
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    const double q = value("q"), r = value("r");
    out.resize(in.size());
    if (state_.size() != 5 * in.size()) {  // the episode's first observation
      state_.resize(5 * in.size());
      for (std::size_t i = 0; i < in.size(); ++i) {
        double* s = &state_[5 * i];
        s[0] = in[i], s[1] = 0, s[2] = r, s[3] = 0, s[4] = 2 * r;
        out[i] = in[i];
      }
      return;
    }
    for (std::size_t i = 0; i < in.size(); ++i) {
      double* s = &state_[5 * i];  // x, v, P00, P01, P11
      // Predict.
      const double x = s[0] + s[1], v = s[1];
      const double p00 = s[2] + 2 * s[3] + s[4] + q / 4, p01 = s[3] + s[4] + q / 2, p11 = s[4] + q;
      // Update with the reading.
      const double k0 = p00 / (p00 + r), k1 = p01 / (p00 + r), innovation = in[i] - x;
      s[0] = x + k0 * innovation;
      s[1] = v + k1 * innovation;
      s[2] = (1 - k0) * p00;
      s[3] = (1 - k0) * p01;
      s[4] = p11 - k1 * p01;
      out[i] = s[0];
    }
  }
  void save_episode(StateWriter& out) const override { out.put_vector(state_); }
  void load_episode(StateReader& in) override { state_ = in.get_vector<double>(); }

 private:
  std::vector<double> state_;  // (obs_dim x 5) x, v, P00, P01, P11; empty before the episode's first
};

// HOLD: an entry that reads exactly 0 (what flk and rsm leave of a lost reading) is replaced by
// its last other value in the episode (0 before there is one). A true reading of exactly 0 is
// held too: the observer cannot tell it from a lost one.
class HoldLast : public DegradationStage {
 public:
  explicit HoldLast(const StageSpec&) {}
  std::string name() const override { return "hold"; }
  void begin_episode() override { last_.clear(); }
  void apply(const std::vector<double>& in, std::vector<double>& out) override {
    if (last_.size() != in.size()) last_.assign(in.size(), 0.0);
    out.resize(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) {
      if (in[i] != 0.0) last_[i] = in[i];
      out[i] = last_[i];
    }
  }
  void save_episode(StateWriter& out) const override { out.put_vector(last_); }
  void load_episode(StateReader& in) override { last_ = in.get_vector<double>(); }

 private:
  std::vector<double> last_;  // the last non-zero value of each entry
};

}  // namespace

const StageTable& observer_table() {
  static const StageTable table{"observer", "none", "observe", "stack", {
      {"stack", "frame stacking: the last k observations side by side, zeros before the episode's first",
       {integer_parameter("k", "observations stacked", 4, 1.0, 100.0)}, factory<Stack>()},
      {"fd", "finite differences: appends (x_t - x_{t-1}) / dt for each position entry (by the layout's kinds)",
       // At least a microsecond: a smaller dt turns a position's rounding into a velocity past float range.
       {real_parameter("dt", "seconds between two observations (the task's control period; 1: per step)", 1.0, 1e-6,
                       1e6)},
       factory<FiniteDifference>()},
      {"ema", "exponential moving average of every entry: y = alpha x + (1 - alpha) y_prev",
       {open_parameter("alpha", "weight of the newest observation", 0.5, 0.0, 1.0)}, factory<ExponentialAverage>()},
      {"kf", "Kalman filter per entry, constant-velocity model: process variance q, measurement variance r",
       {real_parameter("q", "variance of the per-step change of each entry's rate", 0.01, 0.0, kInfinity),
        open_parameter("r", "variance of each reading's noise (rn:sigma=s gives s^2)", 0.01, 0.0, kInfinity)},
       factory<KalmanFilter>()},
      {"hold", "hold last: an entry that reads exactly 0 (flk, rsm) keeps its last other value", {},
       factory<HoldLast>()},
  }};
  return table;
}

const std::vector<StageType>& observer_types() { return observer_table().types; }

std::vector<StageSpec> parse_observer(const std::string& spec) { return parse_stages(observer_table(), spec); }
std::string resolved_observer(const std::string& spec) { return resolved_stages(observer_table(), spec); }

}  // namespace degradation
}  // namespace pomdp_rl
