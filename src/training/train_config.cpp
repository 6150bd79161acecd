#include "pomdp_rl/training/train_config.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <type_traits>

#include "pomdp_rl/agents/lstm_td3.h"
#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/agents/ppo.h"
#include "pomdp_rl/agents/sac.h"
#include "pomdp_rl/agents/td3.h"
#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/degradation/observers.h"
#include "pomdp_rl/environment/reward_accumulator.h"
#include "pomdp_rl/tasks/task_file.h"
#include "pomdp_rl/tasks/tasks.h"

namespace pomdp_rl {
namespace training {
namespace {

// The families' settings in a config (the options of a family's group apply only to its
// algorithms, so these never meet another family's settings).
Td3Config& td3(TrainConfig& c) { return c.settings<Td3Config>(); }
SacConfig& sac(TrainConfig& c) { return c.settings<SacConfig>(); }
PpoConfig& ppo(TrainConfig& c) { return c.settings<PpoConfig>(); }

// The off-policy loop settings of the config's algorithm (an option of the "off_policy" group
// applies only to algorithms that have one).
OffPolicyConfig& loop_of(TrainConfig& c) {
  const auto loop = algorithm_type(c.algo).loop;
  if (!loop) throw std::logic_error("algo: '" + c.algo + "' has no off-policy loop");
  return *loop(c);
}
const OffPolicyConfig& loop_of(const TrainConfig& c) { return loop_of(const_cast<TrainConfig&>(c)); }

bool in_group(const std::string& algo, const std::string& group) {
  const auto& groups = algorithm_type(algo).option_groups;
  return std::find(groups.begin(), groups.end(), group) != groups.end();
}

struct Option {
  std::string name;
  std::string group;  // it applies to the algorithms with this option group
  std::string type;
  std::string description;
  std::function<void(TrainConfig&, const YAML::Node&)> set;
  std::function<YAML::Node(const TrainConfig&)> get;
};

// One number as the tools write it (base/strict_number.h): " 5", "0x10" and ".inf" are refused
// here as on the command line, and an integer that does not fit T is refused, not wrapped.
template <typename T>
T number(const YAML::Node& node, const std::string& name) {
  if (!node.IsScalar()) throw std::invalid_argument(name + ": expected a number, got " + YAML::Dump(node));
  const std::string& text = node.Scalar();
  if constexpr (std::is_floating_point_v<T>) {
    return static_cast<T>(parse_real(name, text));
  } else if constexpr (std::is_unsigned_v<T>) {
    const std::uint64_t value = parse_unsigned(name, text);
    if (value > std::numeric_limits<T>::max())
      throw std::invalid_argument(name + ": " + text + " is too large (at most " +
                                  std::to_string(std::numeric_limits<T>::max()) + ")");
    return static_cast<T>(value);
  } else {
    const long long value = parse_integer(name, text);
    if (value < std::numeric_limits<T>::min() || value > std::numeric_limits<T>::max())
      throw std::invalid_argument(name + ": " + text + " is out of range [" + std::to_string(std::numeric_limits<T>::min()) +
                                  ", " + std::to_string(std::numeric_limits<T>::max()) + "]");
    return static_cast<T>(value);
  }
}

template <typename T>
T as(const YAML::Node& node, const std::string& name) {
  if constexpr (std::is_same_v<T, std::string>) {
    if (!node.IsScalar()) throw std::invalid_argument(name + ": expected a string, got " + YAML::Dump(node));
    return node.Scalar();
  } else if constexpr (std::is_same_v<T, bool>) {
    if (node.IsScalar() && (node.Scalar() == "true" || node.Scalar() == "false")) return node.Scalar() == "true";
    throw std::invalid_argument(name + ": must be true or false, got " + YAML::Dump(node));
  } else if constexpr (std::is_arithmetic_v<T>) {
    return number<T>(node, name);
  } else {  // an integer list
    if (!node.IsSequence()) throw std::invalid_argument(name + ": expected a list of integers such as [256, 256], got " +
                                                        YAML::Dump(node));
    T values;
    for (std::size_t i = 0; i < node.size(); ++i)
      values.push_back(number<typename T::value_type>(node[i], name + "[" + std::to_string(i) + "]"));
    return values;
  }
}

template <typename T>
std::string type_name() {
  if constexpr (std::is_same_v<T, std::string>) return "string";
  else if constexpr (std::is_same_v<T, bool>) return "boolean";
  else if constexpr (std::is_integral_v<T>) return "integer";
  else if constexpr (std::is_floating_point_v<T>) return "real";
  else return "integer list";
}

// An option stored in one field; `field` maps the config to it.
template <typename T>
Option option(const std::string& name, const std::string& group, const std::string& description,
              std::function<T&(TrainConfig&)> field) {
  return {name, group, type_name<T>(), description,
          [=](TrainConfig& c, const YAML::Node& n) { field(c) = as<T>(n, name); },
          [=](const TrainConfig& c) { return YAML::Node(field(const_cast<TrainConfig&>(c))); }};
}

#define FIELD(type, expression) [](TrainConfig & c) -> type& { return expression; }

// Every option, in config.yaml's order. Groups: run (every algorithm), off_policy, mlp (the
// off-policy networks' hidden layers), td3, lstm, sac, ppo, gae, nstep_returns.
const std::vector<Option>& options() {
  static const std::vector<Option> table = {
      option<std::string>("task", "run", "the task (see tasks), or a task file (docs/tasks.md)", FIELD(std::string, c.task)),
      option<std::string>("task_file", "run",
                          "the task file of a task given as a file: the run folder's copy (written by train)",
                          FIELD(std::string, c.task_file)),
      option<std::string>("model_path", "run", "an MJCF file of the same robot; empty: the package's model",
                          FIELD(std::string, c.model_path)),
      option<std::string>("variant", "run", "the partial-observability variant: mdp or stages joined by '+' (see stages)",
                          FIELD(std::string, c.variant)),
      option<std::string>("observer", "run",
                          "the agent's observer of what it sees: none or observers joined by '+' (see observers)",
                          FIELD(std::string, c.observer)),
      option<std::string>("reward", "run", "the learning reward (see reward_forms); evaluation uses the original",
                          FIELD(std::string, c.reward)),
      option<std::string>("algo", "run", "the algorithm (see algorithms)", FIELD(std::string, c.algo)),
      option<std::uint64_t>("seed", "run", "the run seed; every random stream derives from it", FIELD(std::uint64_t, c.seed)),
      option<long>("steps", "run", "environment steps of training", FIELD(long, c.steps)),
      option<long>("eval_every", "run", "evaluate (and checkpoint) every this many steps", FIELD(long, c.eval_every)),
      option<int>("eval_episodes", "run", "deterministic episodes per evaluation", FIELD(int, c.eval_episodes)),
      option<long>("record_every", "run",
                   "keep a thinned record of training (record.f32.gz): every this many steps; 0: none",
                   FIELD(long, c.record_every)),
      option<long>("start_steps", "off_policy", "uniformly random actions for the first this many steps",
                   FIELD(long, loop_of(c).start_steps)),
      option<long>("update_after", "off_policy", "no updates before this many steps", FIELD(long, loop_of(c).update_after)),
      option<int>("update_every", "off_policy", "every this many steps, as many gradient steps",
                  FIELD(int, loop_of(c).update_every)),
      option<int>("batch_size", "off_policy", "transitions per gradient step", FIELD(int, loop_of(c).batch_size)),
      option<std::size_t>("replay_size", "off_policy", "transitions the replay holds", FIELD(std::size_t, loop_of(c).replay_size)),
      option<double>("gamma", "off_policy", "discount", FIELD(double, loop_of(c).gamma)),
      option<double>("polyak", "off_policy", "target <- polyak target + (1 - polyak) online", FIELD(double, loop_of(c).polyak)),
      option<int>("n", "off_policy", "steps of the n-step target (MTD3(n), MSAC(n) when > 1)", FIELD(int, loop_of(c).n)),
      option<std::vector<int>>("hidden", "mlp", "hidden layer sizes of the actor and critics",
                               FIELD(std::vector<int>, loop_of(c).hidden)),
      option<double>("pi_lr", "td3", "actor learning rate", FIELD(double, td3(c).pi_lr)),
      option<double>("q_lr", "td3", "critic learning rate", FIELD(double, td3(c).q_lr)),
      option<double>("act_noise", "td3", "std of the exploration noise on actions", FIELD(double, td3(c).act_noise)),
      option<double>("target_noise", "td3", "std of the target policy smoothing noise", FIELD(double, td3(c).target_noise)),
      option<double>("noise_clip", "td3", "bound of the target policy smoothing noise", FIELD(double, td3(c).noise_clip)),
      option<int>("policy_delay", "td3", "critic updates per actor update", FIELD(int, td3(c).policy_delay)),
      option<int>("history", "lstm", "previous (observation, action) pairs the networks read", FIELD(int, td3(c).history)),
      option<int>("width", "lstm", "units of every layer of the memory, current and combined branches",
                  FIELD(int, td3(c).width)),
      option<double>("lr", "sac", "learning rate of the actor and critics", FIELD(double, sac(c).lr)),
      option<double>("alpha", "sac", "entropy coefficient (its start with automatic_alpha)", FIELD(double, sac(c).alpha)),
      option<bool>("automatic_alpha", "sac", "tune alpha towards entropy -act_dim", FIELD(bool, sac(c).automatic_alpha)),
      option<int>("steps_per_epoch", "ppo", "environment steps per policy update", FIELD(int, ppo(c).steps_per_epoch)),
      option<int>("pi_iters", "ppo", "policy gradient steps per epoch (stopped early at 1.5 target_kl)",
                  FIELD(int, ppo(c).pi_iters)),
      option<int>("vf_iters", "ppo", "value gradient steps per epoch", FIELD(int, ppo(c).vf_iters)),
      option<double>("target_kl", "ppo", "KL divergence that stops the policy iterations at 1.5 x", FIELD(double, ppo(c).target_kl)),
      option<double>("pi_lr", "ppo", "policy learning rate", FIELD(double, ppo(c).pi_lr)),
      option<double>("vf_lr", "ppo", "value learning rate", FIELD(double, ppo(c).vf_lr)),
      option<double>("clip", "ppo", "clip ratio epsilon", FIELD(double, ppo(c).clip)),
      option<double>("gamma", "ppo", "discount", FIELD(double, ppo(c).gamma)),
      option<double>("lam", "gae", "lambda of GAE(lambda)", FIELD(double, ppo(c).lam)),
      option<double>("log_std_init", "ppo", "initial log std of the Gaussian policy", FIELD(double, ppo(c).log_std_init)),
      option<std::vector<int>>("hidden", "ppo", "hidden layer sizes of the policy and value networks",
                               FIELD(std::vector<int>, ppo(c).hidden)),
      option<int>("n", "nstep_returns", "steps of the n-step return that replaces the lambda-return", FIELD(int, ppo(c).n)),
      option<std::string>("pi_output", "ppo", "the policy mean: tanh (squashed, the authors') or linear",
                          FIELD(std::string, ppo(c).pi_output)),
  };
  return table;
}

#undef FIELD

// The parts of a registry row that follow from the family's settings type and agent class.
// A preset: the settings at their defaults, then what the algorithm changes (`own`).
template <typename Settings>
std::function<void(TrainConfig&)> preset(std::function<void(Settings&)> own = nullptr) {
  return [own](TrainConfig& c) {
    c.algorithm_settings = Settings{};
    if (own) own(c.settings<Settings>());
  };
}
template <typename Settings>
void validate(const TrainConfig& c) {
  c.settings<Settings>().validate();
}
template <typename Settings>
OffPolicyConfig* loop_settings(TrainConfig& c) {
  return &c.settings<Settings>().loop;
}
template <typename AgentClass, typename Settings>
std::unique_ptr<Agent> make(const TrainConfig& c, const AgentShape& shape) {
  return std::make_unique<AgentClass>(shape, c.settings<Settings>(), c.seed);
}
template <typename AgentClass, typename Settings>
ExportedActor exported_actor(const TrainConfig& c, const AgentShape& shape, const std::string& checkpoint) {
  return AgentClass::exported_actor(c.settings<Settings>(), shape, checkpoint);
}

// A row whose functions all follow from its family's agent class and settings type: the preset
// (the settings at their defaults, then what the algorithm changes, `own`), the check, the
// off-policy loop (none for PPO's settings), the agent and its export. The caller names the rest.
template <typename AgentClass, typename Settings>
AlgorithmType family_row(std::string name, std::string family, std::function<void(Settings&)> own = nullptr) {
  AlgorithmType row;
  row.name = std::move(name);
  row.family = std::move(family);
  row.preset = preset<Settings>(own);
  row.validate = validate<Settings>;
  if constexpr (!std::is_same_v<Settings, PpoConfig>) row.loop = loop_settings<Settings>;
  row.make = make<AgentClass, Settings>;
  row.export_actor = exported_actor<AgentClass, Settings>;
  return row;
}

std::vector<AlgorithmType> make_algorithm_types() {
  AlgorithmType ppo = family_row<Ppo, PpoConfig>("ppo", "ppo");
  ppo.description = "PPO-clip with GAE(lambda)";
  ppo.label = "PPO";
  ppo.option_groups = {"run", "ppo", "gae"};

  AlgorithmType td3 = family_row<Td3, Td3Config>("td3", "td3");
  td3.description = "TD3; n > 1 gives MTD3(n)";
  td3.label = "TD3";
  td3.multi_step_label = "MTD3({n})";
  td3.option_groups = {"run", "off_policy", "mlp", "td3"};

  AlgorithmType sac = family_row<Sac, SacConfig>("sac", "sac");
  sac.description = "SAC, fixed alpha (automatic_alpha tunes it); n > 1 gives MSAC(n)";
  sac.label = "SAC";
  sac.multi_step_label = "MSAC({n})";
  sac.option_groups = {"run", "off_policy", "mlp", "sac"};

  // The multi-step forms: TD3's and SAC's rows with the paper's n = 5.
  AlgorithmType mtd3 = family_row<Td3, Td3Config>("mtd3", "td3", [](Td3Config& s) { s.loop.n = 5; });
  mtd3.description = "MTD3(n): TD3 with the paper's n-step target, n = 5";
  mtd3.label = td3.label;
  mtd3.multi_step_label = td3.multi_step_label;
  mtd3.option_groups = td3.option_groups;

  AlgorithmType msac = family_row<Sac, SacConfig>("msac", "sac", [](SacConfig& s) { s.loop.n = 5; });
  msac.description = "MSAC(n): SAC with the n-step target, n = 5";
  msac.label = sac.label;
  msac.multi_step_label = sac.multi_step_label;
  msac.option_groups = sac.option_groups;

  // TD3's loop and settings with networks that read the history; no plain actor to export.
  AlgorithmType lstm_td3 = family_row<Td3, Td3Config>("lstm_td3", "lstm_td3", [](Td3Config& s) { s.history = 5; });
  lstm_td3.description = "LSTM-TD3: TD3 whose networks read the history previous (observation, action) pairs";
  lstm_td3.label = "LSTM-TD3({history})";
  lstm_td3.option_groups = {"run", "off_policy", "td3", "lstm"};
  lstm_td3.validate = [](const TrainConfig& c) {
    c.settings<Td3Config>().validate();
    // LSTM-TD3 is TD3 with a history: its history must be at least one pair.
    if (c.settings<Td3Config>().history < 1)
      throw std::invalid_argument("history: must be >= 1, got " + std::to_string(c.settings<Td3Config>().history));
  };
  lstm_td3.make = [](const TrainConfig& c, const AgentShape& shape) -> std::unique_ptr<Agent> {
    const Td3Config& settings = c.settings<Td3Config>();
    return std::make_unique<Td3>(shape, settings, c.seed, lstm_td3_networks(shape, settings.width));
  };
  lstm_td3.export_actor = nullptr;

  AlgorithmType ppo_nstep =
      family_row<Ppo, PpoConfig>("ppo_nstep", "ppo_nstep", [](PpoConfig& s) { s.returns = PpoReturns::kNStep; });
  ppo_nstep.description = "PPO(R(n), R(n)): the n-step return replaces the lambda-return and the value target";
  ppo_nstep.label = "PPO(R({n}),R({n}))";
  ppo_nstep.option_groups = {"run", "ppo", "nstep_returns"};
  return {ppo, td3, sac, mtd3, msac, lstm_td3, ppo_nstep};
}

}  // namespace

// Every algorithm, in the paper's column order, then the studies'.
const std::vector<AlgorithmType>& algorithm_types() {
  static const std::vector<AlgorithmType> registry = make_algorithm_types();
  return registry;
}

const AlgorithmType& algorithm_type(const std::string& name) {
  std::vector<std::string> names;
  for (const auto& type : algorithm_types()) {
    if (type.name == name) return type;
    names.push_back(type.name);
  }
  throw std::invalid_argument("algo: unknown algorithm '" + name + "' (allowed: " + joined(names) + ")");
}

std::vector<OptionInfo> option_infos() {
  std::vector<OptionInfo> infos;
  for (const auto& o : options()) {
    auto known = std::find_if(infos.begin(), infos.end(), [&](const OptionInfo& i) { return i.name == o.name; });
    if (known == infos.end()) known = infos.insert(infos.end(), {o.name, o.type, o.description, {}});
    for (const auto& type : algorithm_types())
      if (in_group(type.name, o.group)) known->algorithms.push_back(type.name);
  }
  return infos;
}

std::vector<std::string> option_names(const std::string& algo) {
  std::vector<std::string> names;
  for (const auto& o : options())
    if (in_group(algo, o.group)) names.push_back(o.name);
  return names;
}

TrainConfig make_train_config(const YAML::Node& settings) {
  if (settings && !settings.IsNull() && !settings.IsMap())
    throw std::invalid_argument("config: expected a map of option: value");
  TrainConfig config;
  if (settings["algo"]) config.algo = as<std::string>(settings["algo"], "algo");
  const AlgorithmType& algorithm = algorithm_type(config.algo);  // names the allowed ones
  algorithm.preset(config);

  for (const auto& kv : settings) {
    const std::string name = kv.first.as<std::string>();
    bool known = false, applied = false;
    for (const auto& o : options()) {
      if (o.name != name) continue;
      known = true;
      if (!in_group(config.algo, o.group)) continue;
      o.set(config, kv.second);
      applied = true;
    }
    if (!known) throw std::invalid_argument(name + ": unknown option");
    if (!applied)
      throw std::invalid_argument(name + ": does not apply to algorithm '" + config.algo + "' (its options: " +
                                  joined(option_names(config.algo)) + ")");
  }

  if (tasks::is_task_file(config.task)) {  // a file as the task: the run goes by the file's name
    if (!config.task_file.empty())
      throw std::invalid_argument("task_file: give a task file as task or as task_file, not both");
    config.task_file = config.task;
    config.task = tasks::make_task({config.task_file, config.model_path})->spec().name;  // its names against its model
  } else if (!config.task_file.empty()) {
    const std::string named = tasks::make_task({config.task_file, config.model_path})->spec().name;
    if (named != config.task)
      throw std::invalid_argument("task_file: " + config.task_file + " is the task '" + named + "', the config's task is '" +
                                  config.task + "'");
  } else {
    task_type(config.task);  // names the allowed ones
  }
  // A variant file is kept by content: config.yaml holds the stages it gave, so that editing or
  // deleting the file later changes nothing of the run (resume, play, export).
  const auto is_file = [](const std::string& v) {
    return v.size() > 5 && (v.compare(v.size() - 5, 5, ".yaml") == 0 || v.compare(v.size() - 4, 4, ".yml") == 0);
  };
  if (is_file(config.variant)) config.variant = resolved_variant(config.variant);
  config.observer = resolved_observer(config.observer);  // by content, every parameter: "stack:k=4"; names "observer"
  if (config.steps < 1) throw std::invalid_argument("steps: must be >= 1");
  if (config.eval_every < 1) throw std::invalid_argument("eval_every: must be >= 1");
  if (config.eval_episodes < 1) throw std::invalid_argument("eval_episodes: must be >= 1");
  if (config.record_every < 0)
    throw std::invalid_argument("record_every: must be >= 0 (0: no record), got " + std::to_string(config.record_every));
  algorithm.validate(config);  // the algorithm's own settings, as its agent checks them
  for (const auto& stage : parse_variant(config.variant)) make_stage(stage);  // names "variant"
  parse_reward_shaping(config.reward);  // throws naming "reward"
  return config;
}

YAML::Node to_yaml(const TrainConfig& config) {
  YAML::Node node(YAML::NodeType::Map);
  for (const auto& o : options())
    if (in_group(config.algo, o.group)) node[o.name] = o.get(config);
  // A run without an observer writes no observer line: its config.yaml, and the settings its
  // checkpoints are bound to, are those of the runs trained before observers existed.
  if (config.observer == "none") node.remove("observer");
  if (config.task_file.empty()) node.remove("task_file");  // likewise for a registered task
  else node["task_file"] = task_file_in_run(config);
  return node;
}

std::string task_file_in_run(const TrainConfig& config) { return "task/" + config.task + ".yaml"; }

std::string task_source(const TrainConfig& config) { return config.task_file.empty() ? config.task : config.task_file; }

namespace {

// Parameters of a fully connected network from `in` through `hidden` to `out`.
double mlp_parameters(int in, const std::vector<int>& hidden, int out) {
  double parameters = 0, width = in;
  for (int h : hidden) {
    parameters += (width + 1) * h;
    width = h;
  }
  return parameters + (width + 1) * out;
}

// Refuses a replay or networks this machine cannot hold, before libtorch allocates them (a
// layer of 1e8 units would otherwise end in an allocation failure deep inside libtorch).
void check_fits_memory(const TrainConfig& config, const AgentShape& shape) {
  const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
  if (memory <= 0) return;
  double replay = 0, networks = 0;
  std::string field = "hidden";
  if (const auto& loop_of_type = algorithm_type(config.algo).loop) {
    const OffPolicyConfig* loop = loop_of_type(const_cast<TrainConfig&>(config));
    const double bytes_per_transition = 4.0 * (2 * shape.obs_dim + shape.act_dim + 1) + 2 + 8;
    replay = bytes_per_transition * static_cast<double>(loop->replay_size);
    if (in_group(config.algo, "mlp")) {
      // The actor, two critics, their targets, the gradients and Adam's two moments: about 5 copies
      // of each network's float32 parameters.
      networks = 4.0 * 5 *
                 (mlp_parameters(shape.obs_dim, loop->hidden, shape.act_dim) +
                  2 * mlp_parameters(shape.obs_dim + shape.act_dim, loop->hidden, 1));
    } else if (in_group(config.algo, "lstm")) {
      // LSTM-TD3's networks, each a memory branch (an LSTM over observation and action), a current
      // branch and a combined layer of `width` units: about 6 width^2 parameters each, 3 networks
      // and their targets, about 5 copies with the gradients and Adam's moments.
      const double width = config.settings<Td3Config>().width, in = shape.obs_dim + shape.act_dim;
      const double one = 4 * width * (in + width + 1) + (in + 1) * width + (2 * width + 1) * width + (width + 1);
      networks = 4.0 * 5 * 3 * one;
      field = "width";
    }
  } else if (in_group(config.algo, "ppo")) {
    const PpoConfig& s = config.settings<PpoConfig>();
    networks = 4.0 * 4 * (mlp_parameters(shape.obs_dim, s.hidden, shape.act_dim) + mlp_parameters(shape.obs_dim, s.hidden, 1));
  }
  if (replay > memory) {
    char text[256];
    std::snprintf(text, sizeof(text), "replay_size: %zu transitions need %.1f GiB, more than this machine's %.1f GiB",
                  loop_of(config).replay_size, replay / (1 << 30), memory / (1 << 30));
    throw std::invalid_argument(text);
  }
  if (replay + networks > memory) {
    char text[256];
    std::snprintf(text, sizeof(text), "%s: networks of these layer sizes need about %.1f GiB (with the replay, %.1f GiB), "
                  "more than this machine's %.1f GiB", field.c_str(), networks / (1 << 30),
                  (replay + networks) / (1 << 30), memory / (1 << 30));
    throw std::invalid_argument(text);
  }
}

}  // namespace

const OffPolicyConfig* off_policy_loop(const TrainConfig& config) {
  const auto& loop = algorithm_type(config.algo).loop;
  return loop ? loop(const_cast<TrainConfig&>(config)) : nullptr;
}

std::unique_ptr<Agent> make_agent(const TrainConfig& config, const AgentShape& shape) {
  check_fits_memory(config, shape);
  return algorithm_type(config.algo).make(config, shape);
}

}  // namespace training
}  // namespace pomdp_rl
