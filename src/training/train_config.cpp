#include "pomdp_rl/training/train_config.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <set>
#include <stdexcept>

#include "pomdp_rl/agents/lstm_td3.h"
#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/core/reward_accumulator.h"
#include "pomdp_rl/tasks/tasks.h"

namespace pomdp_rl {
namespace core {
namespace {

const std::set<std::string> kAll = {"ppo", "ppo_nstep", "td3", "mtd3", "sac", "msac", "lstm_td3"};
const std::set<std::string> kOffPolicy = {"td3", "mtd3", "sac", "msac", "lstm_td3"};
const std::set<std::string> kTd3 = {"td3", "mtd3", "lstm_td3"};
const std::set<std::string> kSac = {"sac", "msac"};
const std::set<std::string> kPpo = {"ppo", "ppo_nstep"};

// The off-policy loop settings of the config's algorithm.
OffPolicyConfig& loop_of(TrainConfig& c) { return kSac.count(c.algo) ? c.sac.loop : c.td3.loop; }
const OffPolicyConfig& loop_of(const TrainConfig& c) { return kSac.count(c.algo) ? c.sac.loop : c.td3.loop; }

struct Option {
  std::string name;
  std::set<std::string> algos;
  std::function<void(TrainConfig&, const YAML::Node&)> set;
  std::function<YAML::Node(const TrainConfig&)> get;
};

template <typename T>
T as(const YAML::Node& node, const std::string& name) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(name + ": cannot read '" + YAML::Dump(node) + "' as the expected type");
  }
}

// An option stored in one field; `field` maps the config to it.
template <typename T>
Option option(const std::string& name, std::set<std::string> algos, std::function<T&(TrainConfig&)> field) {
  return {name, std::move(algos),
          [=](TrainConfig& c, const YAML::Node& n) { field(c) = as<T>(n, name); },
          [=](const TrainConfig& c) { return YAML::Node(field(const_cast<TrainConfig&>(c))); }};
}

const std::vector<Option>& options() {
  static const std::vector<Option> table = {
      option<std::string>("task", kAll, [](TrainConfig& c) -> std::string& { return c.task; }),
      option<std::string>("model_path", kAll, [](TrainConfig& c) -> std::string& { return c.model_path; }),
      option<std::string>("variant", kAll, [](TrainConfig& c) -> std::string& { return c.variant; }),
      option<std::string>("reward", kAll, [](TrainConfig& c) -> std::string& { return c.reward; }),
      option<std::string>("algo", kAll, [](TrainConfig& c) -> std::string& { return c.algo; }),
      option<std::uint64_t>("seed", kAll, [](TrainConfig& c) -> std::uint64_t& { return c.seed; }),
      option<long>("steps", kAll, [](TrainConfig& c) -> long& { return c.steps; }),
      option<long>("eval_every", kAll, [](TrainConfig& c) -> long& { return c.eval_every; }),
      option<int>("eval_episodes", kAll, [](TrainConfig& c) -> int& { return c.eval_episodes; }),
      // the off-policy loop
      option<long>("start_steps", kOffPolicy, [](TrainConfig& c) -> long& { return loop_of(c).start_steps; }),
      option<long>("update_after", kOffPolicy, [](TrainConfig& c) -> long& { return loop_of(c).update_after; }),
      option<int>("update_every", kOffPolicy, [](TrainConfig& c) -> int& { return loop_of(c).update_every; }),
      option<int>("batch_size", kOffPolicy, [](TrainConfig& c) -> int& { return loop_of(c).batch_size; }),
      option<std::size_t>("replay_size", kOffPolicy, [](TrainConfig& c) -> std::size_t& { return loop_of(c).replay_size; }),
      option<double>("gamma", kOffPolicy, [](TrainConfig& c) -> double& { return loop_of(c).gamma; }),
      option<double>("polyak", kOffPolicy, [](TrainConfig& c) -> double& { return loop_of(c).polyak; }),
      option<int>("n", kOffPolicy, [](TrainConfig& c) -> int& { return loop_of(c).n; }),
      option<std::vector<int>>("hidden", {"td3", "mtd3", "sac", "msac"},
                               [](TrainConfig& c) -> std::vector<int>& { return loop_of(c).hidden; }),
      // TD3 and LSTM-TD3
      option<double>("pi_lr", kTd3, [](TrainConfig& c) -> double& { return c.td3.pi_lr; }),
      option<double>("q_lr", kTd3, [](TrainConfig& c) -> double& { return c.td3.q_lr; }),
      option<double>("act_noise", kTd3, [](TrainConfig& c) -> double& { return c.td3.act_noise; }),
      option<double>("target_noise", kTd3, [](TrainConfig& c) -> double& { return c.td3.target_noise; }),
      option<double>("noise_clip", kTd3, [](TrainConfig& c) -> double& { return c.td3.noise_clip; }),
      option<int>("policy_delay", kTd3, [](TrainConfig& c) -> int& { return c.td3.policy_delay; }),
      option<int>("history", {"lstm_td3"}, [](TrainConfig& c) -> int& { return c.td3.history; }),
      option<int>("width", {"lstm_td3"}, [](TrainConfig& c) -> int& { return c.td3.width; }),
      // SAC
      option<double>("lr", kSac, [](TrainConfig& c) -> double& { return c.sac.lr; }),
      option<double>("alpha", kSac, [](TrainConfig& c) -> double& { return c.sac.alpha; }),
      option<bool>("automatic_alpha", kSac, [](TrainConfig& c) -> bool& { return c.sac.automatic_alpha; }),
      // PPO
      option<int>("steps_per_epoch", kPpo, [](TrainConfig& c) -> int& { return c.ppo.steps_per_epoch; }),
      option<int>("pi_iters", kPpo, [](TrainConfig& c) -> int& { return c.ppo.pi_iters; }),
      option<int>("vf_iters", kPpo, [](TrainConfig& c) -> int& { return c.ppo.vf_iters; }),
      option<double>("target_kl", kPpo, [](TrainConfig& c) -> double& { return c.ppo.target_kl; }),
      option<double>("pi_lr", kPpo, [](TrainConfig& c) -> double& { return c.ppo.pi_lr; }),
      option<double>("vf_lr", kPpo, [](TrainConfig& c) -> double& { return c.ppo.vf_lr; }),
      option<double>("clip", kPpo, [](TrainConfig& c) -> double& { return c.ppo.clip; }),
      option<double>("gamma", kPpo, [](TrainConfig& c) -> double& { return c.ppo.gamma; }),
      option<double>("lam", {"ppo"}, [](TrainConfig& c) -> double& { return c.ppo.lam; }),
      option<double>("log_std_init", kPpo, [](TrainConfig& c) -> double& { return c.ppo.log_std_init; }),
      option<std::vector<int>>("hidden", kPpo, [](TrainConfig& c) -> std::vector<int>& { return c.ppo.hidden; }),
      option<int>("n", {"ppo_nstep"}, [](TrainConfig& c) -> int& { return c.ppo.n; }),
      option<std::string>("pi_output", kPpo, [](TrainConfig& c) -> std::string& { return c.ppo.pi_output; }),
  };
  return table;
}

std::string join(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

}  // namespace

const std::vector<std::string>& algorithm_names() {
  static const std::vector<std::string> names = {"ppo", "ppo_nstep", "td3", "mtd3", "sac", "msac", "lstm_td3"};
  return names;
}

std::vector<std::string> option_names(const std::string& algo) {
  std::vector<std::string> names;
  for (const auto& o : options())
    if (o.algos.count(algo)) names.push_back(o.name);
  return names;
}

TrainConfig make_train_config(const YAML::Node& settings) {
  if (settings && !settings.IsNull() && !settings.IsMap())
    throw std::invalid_argument("config: expected a map of option: value");
  TrainConfig config;
  if (settings["algo"]) config.algo = as<std::string>(settings["algo"], "algo");
  if (!kAll.count(config.algo))
    throw std::invalid_argument("algo: unknown algorithm '" + config.algo + "' (allowed: " + join(algorithm_names()) + ")");
  // The multi-step forms default to the paper's n = 5; LSTM-TD3 reads 5 previous steps.
  if (config.algo == "mtd3") config.td3.loop.n = 5;
  if (config.algo == "msac") config.sac.loop.n = 5;
  if (config.algo == "lstm_td3") config.td3.history = 5;
  if (config.algo == "ppo_nstep") config.ppo.returns = PpoReturns::kNStep;

  for (const auto& kv : settings) {
    const std::string name = kv.first.as<std::string>();
    bool known = false, applied = false;
    for (const auto& o : options()) {
      if (o.name != name) continue;
      known = true;
      if (!o.algos.count(config.algo)) continue;
      o.set(config, kv.second);
      applied = true;
    }
    if (!known) throw std::invalid_argument(name + ": unknown option");
    if (!applied)
      throw std::invalid_argument(name + ": does not apply to algorithm '" + config.algo + "' (its options: " +
                                  join(option_names(config.algo)) + ")");
  }

  if (std::find(task_names().begin(), task_names().end(), config.task) == task_names().end())
    throw std::invalid_argument("task: unknown task '" + config.task + "' (allowed: " + join(task_names()) + ")");
  const auto positive = [](const std::string& name, double value) {
    if (!(value > 0)) throw std::invalid_argument(name + ": must be > 0, got " + YAML::Dump(YAML::Node(value)));
  };
  const auto layers = [](const std::vector<int>& hidden) {
    std::string sizes;
    for (int units : hidden) sizes += (sizes.empty() ? "" : ", ") + std::to_string(units);
    for (int units : hidden)
      if (units < 1) throw std::invalid_argument("hidden: every layer needs at least 1 unit, got [" + sizes + "]");
  };
  if (kTd3.count(config.algo)) {
    positive("pi_lr", config.td3.pi_lr);
    positive("q_lr", config.td3.q_lr);
    layers(config.td3.loop.hidden);
  } else if (kSac.count(config.algo)) {
    positive("lr", config.sac.lr);
    layers(config.sac.loop.hidden);
  } else {
    positive("pi_lr", config.ppo.pi_lr);
    positive("vf_lr", config.ppo.vf_lr);
    layers(config.ppo.hidden);
    if (config.ppo.pi_output != "tanh" && config.ppo.pi_output != "linear")
      throw std::invalid_argument("pi_output: unknown output '" + config.ppo.pi_output + "' (allowed: tanh, linear)");
  }
  if (kOffPolicy.count(config.algo) && loop_of(config).replay_size < 1)
    throw std::invalid_argument("replay_size: must be >= 1");
  if (config.steps < 1) throw std::invalid_argument("steps: must be >= 1");
  if (config.eval_every < 1) throw std::invalid_argument("eval_every: must be >= 1");
  if (config.eval_episodes < 1) throw std::invalid_argument("eval_episodes: must be >= 1");
  if (kOffPolicy.count(config.algo) && loop_of(config).n < 1)
    throw std::invalid_argument("n: must be >= 1, got " + std::to_string(loop_of(config).n));
  if (config.algo == "ppo_nstep" && config.ppo.n < 1)
    throw std::invalid_argument("n: must be >= 1, got " + std::to_string(config.ppo.n));
  if (config.algo == "lstm_td3" && config.td3.history < 1)
    throw std::invalid_argument("history: must be >= 1, got " + std::to_string(config.td3.history));
  if (config.algo == "lstm_td3" && config.td3.width < 1)
    throw std::invalid_argument("width: must be >= 1, got " + std::to_string(config.td3.width));
  for (const auto& stage : parse_variant(config.variant)) make_stage(stage);  // names "variant"
  parse_reward_shaping(config.reward);  // throws naming "reward"
  return config;
}

YAML::Node to_yaml(const TrainConfig& config) {
  YAML::Node node(YAML::NodeType::Map);
  for (const auto& o : options())
    if (o.algos.count(config.algo)) node[o.name] = o.get(config);
  return node;
}

namespace {

// Refuses a replay this machine cannot hold, before allocating it.
void check_replay_fits(const TrainConfig& config, const AgentShape& shape) {
  if (!kOffPolicy.count(config.algo)) return;
  const double bytes_per_transition = 4.0 * (2 * shape.obs_dim + shape.act_dim + 1) + 2 + 8;
  const double needed = bytes_per_transition * static_cast<double>(loop_of(config).replay_size);
  const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (memory > 0 && needed > memory) {
    char text[256];
    std::snprintf(text, sizeof(text), "replay_size: %zu transitions need %.1f GiB, more than this machine's %.1f GiB",
                  loop_of(config).replay_size, needed / (1 << 30), memory / (1 << 30));
    throw std::invalid_argument(text);
  }
}

}  // namespace

std::unique_ptr<Agent> make_agent(const TrainConfig& config, const AgentShape& shape) {
  check_replay_fits(config, shape);
  if (config.algo == "ppo" || config.algo == "ppo_nstep") return std::make_unique<Ppo>(shape, config.ppo, config.seed);
  if (config.algo == "sac" || config.algo == "msac") return std::make_unique<Sac>(shape, config.sac, config.seed);
  if (config.algo == "lstm_td3")
    return std::make_unique<Td3>(shape, config.td3, config.seed, lstm_td3_networks(shape, config.td3.width));
  return std::make_unique<Td3>(shape, config.td3, config.seed);
}

}  // namespace core
}  // namespace pomdp_rl
