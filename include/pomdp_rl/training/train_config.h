// The configuration of a training run: every option with its default (the paper's, see
// docs/training.md), read from YAML and command-line settings, validated before anything runs,
// and written back whole to the run's config.yaml.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/agents/agent.h"
#include "pomdp_rl/agents/off_policy_agent.h"
#include "pomdp_rl/agents/ppo.h"
#include "pomdp_rl/agents/sac.h"
#include "pomdp_rl/agents/td3.h"

namespace pomdp_rl {
namespace core {

// "ppo", "ppo_nstep" (PPO(R(n), R(n))), "td3", "mtd3" (n = 5), "sac", "msac" (n = 5), "lstm_td3".
const std::vector<std::string>& algorithm_names();

struct TrainConfig {
  std::string task = "hopper";
  std::string model_path;           // empty: the package's model
  std::string variant = "mdp";
  std::string reward = "original";  // the learning reward: original, avg:N, sum:N
  std::string algo = "td3";
  std::uint64_t seed = 0;
  long steps = 300000;              // environment steps of training
  long eval_every = 4000;           // evaluate (and checkpoint) every eval_every steps
  int eval_episodes = 5;            // deterministic episodes per evaluation, original reward
  Td3Config td3;                    // td3, mtd3, lstm_td3
  SacConfig sac;                    // sac, msac
  PpoConfig ppo;                    // ppo, ppo_nstep
};

// Builds a config from settings (a YAML map of option: value). Unknown options, options that
// do not apply to the algorithm and bad values throw std::invalid_argument naming the option.
TrainConfig make_train_config(const YAML::Node& settings);
// Every option that applies to config.algo, with its value (what config.yaml holds).
YAML::Node to_yaml(const TrainConfig& config);
// The options that apply to an algorithm, in config.yaml's order.
std::vector<std::string> option_names(const std::string& algo);

std::unique_ptr<Agent> make_agent(const TrainConfig& config, const AgentShape& shape);

}  // namespace core
}  // namespace pomdp_rl
