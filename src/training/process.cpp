#include "pomdp_rl/training/process.h"

#include <malloc.h>
#include <torch/torch.h>

// OpenBLAS's thread control, when OpenBLAS is the BLAS in use (a weak symbol otherwise null).
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace pomdp_rl {
namespace training {

void configure_training_process() {
  torch::set_num_threads(1);
  if (openblas_set_num_threads) openblas_set_num_threads(1);
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace training
}  // namespace pomdp_rl
