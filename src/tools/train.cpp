// train: trains one agent in-process with the paper's protocol and writes a results folder.
//
//   rosrun pomdp_rl train --task hopper --variant rn --algo mtd3 --n 5 --steps 300000 --seed 0
//       --out runs/hopper_rn_mtd3_5_s0
//   rosrun pomdp_rl train --config config/train/inverted_pendulum_smoke.yaml --out runs/ip
//   rosrun pomdp_rl train --out runs/hopper_rn_mtd3_5_s0 --resume   # after a kill
//   rosrun pomdp_rl train --describe   # the tasks, stages, algorithms and options, as JSON
//   rosrun pomdp_rl train --task hopper --set act_noise=2 --check   # options checked, nothing run
//
// SIGTERM, SIGUSR1 (what Slurm sends before a time limit or a preemption) and SIGINT stop the
// run at the next step boundary with a checkpoint; --resume continues it exactly.
//
// Exit codes: 0 done, 2 bad input (named in the message), 3 training fault (non-finite loss),
// 75 stopped by a signal with a checkpoint written (resume it), 1 any other failure.
#include <CLI/CLI.hpp>
#include <torch/torch.h>

#include <csignal>
#include <filesystem>
#include <iostream>
#include <set>

#include "command_line.h"
#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/base/yaml_file.h"
#include "pomdp_rl/degradation/observers.h"
#include "pomdp_rl/degradation/stages.h"
#include "pomdp_rl/tasks/tasks.h"
#include "pomdp_rl/training/describe.h"
#include "pomdp_rl/training/train_config.h"
#include "pomdp_rl/training/trainer.h"
#include "pomdp_rl/training/process.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace degradation = pomdp_rl::degradation;
namespace environment = pomdp_rl::environment;
namespace training = pomdp_rl::training;

