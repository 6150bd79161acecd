// train: trains one agent in-process with the paper's protocol and writes a results folder.
//
//   rosrun pomdp_rl train --task hopper --variant rn --algo mtd3 --n 5 --steps 300000 --seed 0
//       --out runs/hopper_rn_mtd3_5_s0
//   rosrun pomdp_rl train --config config/train/inverted_pendulum_smoke.yaml --out runs/ip
//   rosrun pomdp_rl train --out runs/hopper_rn_mtd3_5_s0 --resume   # after a kill
//   rosrun pomdp_rl train --describe   # the tasks, stages, algorithms and options, as JSON
//   rosrun pomdp_rl train --task hopper --set act_noise=2 --check   # options checked, nothing run
//   rosrun pomdp_rl train --check-each runs.jsonl   # many runs' options checked by one process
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
#include <fstream>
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
#include "pomdp_rl/training/trained_run.h"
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


// The options of one train command.
struct TrainOptions {
  std::string config_file, out, task, variant, observer, algo, reward, note;
  std::vector<std::string> sets;
  int n = 0;
  long steps = 0;
  std::uint64_t seed = 0;
  bool resume = false, quiet = false, check = false;
  long checkpoint_every = 0;
};

// Every option of a train command (but --describe and --check-each, which stand alone).
void add_train_options(CLI::App& app, TrainOptions& o) {
  app.add_option("--config", o.config_file, "YAML file of options (option: value); flags below override it");
  app.add_option("--out", o.out, "Results folder (required, but with --describe)");
  app.add_option("--task", o.task, "Task: " + base::joined(tasks::task_names()) + ", or a task file (my_robot.yaml)");
  app.add_option("--variant", o.variant,
                 "Partial-observability variant: mdp, or stages joined by '+' (" + degradation::allowed_stage_names() +
                     "), e.g. rv+flk:p=0.2");
  app.add_option("--observer", o.observer,
                 "The agent's observer of what it sees: none, or observers joined by '+' (" +
                     degradation::observer_table().allowed_names() + "), e.g. hold+fd+stack:3 (docs/observers.md)");
  app.add_option("--algo", o.algo, "Algorithm: " + base::joined(algorithm_names()));
  app.add_option("--n", o.n, "n of the n-step targets (mtd3, msac default 5) or of PPO(R(n), R(n))")
      ->check(pomdp_rl::tools::at_least(1));
  app.add_option("--steps", o.steps, "Environment steps of training")->check(pomdp_rl::tools::at_least(1));
  app.add_option("--seed", o.seed, "Run seed; every random stream derives from it")
      ->check(pomdp_rl::tools::seed_value());
  app.add_option("--reward", o.reward, "Learning reward: " + base::joined(environment::reward_forms()));
  app.add_option("--set", o.sets, "Any other option as name=value, e.g. --set act_noise=0.01 (repeatable)");
  app.add_flag("--resume", o.resume, "Continue the run in --out from its last checkpoint");
  app.add_option("--note", o.note, "A line for a new run's provenance.yaml (what a sweep records of an override)");
  app.add_option("--checkpoint-every", o.checkpoint_every,
                 "Checkpoint at the evaluations every N steps (a multiple of eval_every) instead of at every one; "
                 "results are the same, a kill recomputes more")
      ->check(pomdp_rl::tools::at_least(0));
  app.add_flag("--quiet", o.quiet, "No progress lines");
  app.add_flag("--check", o.check,
               "Check the options (build the run's config, task, variant and agent), write nothing, and exit 0, "
               "or 2 naming the bad field; with --resume, also the checkpoint in --out (its manifest and formats)");
}

