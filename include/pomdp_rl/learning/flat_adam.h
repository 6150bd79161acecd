// Adam (Kingma and Ba 2015) over parameters gathered into one contiguous buffer, their gradients
// into another, so that a step is one pass over the buffers instead of several ops per parameter
// tensor (which dominate small networks' updates on a CPU). The arithmetic is
// torch::optim::Adam's (no weight decay, no amsgrad), element by element; its rounding is not,
// within a few units in the last place per step (test_agents.cpp).
#pragma once

#include "pomdp_rl/base/layers.h"

#include <torch/torch.h>

#include <string>
#include <vector>

namespace pomdp_rl {
namespace learning {

// Copies the parameters into `flat` (allocated to their total size when undefined) and makes
// each parameter a view of it.
void gather_into(std::vector<torch::Tensor>& parameters, torch::Tensor& flat);

class FlatAdam {
 public:
  FlatAdam(std::vector<torch::Tensor> parameters, double lr, double beta1 = 0.9, double beta2 = 0.999,
           double eps = 1e-8);

  void zero_grad() { grad_.zero_(); }  // gradients accumulate into the flat buffer
  void step();
  // Gathers the parameters into the buffer again; call it after loading a module, which gives
  // the parameters storage of their own.
  void regather();

  const torch::Tensor& values() const { return flat_; }  // the parameters, gathered

  void save(const std::string& path) const;
  void load(const std::string& path);

 private:
  std::vector<torch::Tensor> parameters_;
  torch::Tensor flat_, grad_, exp_avg_, exp_avg_sq_;  // (total) each
  long step_ = 0;
  double lr_, beta1_, beta2_, eps_;
};

}  // namespace learning
}  // namespace pomdp_rl
