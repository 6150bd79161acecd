#include "pomdp_rl/training/trained_run.h"

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/base/yaml_file.h"
#include "pomdp_rl/training/crc32.h"
#include "pomdp_rl/training/provenance.h"
#include "pomdp_rl/training/trainer.h"

namespace pomdp_rl {
namespace training {
namespace fs = std::filesystem;
namespace {

const char* const kLeftAsItWas = "; the folder is left as it was";

// The counters of a verified checkpoint `dir`, refused when a build of another results or
// checkpoint format wrote it, or, for a run with a training record, when it holds no record size.
YAML::Node checkpoint_state(const std::string& dir, bool recorded) {
  const YAML::Node state = load_yaml_file(dir + "/" + Trainer::kStateFile, "checkpoint");
  if (!state.IsMap() || !state["format_version"] || !state["step"])
    throw std::invalid_argument("checkpoint: " + dir + "/" + Trainer::kStateFile + " has no format_version or step" +
                                kLeftAsItWas);
  if (state["format_version"].as<std::string>() != std::to_string(Trainer::kFormatVersion))
    throw std::invalid_argument("checkpoint: format version " + state["format_version"].as<std::string>() +
                                ", this build reads " + std::to_string(Trainer::kFormatVersion));
  const int checkpoint_version = state["checkpoint_version"] ? state["checkpoint_version"].as<int>() : 2;
  if (checkpoint_version != Trainer::kCheckpointVersion)
    throw std::invalid_argument("checkpoint: " + dir + " has checkpoint format " + std::to_string(checkpoint_version) +
                                (checkpoint_version < 3 ? " (its state stored by position)" : "") +
                                ", this build reads format " + std::to_string(Trainer::kCheckpointVersion) +
                                "; resume, play or export it with the build that wrote it, or start it again");
  if (recorded && !state["record_bytes"])
    throw std::invalid_argument("record_every: " + dir + " has no record size (written without a record)");
  return state;
}

// The run id in a run folder's provenance.yaml ("" without one).
std::string run_id_of(const std::string& folder) {
  const std::string path = folder + "/" + kProvenanceFile;
  if (!fs::exists(path)) return "";
  const YAML::Node provenance = load_yaml_file(path, kProvenanceFile);
  if (!provenance.IsMap() || !provenance["run_id"] || !provenance["run_id"].IsScalar())
    throw std::invalid_argument(std::string(kProvenanceFile) + ": " + path + " has no run_id");
  return provenance["run_id"].Scalar();
}

// Where two settings trees first differ: the field's dotted name and both values as shown in a
// message (a number as it was written: 0.1, not 0.10000000000000001).
struct Difference {
  std::string field, now, saved;
};
std::optional<Difference> first_difference(const YAML::Node& now, const YAML::Node& saved, const std::string& field) {
  const auto shown = [](const YAML::Node& node) {
    if (!node) return std::string("nothing");
    const auto number = node.IsScalar() ? strict_real(node.Scalar()) : std::nullopt;
    return number ? shortest_text(*number) : YAML::Dump(node);
  };
  if (now && saved && now.IsMap() && saved.IsMap()) {
    for (const YAML::Node* side : {&now, &saved})
      for (const auto& kv : *side) {
        const std::string key = kv.first.as<std::string>();
        if (auto found = first_difference(now[key], saved[key], field.empty() ? key : field + "." + key)) return found;
      }
    return std::nullopt;
  }
  if ((now ? YAML::Dump(now) : "") == (saved ? YAML::Dump(saved) : "") && bool(now) == bool(saved)) return std::nullopt;
  return Difference{field, shown(now), shown(saved)};
}

// Refuses a checkpoint that is not this run's: another run's (its run id is not the one of the
// folder's provenance.yaml), one written with other settings (config.yaml edited since, a
// variant, task file or model file changed), naming the first field that differs, or one whose
// provenance.yaml was edited since.
void check_checkpoint_is_the_runs(const YAML::Node& state, const std::string& dir, const std::string& folder,
                                  const YAML::Node& settings) {
  const std::string run_id = run_id_of(folder);
  if (run_id.empty())
    throw std::invalid_argument(std::string(kProvenanceFile) + ": " + folder + "/" + kProvenanceFile +
                                " is missing (the record of the run's build and id, which its checkpoints carry)" +
                                kLeftAsItWas);
  const std::string owner = state["run_id"] ? state["run_id"].as<std::string>() : std::string("none");
  if (owner != run_id)
    throw std::invalid_argument("checkpoint: " + dir + " belongs to run " + owner + ", the run of this folder is " +
                                run_id + " (" + kProvenanceFile + "): a checkpoint of another run is not used" +
                                kLeftAsItWas);
  const auto difference = first_difference(settings, state["settings"], "");
  if (difference)
    throw std::invalid_argument(difference->field + ": the run's checkpoint (" + dir + ") was written with " +
                                difference->saved + ", the run's settings now give " + difference->now +
                                " (config.yaml, a variant, the task file or a model file changed since the run "
                                "started)" + kLeftAsItWas);
  const std::string recorded = state["provenance_crc32"] ? state["provenance_crc32"].as<std::string>() : "none";
  const std::string now = provenance_digest(folder);
  if (recorded != now)
    throw std::invalid_argument(std::string(kProvenanceFile) + ": " + folder + "/" + kProvenanceFile +
                                " gives CRC-32 " + now + " over its recorded fields, the run's checkpoint (" + dir +
                                ") " + recorded + " (edited since the run wrote it)" + kLeftAsItWas);
}

}  // namespace

std::string provenance_digest(const std::string& folder) {
  YAML::Node provenance = load_yaml_file(folder + "/" + kProvenanceFile, kProvenanceFile);
  if (provenance.IsMap()) provenance.remove("resumes");
  return crc32_hex(crc32_of(YAML::Dump(provenance)));
}

void check_no_links(const std::string& folder) {
  std::error_code error;
  for (fs::recursive_directory_iterator it(folder, error), end; !error && it != end; it.increment(error))
    if (it->is_symlink()) {
      const fs::path target = fs::read_symlink(it->path(), error);
      throw std::invalid_argument(fs::relative(it->path(), folder).string() + ": " + it->path().string() +
                                  " is a symbolic link (to " + target.string() +
                                  "); every file of a run folder is its own: a link would be read or written "
                                  "outside the folder" + kLeftAsItWas);
    }
  if (error) throw std::invalid_argument("out: cannot list " + folder + ": " + error.message());
}

VerifiedCheckpoint verify_run_folder(const std::string& folder, const TrainConfig& config) {
  if (!fs::is_directory(folder) || !fs::exists(folder + "/config.yaml"))
    throw std::invalid_argument("out: no run in " + folder + " (it has no config.yaml)");
  check_no_links(folder);
  VerifiedCheckpoint found;
  found.dir = RunFolder::verified_checkpoint(folder, &found.manifest);
  if (found.dir.empty()) return found;
  found.state = checkpoint_state(found.dir, config.record_every > 0);
  check_checkpoint_is_the_runs(found.state, found.dir, folder, resolved_settings(config));
  RunFolder::verify_tables(folder, found.state, found.dir);
  found.step = found.state["step"].as<long>();
  return found;
}

TrainedRun verify_trained_run(const std::string& folder) {
  if (fs::is_directory(folder)) check_no_links(folder);  // config.yaml is read next
  TrainedRun run;
  run.folder = folder;
  run.config = make_train_config(read_run_settings(folder));
  run.checkpoint = verify_run_folder(folder, run.config);
  if (run.checkpoint.dir.empty())
    throw std::invalid_argument("checkpoint: " + folder + "/checkpoint: not found (the run has not evaluated yet, or "
                                "its checkpoint was removed)");
  return run;
}

std::unique_ptr<Agent> load_trained_agent(const TrainedRun& run, const AgentShape& shape) {
  std::unique_ptr<Agent> agent = make_agent(run.config, shape);
  agent->load(run.checkpoint.dir);
  return agent;
}

long check_resumable(const std::string& out, const TrainConfig& config) {
  if (!fs::exists(out + "/config.yaml")) throw std::invalid_argument("out: no run to resume in " + out);
  return verify_run_folder(out, config).step;
}

}  // namespace training
}  // namespace pomdp_rl