// The run's config from its options (parsed by `app`): the run folder's or the --config file's
// settings, overridden by the flags and the --sets; throws std::invalid_argument naming the field.
training::TrainConfig train_config(const CLI::App& app, const TrainOptions& o) {
  YAML::Node settings(YAML::NodeType::Map);
  if (o.resume && o.config_file.empty() && std::filesystem::exists(o.out + "/config.yaml")) {
    settings = training::read_run_settings(o.out);
  } else if (!o.config_file.empty()) {
    settings = training::read_settings_file(o.config_file);
  }
  const YAML::Node file_settings = YAML::Clone(settings);  // before the command line overrides them
  // A flag given is used as given, even empty (an empty variant is then refused by name).
  if (app.count("--task")) {
    settings["task"] = o.task;
    settings.remove("task_file");  // a task file given again stands for the run's copy; its content is checked
  }
  if (app.count("--variant")) settings["variant"] = o.variant;
  if (app.count("--observer")) settings["observer"] = o.observer;
  if (app.count("--algo")) settings["algo"] = o.algo;
  if (app.count("--reward")) settings["reward"] = o.reward;
  if (app.count("--n")) settings["n"] = o.n;
  if (app.count("--steps")) settings["steps"] = o.steps;
  if (app.count("--seed")) settings["seed"] = o.seed;
  // Each option once on the command line: a --set of an option its own flag (or another --set)
  // also gives is refused, not decided by order.
  std::set<std::string> given;
  for (const char* flag : {"task", "variant", "observer", "algo", "reward", "n", "steps", "seed"})
    if (app.count(std::string("--") + flag)) given.insert(flag);
  for (const auto& s : o.sets) {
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
  if (!o.config_file.empty())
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
          throw std::invalid_argument(std::string(e.what()) + " (in " + o.config_file +
                                      ", where the command line overrides it)");
      }
    }
  training::check_checkpoint_every(o.checkpoint_every, config);
  return config;
}

// --check: what a run builds before it writes anything (the task, the variant's chain, the
// agent) and, with --resume, what the resume would find; the verdict's lines, or a throw.
std::string checked(const TrainOptions& o, const training::TrainConfig& config) {
  const auto env = training::agent_environment(config, "train");  // the observer on the variant's layout too
  training::make_agent(config, training::agent_shape(*env));
  // With --resume, what the resume would find too, so a sweep refuses a run before it starts any.
  if (o.resume && o.out.empty()) throw std::invalid_argument("--out: required with --resume (the run to continue)");
  const long resume_step = o.resume ? training::check_resumable(o.out, config) : 0;
  // A new run's folder too, when it is named: a folder holding a run is refused before any
  // writer starts (the ROS graph's logger among them).
  if (!o.resume && !o.out.empty()) training::RunFolder::check_new(o.out);
  std::string verdict = "options ok: " + config.algo + " on " + config.task + " (" + config.variant +
                        (config.observer == "none" ? "" : ", observer " + config.observer) + ")";
  if (o.resume) verdict += "\nresumable: " + o.out + " from step " + std::to_string(resume_step);
  return verdict;
}

