#include "pomdp_rl/training/provenance.h"
#include "pomdp_rl/training/crc32.h"

#include <mujoco/mujoco.h>
#include <torch/version.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <ctime>
#include <fstream>
#include <iterator>
#include <random>
#include <stdexcept>

#include "pomdp_rl/base/build_info.h"
#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/base/yaml_file.h"
#include "pomdp_rl/tasks/model_files.h"
#include "pomdp_rl/tasks/task_file.h"
#include "pomdp_rl/tasks/tasks.h"
#include "pomdp_rl/training/trainer.h"

// OpenBLAS's description of itself, when OpenBLAS is the BLAS in use (a weak symbol otherwise null).
extern "C" char* openblas_get_config(void) __attribute__((weak));

namespace pomdp_rl {
namespace training {
namespace {


std::string read_file_or_empty(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The CPU model as /proc/cpuinfo names it.
std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
      std::string name = line.substr(line.find(':') + 1);
      name.erase(0, name.find_first_not_of(' '));
      return name;
    }
  return "unknown";
}

// This process's command line, from /proc/self/cmdline (the tool's own arguments, as given).
YAML::Node command_line() {
  YAML::Node command(YAML::NodeType::Sequence);
  const std::string text = read_file_or_empty("/proc/self/cmdline");
  for (std::size_t begin = 0, end; begin < text.size(); begin = end + 1) {
    end = text.find('\0', begin);
    if (end == std::string::npos) end = text.size();
    command.push_back(text.substr(begin, end - begin));
  }
  return command;
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace

std::string new_run_id() {
  std::random_device device;
  const std::uint64_t id = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  char text[17];
  std::snprintf(text, sizeof(text), "%016llx", static_cast<unsigned long long>(id));
  return text;
}

YAML::Node resolved_settings(const TrainConfig& config) {
  YAML::Node node = to_yaml(config);
  node["variant_resolved"] = degradation::resolved_variant(config.variant);
  node["reward_resolved"] = config.reward;
  const bool from_file = !config.task_file.empty();
  std::string model = config.model_path;
  if (model.empty()) model = from_file ? tasks::read_task_file(config.task_file).model : tasks::default_model_path(config.task);
  if (from_file) {
    // A task file by content, wherever it is (the original or the run's copy): what it says but
    // the model's place, which the model file's bytes stand for.
    YAML::Node task = base::load_yaml_file(config.task_file, "task_file");
    task.remove("model");
    YAML::Node content;
    content["crc32"] = crc32_hex(crc32_of(YAML::Dump(task)));
    node["task_file"] = content;
  }
  const std::string bytes = base::read_file(model, "model_path");
  const std::vector<std::string> named = tasks::files_a_model_names(model);
  YAML::Node file;
  // A task file's model is known by its copy's place in the run folder, with the file's copy.
  file["path"] = from_file && config.model_path.empty() ? "task/" + tasks::model_place_in_copy(model, named) : model;
  file["bytes"] = bytes.size();
  file["crc32"] = crc32_hex(crc32_of(bytes));
  // Every file the model names (includes, meshes, textures) by content, wherever it lies.
  for (const auto& name : named) {
    const std::string content = base::read_file((std::filesystem::path(model).parent_path() / name).string(), "model");
    YAML::Node entry;
    entry["bytes"] = content.size();
    entry["crc32"] = crc32_hex(crc32_of(content));
    file["files"][name] = entry;
  }
  node["model_file"] = file;
  return node;
}

YAML::Node build_node() {
  YAML::Node build;
  build["commit"] = base::build_commit();
  build["modified"] = base::build_modified();
  build["id"] = base::build_id();
  return build;
}

YAML::Node new_provenance(const TrainConfig& config, const std::string& run_id, const std::string& note) {
  YAML::Node node;
  node["run_id"] = run_id;
  node["build"] = build_node();
  node["results_format"] = Trainer::kFormatVersion;
  node["checkpoint_format"] = Trainer::kCheckpointVersion;
  YAML::Node versions;
  versions["mujoco"] = mj_versionString();
  versions["libtorch"] = TORCH_VERSION;
  versions["blas"] = openblas_get_config ? std::string(openblas_get_config()) : std::string("unknown");
  versions["compiler"] = std::string("GCC ") + __VERSION__;
  node["versions"] = versions;
  node["cpu"] = cpu_model();
  char host[256] = "";
  ::gethostname(host, sizeof(host) - 1);
  node["host"] = std::string(host);
  node["command"] = command_line();
  node["started_utc"] = utc_now();
  const YAML::Node settings = resolved_settings(config);
  YAML::Node resolved;
  resolved["variant"] = settings["variant_resolved"];
  resolved["reward"] = settings["reward_resolved"];
  if (config.observer != "none") resolved["observer"] = config.observer;  // canonical already
  resolved["model"] = settings["model_file"];
  node["resolved"] = resolved;
  if (!note.empty()) node["note"] = note;
  return node;
}

YAML::Node resume_entry(long step) {
  YAML::Node entry;
  entry["build"] = base::build_id();
  entry["step"] = step;
  entry["utc"] = utc_now();
  return entry;
}

}  // namespace training
}  // namespace pomdp_rl
