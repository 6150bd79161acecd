// A chain of degradation stages built from a short spec or YAML, seeded from the run seed.
//
// Spec grammar: "mdp" (no stage) or stages joined by '+', each "name[:key=value[,key=value]]"
// with a name and parameters of the registry (stages.h), e.g. "rv", "rn:sigma=0.1",
// "rv+flk:p=0.2", "bias:sigma=0.05,tau=200". A spec ending in .yaml/.yml names a file holding
// either such a string under `variant:` or a list of stages: `stages: [{stage: rn, sigma: 0.05}]`.
// A parameter may also be given by position, in the registry's order: "stack:4" is "stack:k=4".
// The observers (observers.h) use the same grammar and chain, with "none" and `observer:`.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/degradation/stages.h"

namespace YAML {
class Node;
}

namespace pomdp_rl {
namespace degradation {

// Parses a spec string (or a YAML file, see above) of `table`'s stages; throws
// std::invalid_argument naming the table's field ("variant", "observer") and the allowed values.
std::vector<StageSpec> parse_stages(const StageTable& table, const std::string& spec);
// Parses a YAML node: a spec string, or a list of {stage: name, key: value...} maps.
std::vector<StageSpec> parse_stages_yaml(const StageTable& table, const YAML::Node& node);
// The stages by content: each in canonical form with every parameter, defaults included ("rn"
// gives "rn:sigma=0.1"; a YAML file gives the stages it holds); the table's `none` for none.
std::string resolved_stages(const StageTable& table, const std::string& spec);

// The three above for the degradation stages (the option "variant").
std::vector<StageSpec> parse_variant(const std::string& spec);
std::vector<StageSpec> parse_variant_yaml(const YAML::Node& node);
std::string resolved_variant(const std::string& spec);

class DegradationChain {
 public:
  // Builds the chain of `table`'s stages for observations with `input_layout`; stages are seeded
  // from `run_seed` with stream names "<role>/<table.stream>/<index>/<stage name>"
  // ("<role>/degrade/0/rn"). Throws std::invalid_argument (naming the table's field) for a stage
  // that cannot take the layout.
  DegradationChain(const std::vector<StageSpec>& stages, const ObservationLayout& input_layout,
                   std::uint64_t run_seed = 0, const std::string& role = "train",
                   const StageTable& table = degradation_table());

  void seed(std::uint64_t run_seed, const std::string& role);
  void begin_episode();
  // Applies every stage in order; the result stays valid until the next call.
  const std::vector<double>& apply(const std::vector<double>& observation);

  const ObservationLayout& input_layout() const { return input_layout_; }
  const ObservationLayout& output_layout() const { return output_layout_; }
  std::string spec() const;  // canonical, the table's none ("mdp") when empty
  // Every stage's random stream and episode in progress, for checkpoints; load_state reads them
  // back into a chain of the same stages (else it fails, naming `what`).
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in, const std::string& what);
  std::size_t size() const { return stages_.size(); }
  DegradationStage& stage(std::size_t i) { return *stages_[i]; }
  const DegradationStage& stage(std::size_t i) const { return *stages_[i]; }

 private:
  const StageTable* table_;
  std::vector<std::unique_ptr<DegradationStage>> stages_;
  ObservationLayout input_layout_;
  ObservationLayout output_layout_;
  std::vector<std::vector<double>> buffers_;  // one output buffer per stage
};

}  // namespace degradation
}  // namespace pomdp_rl
