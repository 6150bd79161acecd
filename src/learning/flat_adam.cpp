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

namespace {

// Adam's update of each element in one pass over the four buffers, where libtorch's ops take
// eight (each a pass of its own, two with a temporary). This file is compiled with
// -fno-math-errno, so that sqrt vectorises, and -ffp-contract=off, so that no multiply-add is
// fused: each clone below (the widest the CPU has is chosen at load time) rounds every element
// alike.
__attribute__((target_clones("avx512f", "avx2", "default"))) void adam_pass(
    long n, float* values, const float* grad, float* exp_avg, float* exp_avg_sq, float beta1, float one_minus_beta1,
    float beta2, float one_minus_beta2, float sqrt_bias_correction2, float eps, float step_size) {
  for (long i = 0; i < n; ++i) {
    const float m = exp_avg[i] * beta1 + grad[i] * one_minus_beta1;
    const float v = exp_avg_sq[i] * beta2 + grad[i] * grad[i] * one_minus_beta2;
    exp_avg[i] = m;
    exp_avg_sq[i] = v;
    values[i] -= step_size * m / (std::sqrt(v) / sqrt_bias_correction2 + eps);
  }
}

}  // namespace

void FlatAdam::step() {
  ++step_;
  const double bias_correction1 = 1.0 - std::pow(beta1_, step_);
  const double bias_correction2 = 1.0 - std::pow(beta2_, step_);
  // 1 - beta in double: in float, 1 - 0.999f is 1.3e-5 away from 0.001.
  adam_pass(flat_.numel(), flat_.data_ptr<float>(), grad_.data_ptr<float>(), exp_avg_.data_ptr<float>(),
            exp_avg_sq_.data_ptr<float>(), static_cast<float>(beta1_), static_cast<float>(1.0 - beta1_),
            static_cast<float>(beta2_), static_cast<float>(1.0 - beta2_),
            static_cast<float>(std::sqrt(bias_correction2)), static_cast<float>(eps_),
            static_cast<float>(lr_ / bias_correction1));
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
