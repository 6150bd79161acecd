// The configuration of a training run: every option with its default (the paper's, see
// docs/training.md), read from YAML and command-line settings, validated before anything runs,
// and written back whole to the run's config.yaml.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <yaml-cpp/yaml.h>

#include <any>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/agents/agent.h"
#include "pomdp_rl/agents/off_policy_agent.h"
#include "pomdp_rl/learning/networks.h"

namespace pomdp_rl {
namespace training {

struct TrainConfig {
  std::string task = "hopper";        // a registered task, or the name a task file gives
  // A task given as a file: the file as given, or the run folder's copy; config.yaml holds its
  // place in the run folder (task_file_in_run). Empty: a registered task.
  std::string task_file;
  std::string model_path;           // empty: the package's model
  std::string variant = "mdp";
  std::string observer = "none";    // the agent's observer (degradation/observers.h), canonical
  std::string reward = "original";  // the learning reward: original, avg:N, sum:N
  std::string algo = "td3";
  std::uint64_t seed = 0;
  long steps = 300000;              // environment steps of training
  long eval_every = 4000;           // evaluate (and checkpoint) every eval_every steps
  int eval_episodes = 5;            // deterministic episodes per evaluation, original reward
  long record_every = 0;            // keep every this many training steps in record.f32.gz; 0: none
  // The algorithm's own settings: its family's config struct (Td3Config, SacConfig, PpoConfig),
  // set by its registry row's preset, so that a new family needs no field here.
  std::any algorithm_settings;
  template <typename Settings>
  Settings& settings() { return std::any_cast<Settings&>(algorithm_settings); }
  template <typename Settings>
  const Settings& settings() const { return std::any_cast<const Settings&>(algorithm_settings); }
};

// An algorithm of the registry, the one place where algorithm names, their presets, the
// options that apply to them and the ways to build, validate and export them live. A new
// algorithm is a row of algorithm_types() in train_config.cpp (and its family's options there).
struct AlgorithmType {
  std::string name;         // the algo option's value
  std::string family;       // algorithms of one family are one implementation with other presets
  std::string description;  // one line, for --describe and the docs
  // The report's column: {option} stands for the run's value of the option; multi_step_label,
  // where there is one, labels the runs with n > 1.
  std::string label, multi_step_label;
  std::vector<std::string> option_groups;  // the options that apply: those of these groups
  // Sets the family's settings with their defaults and the algorithm's own (mtd3: n = 5).
  std::function<void(TrainConfig&)> preset;
  // Throws std::invalid_argument naming the first bad setting: the check its agent's constructor
  // makes, so that a bad value is refused before anything runs.
  std::function<void(const TrainConfig&)> validate;
  // The off-policy loop's settings in a config; null for an on-policy algorithm.
  std::function<OffPolicyConfig*(TrainConfig&)> loop;
  std::function<std::unique_ptr<Agent>(const TrainConfig&, const AgentShape&)> make;
  // The deterministic actor of a run's checkpoint folder, for a policy file; null when the actor
  // cannot be deployed as a plain network of the observation (it reads the episode's history).
  std::function<ExportedActor(const TrainConfig&, const AgentShape&, const std::string& checkpoint)> export_actor;
};

// Every algorithm, in the paper's column order, then the studies'.
const std::vector<AlgorithmType>& algorithm_types();
// The registered algorithm; an unknown name throws std::invalid_argument naming the field
// "algo" and listing every registered name.
const AlgorithmType& algorithm_type(const std::string& name);

// An option of the train tool, as --describe gives it.
struct OptionInfo {
  std::string name;
  std::string type;         // string, integer, real, boolean, integer list
  std::string description;
  std::vector<std::string> algorithms;  // those it applies to
};
std::vector<OptionInfo> option_infos();

// Builds a config from settings (a YAML map of option: value). Unknown options, options that
// do not apply to the algorithm and bad values throw std::invalid_argument naming the option.
TrainConfig make_train_config(const YAML::Node& settings);
// Where a run folder keeps its copy of a task file (and the model beside it): task/<name>.yaml.
std::string task_file_in_run(const TrainConfig& config);
// The task the config trains on: its file when it has one, else its registered name.
std::string task_source(const TrainConfig& config);

// Every option that applies to config.algo, with its value (what config.yaml holds).
YAML::Node to_yaml(const TrainConfig& config);
// The options that apply to an algorithm, in config.yaml's order.
std::vector<std::string> option_names(const std::string& algo);

std::unique_ptr<Agent> make_agent(const TrainConfig& config, const AgentShape& shape);
// The off-policy loop settings of config.algo; null for an on-policy algorithm.
const OffPolicyConfig* off_policy_loop(const TrainConfig& config);

}  // namespace training
}  // namespace pomdp_rl
