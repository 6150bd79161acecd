// A chain of degradation stages built from a short spec or YAML, seeded from the run seed.
//
// Spec grammar: "mdp" (no stage) or stages joined by '+', each "name[:key=value[,key=value]]"
// with a name and parameters of the registry (stages.h), e.g. "rv", "rn:sigma=0.1",
// "rv+flk:p=0.2", "bias:sigma=0.05,tau=200". A spec ending in .yaml/.yml names a file holding
// either such a string under `variant:` or a list of stages: `stages: [{stage: rn, sigma: 0.05}]`.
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

// Parses a spec string (or a YAML file, see above); throws std::invalid_argument naming
// the field "variant" and the allowed values.
std::vector<StageSpec> parse_variant(const std::string& spec);
// Parses a YAML node: a spec string, or a list of {stage: name, key: value...} maps.
std::vector<StageSpec> parse_variant_yaml(const YAML::Node& node);
// The variant by content: its stages in canonical form with every parameter, defaults included
// ("rn" gives "rn:sigma=0.1"; a YAML file gives the stages it holds); "mdp" for none.
std::string resolved_variant(const std::string& spec);

class DegradationChain {
 public:
  // Builds the chain for observations with `input_layout`; stages are seeded from `run_seed`
  // with stream names "<role>/degrade/<index>/<stage name>".
  DegradationChain(const std::vector<StageSpec>& stages, const ObservationLayout& input_layout,
                   std::uint64_t run_seed = 0, const std::string& role = "train");

  void seed(std::uint64_t run_seed, const std::string& role);
  void begin_episode();
  // Applies every stage in order; the result stays valid until the next call.
  const std::vector<double>& apply(const std::vector<double>& observation);

  const ObservationLayout& input_layout() const { return input_layout_; }
  const ObservationLayout& output_layout() const { return output_layout_; }
  std::string spec() const;  // canonical, "mdp" when empty
  std::size_t size() const { return stages_.size(); }
  DegradationStage& stage(std::size_t i) { return *stages_[i]; }
  const DegradationStage& stage(std::size_t i) const { return *stages_[i]; }

 private:
  std::vector<std::unique_ptr<DegradationStage>> stages_;
  ObservationLayout input_layout_;
  ObservationLayout output_layout_;
  std::vector<std::vector<double>> buffers_;  // one output buffer per stage
};

}  // namespace degradation
}  // namespace pomdp_rl
