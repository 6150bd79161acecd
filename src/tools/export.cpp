// export: writes the deterministic actor of a trained run (the last checkpoint of its results
// folder) to a policy file, which the Policy nodelet and robot::EigenPolicy run without libtorch.
// The format is described in include/pomdp_rl/robot/eigen_policy.h and docs/ros.md.
//
//   rosrun pomdp_rl export runs/hopper_rn_mtd3_5_s0 [--out hopper.policy]
//
// Exit codes: 0 success, 2 bad input (named in the message), 1 any other failure.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>

#include "command_line.h"
#include "pomdp_rl/agents/agent.h"
#include "pomdp_rl/training/policy_export.h"
#include "pomdp_rl/training/process.h"

namespace robot = pomdp_rl::robot;
namespace training = pomdp_rl::training;

int main(int argc, char** argv) {
  std::string folder, out;
  CLI::App app{"Writes the deterministic actor of a trained run's last checkpoint to a policy file for\n"
               "deployment without libtorch (the Policy nodelet): " + training::exportable_algorithms() + "."};
  app.add_option("folder", folder, "Results folder of a train run (config.yaml and checkpoint/)")->required();
  app.add_option("--out", out, "The policy file to write (default: FOLDER/policy.bin)");
  if (const int code = pomdp_rl::tools::parse_command_line(app, argc, argv); code >= 0) return code;

  training::configure_training_process();
  return pomdp_rl::tools::run_tool([&] {
    if (out.empty()) out = folder + "/policy.bin";
    pomdp_rl::tools::check_output_file("out", out);
    const robot::PolicyFile policy = training::export_policy(folder);
    robot::write_policy_file(policy, out);
    std::string sizes;
    for (const auto& layer : policy.layers) sizes += (sizes.empty() ? "" : "x") + std::to_string(layer.outputs);
    const std::string observer = policy.observer == "none" ? "" : ", observer " + policy.observer;
    std::printf("%s: %s policy for %s (%s%s), %zu observations -> layers %s, %s output\n", out.c_str(),
                policy.algorithm.c_str(), policy.task.c_str(), policy.variant.c_str(), observer.c_str(),
                policy.observation_layout.size(), sizes.c_str(),
                policy.output == robot::PolicyOutput::kTanh ? "tanh" : "linear");
    return 0;
  });
}
