// Who made a run and from what (docs/training.md, "Provenance"): the run's provenance.yaml,
// written by the train tool when the run starts and never rewritten but to list a resume. It
// holds the build (commit, modified tree, build id), the results and checkpoint formats, the
// MuJoCo, libtorch, BLAS and compiler versions, the CPU, the command line, and the run's settings
// resolved by content (the variant with every stage parameter, the reward, the model file's size
// and CRC-32), with a run id that the run's checkpoints carry, so that a checkpoint copied into
// another run's folder is refused.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <yaml-cpp/yaml.h>

#include <string>

#include "pomdp_rl/training/train_config.h"

namespace pomdp_rl {
namespace training {

constexpr const char* kProvenanceFile = "provenance.yaml";

// A fresh run id: 16 hex digits from the system's random device.
std::string new_run_id();

// What the run's settings are by content, beyond config.yaml's options: every option (with the
// seed), the variant in canonical form with each stage's parameters ("rn:sigma=0.1"), the reward,
// and the model file's path, size and CRC-32. Throws std::invalid_argument naming "model_path"
// when the model file cannot be read. Its dump is what a checkpoint compares on resume.
YAML::Node resolved_settings(const TrainConfig& config);

// The provenance of a new run with `run_id`, for its provenance.yaml; `note`, when not empty,
// goes in as it is.
YAML::Node new_provenance(const TrainConfig& config, const std::string& run_id, const std::string& note = "");

// This program's build as provenance.yaml states it: {commit, modified, id}.
YAML::Node build_node();
// The entry provenance.yaml's `resumes` list gets when this build resumes the run at `step`.
YAML::Node resume_entry(long step);

}  // namespace training
}  // namespace pomdp_rl
