// play: runs the deterministic policy of a trained run (the last checkpoint of its results
// folder) on the run's own task, variant and seed, in-process and without learning, and prints
// each episode's return under the original reward. The episodes are those of the run's
// evaluation instance, the ones `roslaunch pomdp_rl experiment.launch mode:=play` plays on the
// graph, so both print the same returns.
//
//   rosrun pomdp_rl play runs/hopper_rn_mtd3_5_s0 --episodes 5
//   rosrun pomdp_rl play runs/hopper_rn_mtd3_5_s0 --check   # the folder's checks only
//
// Exit codes: 0 success, 2 bad input (named in the message), 1 any other failure.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <string>

#include "command_line.h"
#include "pomdp_rl/agents/agent.h"
#include "pomdp_rl/training/trained_run.h"
#include "pomdp_rl/training/trainer.h"
#include "pomdp_rl/training/process.h"

namespace training = pomdp_rl::training;

int main(int argc, char** argv) {
  std::string folder;
  int episodes = 5;
  bool check = false;
  CLI::App app{"Runs the deterministic policy of a trained run's last checkpoint, without learning, on the\n"
               "run's task and variant, and prints each episode's return (original reward)."};
  app.add_option("folder", folder, "Results folder of a train run (config.yaml and checkpoint/)")->required();
  app.add_option("--episodes", episodes, "Episodes to run")->check(pomdp_rl::tools::at_least(1))->capture_default_str();
  app.add_flag("--check", check, "Only check the run folder as play (and experiment mode:=play) would, load its\n"
               "agent, and exit: 0, or 2 naming the file or field");
  if (const int code = pomdp_rl::tools::parse_command_line(app, argc, argv); code >= 0) return code;

  training::configure_training_process();  // one thread, as in training: the same arithmetic
  return pomdp_rl::tools::run_tool([&] {
    // The folder checked as a resume checks it: a refusal names the file and the field (exit 2).
    const training::TrainedRun run = training::verify_trained_run(folder);
    const training::TrainConfig& config = run.config;
    const auto env = training::agent_environment(config, "eval");
    const auto agent = training::load_trained_agent(run, training::agent_shape(*env));
    if (check) {
      std::printf("playable: %s (%s on %s, checkpoint of step %ld)\n", folder.c_str(), config.algo.c_str(),
                  config.task.c_str(), run.checkpoint.step);
      return 0;
    }
    const std::string observer = config.observer == "none" ? "" : ", observer " + config.observer;
    std::printf("%s on %s (%s%s), seed %llu: %d episodes of %s\n", config.algo.c_str(), config.task.c_str(),
                config.variant.c_str(), observer.c_str(), static_cast<unsigned long long>(config.seed), episodes,
                folder.c_str());
    double total = 0;
    for (int e = 0; e < episodes; ++e) {
      const training::EpisodeScore score = training::run_deterministic_episode(*agent, *env);
      total += score.original_return;
      std::printf("episode %d return %.6f, %d steps\n", e, score.original_return, score.length);
    }
    std::printf("mean return %.6f over %d episodes\n", total / episodes, episodes);
    return 0;
  });
}
