// Partial-observability transforms ("degradation stages"): the paper's variants (remove
// velocity, flicker, Gaussian noise, random sensor missing) and a delay. Each stage sees only
// the observation vector and its layout, owns its random stream, and is applied to every
// observation of an episode, the reset observation included.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/core/random.h"
#include "pomdp_rl/core/state_io.h"
#include "pomdp_rl/tasks/task.h"

namespace pomdp_rl {
namespace core {

class DegradationStage {
 public:
  virtual ~DegradationStage() = default;

  // Short name: "rv", "flk", "rn", "rsm", "dly".
  virtual std::string name() const = 0;
  // The canonical spec text, e.g. "flk:p=0.2"; parsing it gives the same stage.
  virtual std::string spec() const = 0;
  // Called once, before any apply(), with the input layout; returns the output layout.
  virtual ObservationLayout configure(const ObservationLayout& input) { return input; }
  // Reseeds the stage's own random stream.
  void seed(std::uint64_t seed) { rng_ = RandomStream(seed); }
  RandomStream& random_stream() { return rng_; }
  const RandomStream& random_stream() const { return rng_; }
  // Called before the reset observation of each episode.
  virtual void begin_episode() {}
  // Transforms one observation; `out` is resized by the stage.
  virtual void apply(const std::vector<double>& in, std::vector<double>& out) = 0;
  // What the stage holds of the episode in progress, beyond its random stream (which its owner
  // saves): a checkpoint taken mid-episode resumes with it.
  virtual void save_episode(StateWriter&) const {}
  virtual void load_episode(StateReader&) {}

 protected:
  RandomStream rng_;
};

// RV: drops the velocity entries, keeps positions (and any "other" entries), in order.
class RemoveVelocity : public DegradationStage {
 public:
  std::string name() const override { return "rv"; }
  std::string spec() const override { return "rv"; }
  ObservationLayout configure(const ObservationLayout& input) override;
  void apply(const std::vector<double>& in, std::vector<double>& out) override;
  const std::vector<int>& kept_indices() const { return kept_; }

 private:
  std::vector<int> kept_;  // input indices that are not velocities
};

// FLK(p): with probability p the whole observation becomes zeros.
class Flicker : public DegradationStage {
 public:
  explicit Flicker(double p);  // p in [0, 1]
  std::string name() const override { return "flk"; }
  std::string spec() const override;
  void apply(const std::vector<double>& in, std::vector<double>& out) override;
  double p() const { return p_; }
  void set_p(double p);

 private:
  double p_;
};

// RN(sigma): adds N(0, sigma^2) independently to every entry (sigma absolute, >= 0).
class GaussianNoise : public DegradationStage {
 public:
  explicit GaussianNoise(double sigma);
  std::string name() const override { return "rn"; }
  std::string spec() const override;
  void apply(const std::vector<double>& in, std::vector<double>& out) override;
  double sigma() const { return sigma_; }
  void set_sigma(double sigma);

 private:
  double sigma_;
};

// RSM(p): each entry independently becomes 0 with probability p.
class SensorMissing : public DegradationStage {
 public:
  explicit SensorMissing(double p);  // p in [0, 1]
  std::string name() const override { return "rsm"; }
  std::string spec() const override;
  void apply(const std::vector<double>& in, std::vector<double>& out) override;
  double p() const { return p_; }
  void set_p(double p);

 private:
  double p_;
};

// DLY(k): the observation arrives k steps late. Until k observations of the episode have been
// seen, the episode's first observation is repeated (the sensor has nothing newer yet).
class Delay : public DegradationStage {
 public:
  explicit Delay(int k);  // k >= 0
  std::string name() const override { return "dly"; }
  std::string spec() const override;
  void begin_episode() override;
  void apply(const std::vector<double>& in, std::vector<double>& out) override;
  void save_episode(StateWriter& out) const override;
  void load_episode(StateReader& in) override;
  int k() const { return k_; }

 private:
  int k_;
  std::vector<std::vector<double>> ring_;  // (k + 1) x obs_dim: input t is kept at t % (k + 1)
  long count_ = 0;                         // inputs seen in this episode
};

}  // namespace core
}  // namespace pomdp_rl
