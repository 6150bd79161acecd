// Partial-observability transforms ("degradation stages") and their registry, the one place where
// stage names, parameters, ranges and defaults live. The paper's stages (remove velocity,
// flicker, Gaussian noise, random sensor missing) and three sensor faults it lacks (delay,
// quantisation, a drifting bias). Each stage sees only the observation vector and its layout,
// owns its random stream, and is applied to every observation of an episode, the reset
// observation included.
//
// A new stage is a class and a row of the registry, both in stages.cpp; the parser, the chain,
// the nodelets and their dynamic_reconfigure, the train tool's --describe and the Python tools
// take it from there.
//
// The agent-side observers (observers.h) are stages too, in a table of their own: what a stage
// is, its spec grammar, its checks and its chain are the same for both tables (StageTable).
#pragma once

#include "pomdp_rl/base/layers.h"

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/base/random.h"
#include "pomdp_rl/base/state_io.h"
#include "pomdp_rl/base/observation_layout.h"

namespace pomdp_rl {
namespace degradation {

struct StageType;
struct StageTable;

class DegradationStage {
 public:
  virtual ~DegradationStage() = default;

  // Its row's name in its table (stage_types(), observer_types()).
  virtual std::string name() const = 0;
  // Its row: set by the table that made it (StageTable::make).
  const StageType& type() const;
  // Its parameters' current values, by name (the registry's).
  virtual std::map<std::string, double> parameters() const { return {}; }
  // The canonical spec text, e.g. "flk:p=0.2"; parsing it gives the same stage.
  std::string spec() const;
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
  // Changes a parameter that the registry marks run_time, from the next apply() on. The value
  // must have passed check_stage_spec; a parameter that is not run_time throws std::logic_error.
  virtual void set_parameter(const std::string& name, double value);
  // What the stage holds of the episode in progress, beyond its random stream (which its owner
  // saves): a checkpoint taken mid-episode resumes with it.
  virtual void save_episode(StateWriter&) const {}
  virtual void load_episode(StateReader&) {}

 protected:
  RandomStream rng_;

 private:
  friend struct StageTable;
  const StageType* type_ = nullptr;
};

// One parameter of a stage: its values are [min, max] (either end may be infinite), integers
// only where `integer`.
struct StageParameter {
  std::string name;
  double default_value = 0.0;
  double min = 0.0;
  double max = 0.0;
  bool min_open = false;  // (min, max]: min itself is not allowed
  bool integer = false;
  bool run_time = false;  // may change while the stage runs (the nodelets' dynamic_reconfigure)
  std::string description;
};

struct StageSpec {
  std::string name;                      // a registered stage name
  std::map<std::string, double> params;  // e.g. {"p": 0.2}
};

struct StageType {
  std::string name;         // the spec name, the paper's short form where it has one
  std::string description;  // one line, for --describe and the docs
  std::vector<StageParameter> parameters;
  // Builds the stage from a spec that check_stage_spec has completed.
  std::function<std::unique_ptr<DegradationStage>(const StageSpec&)> make;
};

// A table of stages: the degradations (degradation_table(): the option "variant", none "mdp") or
// the observers (observer_table() in observers.h: the option "observer", none "none").
struct StageTable {
  std::string field;   // the option a list of its stages is given in; every message names it
  std::string none;    // the spec of no stage at all
  std::string stream;  // the random streams' middle part, "<role>/<stream>/<index>/<name>"
  std::string example;  // a stage's name, for the messages' "such as"
  std::vector<StageType> types;  // in the order of the docs and --describe

  // The row called `name`; an unknown name throws std::invalid_argument naming `field` and listing
  // `none` and every name.
  const StageType& type(const std::string& name) const;
  // "mdp, rv, flk, ...": what a stage of this table may be called.
  std::string allowed_names() const;
  // The spec with its name checked, its parameters checked against their ranges (throws
  // std::invalid_argument naming "stage:parameter" and the range) and the missing ones defaulted.
  StageSpec check(StageSpec spec) const;
  // check(), then the row's factory.
  std::unique_ptr<DegradationStage> make(const StageSpec& spec) const;
};

// The degradation stages.
const StageTable& degradation_table();

// For a table's rows: a real parameter, which may change while the stage runs (the nodelets'
// dynamic_reconfigure), and an integer one, which sizes the stage and is fixed at its start.
StageParameter real_parameter(std::string name, std::string description, double default_value, double min,
                              double max);
StageParameter integer_parameter(std::string name, std::string description, double default_value, double min,
                                 double max);
// A real parameter whose lower end is excluded, (min, max].
StageParameter open_parameter(std::string name, std::string description, double default_value, double min,
                              double max);

// A stage whose parameters are all real values kept by name (what most stages are).
class ParameterizedStage : public DegradationStage {
 public:
  explicit ParameterizedStage(const StageSpec& spec) : name_(spec.name), values_(spec.params) {}
  std::string name() const override { return name_; }
  std::map<std::string, double> parameters() const override { return values_; }
  void set_parameter(const std::string& name, double value) override;

 protected:
  double value(const std::string& name) const { return values_.at(name); }
  virtual void changed() {}  // after set_parameter

 private:
  std::string name_;
  std::map<std::string, double> values_;
};

// A row's factory for a stage class built from its spec.
template <typename Stage>
std::function<std::unique_ptr<DegradationStage>(const StageSpec&)> factory() {
  return [](const StageSpec& spec) { return std::make_unique<Stage>(spec); };
}
// Every stage, in the order of the docs and --describe.
const std::vector<StageType>& stage_types();
// degradation_table()'s type(), allowed_names(), check() and make().
const StageType& stage_type(const std::string& name);
std::string allowed_stage_names();
StageSpec check_stage_spec(StageSpec spec);
std::unique_ptr<DegradationStage> make_stage(const StageSpec& spec);

}  // namespace degradation
}  // namespace pomdp_rl