namespace {

constexpr int kStoppedBySignal = 75;  // EX_TEMPFAIL: try again (with --resume)
volatile std::sig_atomic_t stop_requested = 0;

void request_stop(int) { stop_requested = 1; }

std::vector<std::string> algorithm_names() {
  std::vector<std::string> names;
  for (const auto& type : training::algorithm_types()) names.push_back(type.name);
  return names;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_file, out, task, variant, observer, algo, reward, note;
  std::vector<std::string> sets;
  int n = 0;
  long steps = 0;
  std::uint64_t seed = 0;
  bool resume = false, quiet = false, describe = false, check = false;
  long checkpoint_every = 0;
  CLI::App app{"Trains PPO, TD3, SAC, their multi-step forms or LSTM-TD3 on a task seen through a\n"
               "partial-observability variant, with the paper's protocol (defaults: "
               "docs/training.md).\nWrites config.yaml, progress.csv, episodes.csv and checkpoint/ to --out.\n"
               "SIGTERM, SIGUSR1 or SIGINT: checkpoint at the next step and exit 75 (--resume continues).\n"
               "Exit codes: 0 done, 2 bad input, 3 non-finite loss, 75 stopped by a signal, 1 other failure."};
  app.add_option("--config", config_file, "YAML file of options (option: value); flags below override it");
  app.add_option("--out", out, "Results folder (required, but with --describe)");
  app.add_option("--task", task, "Task: " + base::joined(tasks::task_names()) + ", or a task file (my_robot.yaml)");
  app.add_option("--variant", variant,
                 "Partial-observability variant: mdp, or stages joined by '+' (" + degradation::allowed_stage_names() +
                     "), e.g. rv+flk:p=0.2");
  app.add_option("--observer", observer,
                 "The agent's observer of what it sees: none, or observers joined by '+' (" +
                     degradation::observer_table().allowed_names() + "), e.g. hold+fd+stack:3 (docs/observers.md)");
  app.add_option("--algo", algo, "Algorithm: " + base::joined(algorithm_names()));
  app.add_option("--n", n, "n of the n-step targets (mtd3, msac default 5) or of PPO(R(n), R(n))")
      ->check(pomdp_rl::tools::at_least(1));
  app.add_option("--steps", steps, "Environment steps of training")->check(pomdp_rl::tools::at_least(1));
  app.add_option("--seed", seed, "Run seed; every random stream derives from it")->check(pomdp_rl::tools::seed_value());
  app.add_option("--reward", reward, "Learning reward: " + base::joined(environment::reward_forms()));
  app.add_option("--set", sets, "Any other option as name=value, e.g. --set act_noise=0.01 (repeatable)");
  app.add_flag("--resume", resume, "Continue the run in --out from its last checkpoint");
  app.add_option("--note", note, "A line for a new run's provenance.yaml (what a sweep records of an override)");
  app.add_option("--checkpoint-every", checkpoint_every,
                 "Checkpoint at the evaluations every N steps (a multiple of eval_every) instead of at every one; "
                 "results are the same, a kill recomputes more")
      ->check(pomdp_rl::tools::at_least(0));
  app.add_flag("--quiet", quiet, "No progress lines");
  app.add_flag("--check", check,
               "Check the options (build the run's config, task, variant and agent), write nothing, and exit 0, "
               "or 2 naming the bad field; with --resume, also the checkpoint in --out (its manifest and formats)");
  app.add_flag("--describe", describe,
               "Print the registries (tasks, stages, algorithms) and every option with its type, the algorithms it "
               "applies to and their defaults, as JSON, and exit");
  if (const int code = pomdp_rl::tools::parse_command_line(app, argc, argv); code >= 0) return code;

  training::configure_training_process();  // one thread per training process; run processes in parallel
  return pomdp_rl::tools::run_tool([&] {
    if (describe) {
      std::vector<std::string> flags;  // the options with a flag of their own; every other goes by --set
      for (const auto& o : training::option_infos())
        if (app.get_option_no_throw("--" + o.name)) flags.push_back(o.name);
      training::write_description(std::cout, flags);
      return 0;
    }
    if (out.empty() && !check) throw std::invalid_argument("--out: required (the results folder)");
    YAML::Node settings(YAML::NodeType::Map);
    if (resume && config_file.empty() && std::filesystem::exists(out + "/config.yaml")) {
      settings = training::read_run_settings(out);
    } else if (!config_file.empty()) {
      settings = training::read_settings_file(config_file);
    }
    const YAML::Node file_settings = YAML::Clone(settings);  // before the command line overrides them
    // A flag given is used as given, even empty (an empty variant is then refused by name).
    if (app.count("--task")) {
      settings["task"] = task;
      settings.remove("task_file");  // a task file given again stands for the run's copy; its content is checked
    }
    if (app.count("--variant")) settings["variant"] = variant;
    if (app.count("--observer")) settings["observer"] = observer;
    if (app.count("--algo")) settings["algo"] = algo;
    if (app.count("--reward")) settings["reward"] = reward;
    if (app.count("--n")) settings["n"] = n;
    if (app.count("--steps")) settings["steps"] = steps;
    if (app.count("--seed")) settings["seed"] = seed;
    // Each option once on the command line: a --set of an option its own flag (or another --set)
    // also gives is refused, not decided by order.
    std::set<std::string> given;
    for (const char* flag : {"task", "variant", "observer", "algo", "reward", "n", "steps", "seed"})
      if (app.count(std::string("--") + flag)) given.insert(flag);
    for (const auto& s : sets) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0) throw std::invalid_argument("--set: expected name=value, got '" + s + "'");
      const std::string name = s.substr(0, eq);
      if (!given.insert(name).second)
        throw std::invalid_argument("--set " + name + ": " + name + " is given twice on the command line (" +
                                    (app.get_option_no_throw("--" + name) && app.count("--" + name) ? "--" + name + " and " : "") +
                                    "--set " + name + "=...); give it once");
      const std::string value = s.substr(eq + 1);
      // A value as the tools write it: YAML would drop the spaces around it, which a number given
      // on the command line (--steps ' 5') may not have either.
      const auto first = value.find_first_not_of(" \t\r\n"), last = value.find_last_not_of(" \t\r\n");
      if (first != std::string::npos && (first != 0 || last != value.size() - 1))
        throw std::invalid_argument("--set " + name + ": '" + value + "' has spaces around it; write " + name + "=" +
                                    value.substr(first, last - first + 1) + " without them");
      settings[name] = pomdp_rl::base::load_yaml_text(value, "--set " + name);
    }
    const training::TrainConfig config = training::make_train_config(settings);
    // A file's value that the command line overrides is still a value of the file: a bad one is
    // refused, not hidden by the override.
    if (!config_file.empty())
      for (const auto& entry : file_settings) {
        const std::string key = entry.first.as<std::string>();
        if (YAML::Dump(settings[key]) == YAML::Dump(entry.second)) continue;
        YAML::Node with_the_files = YAML::Clone(settings);
        with_the_files[key] = entry.second;
        try {
          training::make_train_config(with_the_files);
        } catch (const std::invalid_argument& e) {
          // Only the value's own fault (the message names its key), not how it combines with the
          // command line's other settings (the file's algo beside the command line's alpha).
          if (std::string(e.what()).rfind(key + ":", 0) == 0)
            throw std::invalid_argument(std::string(e.what()) + " (in " + config_file +
                                        ", where the command line overrides it)");
        }
      }
    training::check_checkpoint_every(checkpoint_every, config);
    if (check) {  // what a run builds before it writes anything: the task, the variant's chain, the agent
      const auto env = training::agent_environment(config, "train");  // the observer on the variant's layout too
      training::make_agent(config, training::agent_shape(*env));
      // With --resume, what the resume would find too, so a sweep refuses a run before it starts any.
      if (resume && out.empty()) throw std::invalid_argument("--out: required with --resume (the run to continue)");
      const long resume_step = resume ? training::check_resumable(out, config) : 0;
      std::cout << "options ok: " << config.algo << " on " << config.task << " (" << config.variant
                << (config.observer == "none" ? "" : ", observer " + config.observer) << ")" << std::endl;
      if (resume) std::cout << "resumable: " << out << " from step " << resume_step << std::endl;
      return 0;
    }
    training::Trainer trainer(config, out, resume, training::make_in_process_environment, note);
    trainer.set_checkpoint_every(checkpoint_every);
    for (int signal : {SIGTERM, SIGUSR1, SIGINT}) std::signal(signal, request_stop);
    trainer.set_stop_flag(&stop_requested);
    if (!quiet)
      std::cout << config.algo << " on " << config.task << " (" << config.variant
                << (config.observer == "none" ? "" : ", observer " + config.observer) << "), seed " << config.seed
                << ", " << config.steps << " steps -> " << out << std::endl;
    try {
      trainer.run(quiet ? nullptr : &std::cout);
    } catch (const training::TrainingFault& e) {  // a non-finite loss: its own exit code
      std::cerr << "training fault: " << e.what() << "\n";
      return 3;
    } catch (const pomdp_rl::base::WriteError& e) {  // a full disk, a quota, an I/O error: exit 1
      std::cerr << "error: " << e.what() << "\nthe last checkpoint written is kept: make room, then continue with "
                << "train --out " << out << " --resume\n";
      return 1;
    }
    if (trainer.preempted()) {
      std::cout << "stopped by a signal at step " << trainer.step() << ": checkpoint written; continue with "
                << "train --out " << out << " --resume" << std::endl;
      return kStoppedBySignal;
    }
    if (!trainer.evaluations().empty() && !quiet) {
      double best = -1e300;
      for (const auto& e : trainer.evaluations()) best = std::max(best, e.return_mean);
      std::cout << "done: best evaluation " << best << ", last " << trainer.evaluations().back().return_mean
                << "; results in " << out << std::endl;
    }
    return 0;
  });
}
