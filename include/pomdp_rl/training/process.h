// The tuning of a training process.
#pragma once

#include "pomdp_rl/base/layers.h"

namespace pomdp_rl {
namespace training {

// Prepares this process to run one training: one thread for torch and OpenBLAS (parallel runs
// are separate processes; a thread pool slows small updates down), and a malloc that keeps the
// tensors' buffers instead of returning them to the kernel after every update (each fresh
// mmap costs page faults and zeroing).
void configure_training_process();

}  // namespace training
}  // namespace pomdp_rl
