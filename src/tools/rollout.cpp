// rollout: runs episodes of a task through a partial-observability variant with a random or
// zero policy, and prints returns, lengths and steps per second.
//
//   rosrun pomdp_rl rollout --task hopper --variant rn --episodes 10 --seed 0
//   rosrun pomdp_rl rollout --task hopper --variant all   # compare mdp and every stage at its defaults
//
// Exit codes: 0 success, 2 bad input (named in the message), 1 any other failure.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "command_line.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/environment/environment.h"
#include "pomdp_rl/degradation/stages.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace degradation = pomdp_rl::degradation;
namespace environment = pomdp_rl::environment;

namespace {

struct Options {
  std::string task = "hopper";
  std::string variant = "mdp";
  std::string model_path;
  std::string reward = "original";
  std::string policy = "random";
  int episodes = 10;
  std::uint64_t seed = 0;
  bool quiet = false;
};

struct Summary {
  std::string variant;
  std::size_t observation_size = 0;
  double mean_return = 0, std_return = 0, mean_learning_return = 0, mean_length = 0;
  double zero_fraction = 0;   // share of observed entries that are exactly 0
  double rms_error = 0;       // RMS of (observed - true) over entries present in both
  long steps = 0;
  double seconds = 0;
};

// For each degraded entry, the index of the true entry of the same name.
std::vector<int> match_entries(const base::ObservationLayout& degraded,
                               const base::ObservationLayout& truth) {
  std::map<std::string, int> index;
  for (std::size_t i = 0; i < truth.size(); ++i) index[truth[i].name] = static_cast<int>(i);
  std::vector<int> matches;
  for (const auto& entry : degraded) matches.push_back(index.at(entry.name));
  return matches;
}

Summary run(const Options& options, const std::string& variant) {
  environment::EnvironmentConfig config;
  config.task = {options.task, options.model_path};
  config.variant = variant;
  config.reward = options.reward;
  config.seed = options.seed;
  environment::Environment env(config);
  const tasks::TaskSpec& spec = env.task_spec();
  const std::vector<int> matches = match_entries(env.observation_layout(), spec.observation_layout);
  base::RandomStream policy_stream = base::RandomStream::derived(options.seed, base::rollout_policy_stream("train"));
  std::vector<double> action(spec.action_size(), 0.0);

  Summary summary;
  summary.variant = env.variant();
  summary.observation_size = env.observation_layout().size();
  std::vector<double> returns;
  double zeros = 0, entries = 0, squared_error = 0;
  auto account = [&](const environment::Transition& t) {
    for (std::size_t i = 0; i < t.observation.size(); ++i) {
      const double error = t.observation[i] - t.true_observation[matches[i]];
      squared_error += error * error;
      zeros += t.observation[i] == 0.0;
    }
    entries += static_cast<double>(t.observation.size());
  };

  const auto start = std::chrono::steady_clock::now();
  for (int episode = 0; episode < options.episodes; ++episode) {
    env.reset();
    account(env.last());
    double episode_return = 0, learning_return = 0;
    for (;;) {
      if (options.policy == "random")
        for (std::size_t u = 0; u < action.size(); ++u)
          action[u] = policy_stream.uniform(spec.action_low[u], spec.action_high[u]);
      const environment::Transition& t = env.step(action);
      account(t);
      episode_return += t.original_reward;
      learning_return += t.reward;
      ++summary.steps;
      if (t.terminated || t.truncated) {
        if (!options.quiet)
          std::printf("  episode %3d  length %4d  return %10.3f  learning return %10.3f  %s\n",
                      t.episode, t.step, episode_return, learning_return,
                      t.unstable ? "unstable" : t.terminated ? "terminated" : "truncated");
        summary.mean_length += t.step;
        break;
      }
    }
    returns.push_back(episode_return);
    summary.mean_learning_return += learning_return;
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const double n = static_cast<double>(returns.size());
  for (double r : returns) summary.mean_return += r / n;
  for (double r : returns) summary.std_return += (r - summary.mean_return) * (r - summary.mean_return) / n;
  summary.std_return = std::sqrt(summary.std_return);
  summary.mean_learning_return /= n;
  summary.mean_length /= n;
  summary.zero_fraction = entries > 0 ? zeros / entries : 0;
  summary.rms_error = entries > 0 ? std::sqrt(squared_error / entries) : 0;
  return summary;
}

void print_summary(const Summary& s) {
  std::printf("%s: return %.3f +- %.3f (learning reward %.3f), length %.1f, %ld steps in %.2f s "
              "(%.0f steps/s)\n",
              s.variant.c_str(), s.mean_return, s.std_return, s.mean_learning_return,
              s.mean_length, s.steps, s.seconds, s.steps / s.seconds);
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{
      "Runs episodes of a MuJoCo task seen through a partial-observability variant, with a\n"
      "random or zero policy, and prints returns, lengths and steps per second."};
  app.add_option("--task", options.task, "Task: " + pomdp_rl::base::joined(tasks::task_names()) +
                                             ", or a task file (my_robot.yaml)")
      ->check(pomdp_rl::tools::task_value())
      ->capture_default_str();
  app.add_option("--variant", options.variant,
                 "Partial-observability variant: mdp, rv, flk[:p=0.2], rn[:sigma=0.1], "
                 "rsm[:p=0.1], dly[:k=1], stages joined by '+' (e.g. rv+flk:p=0.2), a YAML "
                 "file, or 'all' to compare mdp and every registered stage side by side")
      ->capture_default_str();
  app.add_option("--episodes", options.episodes, "Number of episodes")
      ->check(pomdp_rl::tools::at_least(1))
      ->capture_default_str();
  app.add_option("--seed", options.seed, "Run seed; every random stream derives from it")
      ->check(pomdp_rl::tools::seed_value())
      ->capture_default_str();
  app.add_option("--policy", options.policy, "random: uniform in the action bounds; zero: all 0")
      ->check(CLI::IsMember({"random", "zero"}))
      ->capture_default_str();
  app.add_option("--model", options.model_path,
                 "MJCF file of the same robot to use instead of the package's model");
  app.add_option("--reward", options.reward,
                 "Learning reward: original, avg:N or sum:N (accumulated over the last N steps)")
      ->capture_default_str();
  app.add_flag("--quiet", options.quiet, "Print only the summary, not every episode");

  if (const int code = pomdp_rl::tools::parse_command_line(app, argc, argv); code >= 0) return code;

  return pomdp_rl::tools::run_tool([&] {
    if (options.variant != "all") {
      std::printf("%s, variant %s, %d episodes, %s policy, seed %llu\n", options.task.c_str(),
                  options.variant.c_str(), options.episodes, options.policy.c_str(),
                  static_cast<unsigned long long>(options.seed));
      print_summary(run(options, options.variant));
      return 0;
    }
    // The effect of each variant on what the agent sees, on the same episodes.
    options.quiet = true;
    std::printf("%s: %d episodes per variant, %s policy, seed %llu\n", options.task.c_str(),
                options.episodes, options.policy.c_str(),
                static_cast<unsigned long long>(options.seed));
    std::printf("%-14s %7s %12s %14s %12s %10s %10s\n", "variant", "obs dim", "zeroed (%)",
                "RMS vs truth", "mean return", "length", "steps/s");
    std::vector<std::string> variants = {"mdp"};
    for (const auto& type : degradation::stage_types()) variants.push_back(type.name);
    for (const std::string& variant : variants) {
      const Summary s = run(options, variant);
      std::printf("%-14s %7zu %12.2f %14.4f %12.3f %10.1f %10.0f\n", s.variant.c_str(),
                  s.observation_size, 100.0 * s.zero_fraction, s.rms_error, s.mean_return,
                  s.mean_length, s.steps / s.seconds);
    }
    return 0;
  });
}