// --check-each FILE: each line the arguments of one train command as a JSON array of strings,
// checked as that command with --check would check it, by this one process (a study's hundreds
// of runs without a start of the train tool each). Writes a YAML list, one entry per line of
// the file in order: {line, ok, message}, the message what the command would print (its
// verdict, or its error without "error: "). Returns 0 when every line was checked, whatever the
// verdicts; throws std::invalid_argument for a file it cannot read, a line that is no array or an
// argument that is no string.
int check_each(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("--check-each: cannot read " + path);
  YAML::Emitter out;
  out << YAML::BeginSeq;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    YAML::Node arguments;
    try {
      arguments = YAML::Load(text);
    } catch (const YAML::Exception&) {
    }
    if (!arguments.IsSequence())
      throw std::invalid_argument("--check-each: " + path + " line " + std::to_string(line) +
                                  ": expected a JSON array of a train command's arguments");
    std::vector<std::string> args;  // reversed: CLI11 parses from the back
    for (std::size_t i = arguments.size(); i-- > 0;) {
      if (!arguments[i].IsScalar())
        throw std::invalid_argument("--check-each: " + path + " line " + std::to_string(line) + ": argument " +
                                    std::to_string(i + 1) + " is not a string (each argument is one)");
      args.push_back(arguments[i].as<std::string>());
    }
    TrainOptions o;
    CLI::App app;
    add_train_options(app, o);
    bool ok = false;
    std::string message;
    try {
      app.parse(args);
      message = checked(o, train_config(app, o));
      ok = true;
    } catch (const CLI::ParseError& e) {
      message = e.what();
    } catch (const std::invalid_argument& e) {
      message = e.what();
    }
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "line" << YAML::Value << line << YAML::Key << "ok"
        << YAML::Value << ok << YAML::Key << "message" << YAML::Value << YAML::DoubleQuoted << message
        << YAML::EndMap;
  }
  out << YAML::EndSeq;
  std::cout << out.c_str() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  TrainOptions o;
  bool describe = false;
  std::string check_each_file;
  CLI::App app{"Trains PPO, TD3, SAC, their multi-step forms or LSTM-TD3 on a task seen through a\n"
               "partial-observability variant, with the paper's protocol (defaults: "
               "docs/training.md).\nWrites config.yaml, progress.csv, episodes.csv and checkpoint/ to --out.\n"
               "SIGTERM, SIGUSR1 or SIGINT: checkpoint at the next step and exit 75 (--resume continues).\n"
               "Exit codes: 0 done, 2 bad input, 3 non-finite loss, 75 stopped by a signal, 1 other failure."};
  add_train_options(app, o);
  app.add_option("--check-each", check_each_file,
                 "Check many runs at once (alone): FILE holds one run per line, its train arguments as a JSON array "
                 "of strings; prints a YAML list of {line, ok, message}, each what that command with --check says");
  app.add_flag("--describe", describe,
               "Print the registries (tasks, stages, algorithms) and every option with its type, the algorithms it "
               "applies to and their defaults, as JSON, and exit");
  if (const int code = pomdp_rl::tools::parse_command_line(app, argc, argv); code >= 0) return code;

  training::configure_training_process();  // one thread per training process; run processes in parallel
  return pomdp_rl::tools::run_tool([&] {
    if (describe) {
      std::vector<std::string> flags;  // the options with a flag of their own; every other goes by --set
      for (const auto& info : training::option_infos())
        if (app.get_option_no_throw("--" + info.name)) flags.push_back(info.name);
      training::write_description(std::cout, flags);
      return 0;
    }
    if (app.count("--check-each")) {
      for (const CLI::Option* other : app.get_options())  // the runs' options are in the file
        if (other->get_name() != "--check-each" && other->count() > 0)
          throw std::invalid_argument("--check-each: given with " + other->get_name() +
                                      "; the runs' options are in the file: give it alone");
      return check_each(check_each_file);
    }
    if (o.out.empty() && !o.check) throw std::invalid_argument("--out: required (the results folder)");
    const training::TrainConfig config = train_config(app, o);
    if (o.check) {
      std::cout << checked(o, config) << std::endl;
      return 0;
    }
    training::Trainer trainer(config, o.out, o.resume, training::make_in_process_environment, o.note);
    trainer.set_checkpoint_every(o.checkpoint_every);
    for (int signal : {SIGTERM, SIGUSR1, SIGINT}) std::signal(signal, request_stop);
    trainer.set_stop_flag(&stop_requested);
    if (!o.quiet)
      std::cout << config.algo << " on " << config.task << " (" << config.variant
                << (config.observer == "none" ? "" : ", observer " + config.observer) << "), seed " << config.seed
                << ", " << config.steps << " steps -> " << o.out << std::endl;
    try {
      trainer.run(o.quiet ? nullptr : &std::cout);
    } catch (const training::TrainingFault& e) {  // a non-finite loss: its own exit code
      std::cerr << "training fault: " << e.what() << "\n";
      return 3;
    } catch (const pomdp_rl::base::WriteError& e) {  // a full disk, a quota, an I/O error: exit 1
      std::cerr << "error: " << e.what() << "\nthe last checkpoint written is kept: make room, then continue with "
                << "train --out " << o.out << " --resume\n";
      return 1;
    }
    if (trainer.preempted()) {
      std::cout << "stopped by a signal at step " << trainer.step() << ": checkpoint written; continue with "
                << "train --out " << o.out << " --resume" << std::endl;
      return kStoppedBySignal;
    }
    if (!trainer.evaluations().empty() && !o.quiet) {
      double best = -1e300;
      for (const auto& e : trainer.evaluations()) best = std::max(best, e.return_mean);
      std::cout << "done: best evaluation " << best << ", last " << trainer.evaluations().back().return_mean
                << "; results in " << o.out << std::endl;
    }
    return 0;
  });
}
