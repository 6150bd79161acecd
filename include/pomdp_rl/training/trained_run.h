// One verification of a run folder, made by every reader that trusts it: `--resume` and
// `train --check --resume`, `play`, `export` and the ROS agent's play mode. It reads and never
// writes; a refusal is a std::invalid_argument naming the file and the field (the tools' exit 2).
// What it checks (docs/training.md, "Results folder"):
// - no file of the folder is a symbolic link (a link would let a run write, or a reader read,
//   outside it);
// - the checkpoint against its manifest (every file's size and CRC-32), in this build's results
//   and checkpoint formats;
// - the checkpoint is the folder's: its run id is provenance.yaml's, its settings by content
//   (every option, the resolved variant, the task file's copy and the model with every file the
//   model names) are what config.yaml gives now, and provenance.yaml is as the run wrote it;
// - the tables (progress.csv, episodes.csv) hold what the checkpoint vouches for.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "pomdp_rl/agents/agent.h"
#include "pomdp_rl/training/run_folder.h"
#include "pomdp_rl/training/train_config.h"

namespace pomdp_rl {
namespace training {

// A checkpoint that passed every check above.
struct VerifiedCheckpoint {
  std::string dir;  // the checkpoint folder ("" when the run was stopped before its first one)
  YAML::Node state;  // its trainer_state.yaml
  CheckpointManifest manifest;
  long step = 0;
};

// Throws std::invalid_argument naming the entry when a file or folder inside `folder` is a
// symbolic link.
void check_no_links(const std::string& folder);

// The run in `folder` checked against `config` (the options a resume gives, or those of the
// folder's own config.yaml), as above.
VerifiedCheckpoint verify_run_folder(const std::string& folder, const TrainConfig& config);

// A finished or stopped run, to play or export: its config (config.yaml's, with the task file
// read from the run's copy) and its verified checkpoint, which must exist.
struct TrainedRun {
  std::string folder;
  TrainConfig config;
  VerifiedCheckpoint checkpoint;
};
TrainedRun verify_trained_run(const std::string& folder);

// The agent of a verified run's checkpoint, for `shape` (the sizes of the environment it acts on).
std::unique_ptr<Agent> load_trained_agent(const TrainedRun& run, const AgentShape& shape);

// What a resume of the run in `out` checks before it loads anything, without its lock and
// writing nothing: verify_run_folder against the resume's config. Returns the checkpoint's step
// (0 when the run was stopped before its first one).
long check_resumable(const std::string& out, const TrainConfig& config);

// The CRC-32 (hex) of provenance.yaml's recorded fields, everything but the list of resumes
// (which a resume appends to): what a checkpoint binds the file to.
std::string provenance_digest(const std::string& folder);

}  // namespace training
}  // namespace pomdp_rl
