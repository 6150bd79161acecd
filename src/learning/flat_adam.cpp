#include "pomdp_rl/learning/flat_adam.h"

#include <cmath>
#include <stdexcept>

#include "pomdp_rl/learning/named_state.h"

namespace pomdp_rl {
namespace learning {

FlatAdam::FlatAdam(std::vector<torch::Tensor> parameters, double lr, double beta1, double beta2, double eps)
    : parameters_(std::move(parameters)), lr_(lr), beta1_(beta1), beta2_(beta2), eps_(eps) {
  if (!(lr > 0)) throw std::invalid_argument("learning rate: must be > 0");
  long total = 0;
  for (const auto& p : parameters_) total += p.numel();
  grad_ = torch::zeros({total});
  exp_avg_ = torch::zeros({total});
  exp_avg_sq_ = torch::zeros({total});
  regather();
}

void gather_into(std::vector<torch::Tensor>& parameters, torch::Tensor& flat) {
  torch::NoGradGuard no_grad;
  if (!flat.defined()) {
    long total = 0;
    for (const auto& p : parameters) total += p.numel();
    flat = torch::empty({total});
  }
  long offset = 0;
  for (auto& p : parameters) {
    const long n = p.numel();
    torch::Tensor values = flat.narrow(0, offset, n).view(p.sizes());
    values.copy_(p);
    p.set_data(values);
    offset += n;
  }
}

void FlatAdam::regather() {
  gather_into(parameters_, flat_);
  long offset = 0;
  for (auto& p : parameters_) {
    // Autograd accumulates into a defined gradient in place, and the written-out backward passes
    // write into it, so this view collects it.
    p.mutable_grad() = grad_.narrow(0, offset, p.numel()).view(p.sizes());
    offset += p.numel();
  }
}

void FlatAdam::step() {
  torch::NoGradGuard no_grad;
  ++step_;
  const double bias_correction1 = 1.0 - std::pow(beta1_, step_);
  const double bias_correction2 = 1.0 - std::pow(beta2_, step_);
  exp_avg_.mul_(beta1_).add_(grad_, 1.0 - beta1_);
  exp_avg_sq_.mul_(beta2_).addcmul_(grad_, grad_, 1.0 - beta2_);
  const torch::Tensor denom = (exp_avg_sq_.sqrt() / std::sqrt(bias_correction2)).add_(eps_);
  flat_.addcdiv_(exp_avg_, denom, -lr_ / bias_correction1);
}

void FlatAdam::save(const std::string& path) const {
  save_named_tensors({{"exp_avg", exp_avg_}, {"exp_avg_sq", exp_avg_sq_}, {"step", torch::tensor({step_}, torch::kInt64)}},
                     path);
}

void FlatAdam::load(const std::string& path) {
  NamedTensors state(path);
  const torch::Tensor exp_avg = state.get("exp_avg"), exp_avg_sq = state.get("exp_avg_sq");
  if (exp_avg.numel() != exp_avg_.numel() || exp_avg_sq.numel() != exp_avg_sq_.numel())
    throw std::invalid_argument("checkpoint: optimiser state " + path + " belongs to other networks");
  torch::NoGradGuard no_grad;
  exp_avg_.copy_(exp_avg);
  exp_avg_sq_.copy_(exp_avg_sq);
  step_ = state.get("step").item<long>();
}

}  // namespace learning
}  // namespace pomdp_rl
