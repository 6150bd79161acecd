// The deterministic actor of a trained run as a policy file (eigen_policy.h), for deployment
// without libtorch: what `rosrun pomdp_rl export RUN_DIR` writes.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <string>

#include "pomdp_rl/robot/eigen_policy.h"

namespace pomdp_rl {
namespace training {

// The actor of the last checkpoint of the results folder `run_folder`, with the run's task,
// algorithm, variant, observation layout (after the variant's stages) and action bounds:
//   td3, mtd3    a = scale(tanh(MLP_relu(o)))                      (Td3::act, deterministic)
//   sac, msac    a = clip(scale(tanh(mean(trunk_relu(o)))))        (Sac::act, deterministic)
//   ppo, ppo_nstep  the Gaussian's mean, scale(tanh(MLP_tanh(o))) or linear (pi_output), clipped
// Throws std::invalid_argument naming the folder and what is wrong (no run, no checkpoint, an
// algorithm whose actor is not an MLP: lstm_td3 reads histories).
PolicyFile export_policy(const std::string& run_folder);
// The algorithms export_policy takes, e.g. "ppo, td3, ...".
std::string exportable_algorithms();

}  // namespace training
}  // namespace pomdp_rl
