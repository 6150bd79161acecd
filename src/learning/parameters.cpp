#include "pomdp_rl/learning/parameters.h"

#include <sstream>
#include <stdexcept>

#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/base/random.h"

namespace pomdp_rl {
namespace learning {

void seed_network_init(std::uint64_t seed) { torch::manual_seed(derive_seed(seed, kNetworkInitStream)); }

namespace {

// One pass where libtorch's ops take two; compiled as flat_adam.cpp is, for the same reasons.
__attribute__((target_clones("avx512f", "avx2", "default"))) void polyak_pass(long n, float* target,
                                                                              const float* source, float polyak,
                                                                              float one_minus_polyak) {
  for (long i = 0; i < n; ++i) target[i] = target[i] * polyak + source[i] * one_minus_polyak;
}

}  // namespace

void polyak_update(torch::Tensor& target, const torch::Tensor& source, double polyak) {
  if (target.numel() != source.numel() || !target.is_contiguous() || !source.is_contiguous())
    throw std::logic_error("polyak_update: the target and the source must be buffers of one size");
  // 1 - polyak in double, as libtorch's alpha: in float it would lose digits to the cancellation.
  polyak_pass(target.numel(), target.data_ptr<float>(), source.data_ptr<float>(), static_cast<float>(polyak),
              static_cast<float>(1.0 - polyak));
}

std::vector<torch::Tensor> joined_parameters(const torch::nn::Module& a, const torch::nn::Module& b) {
  std::vector<torch::Tensor> params = a.parameters();
  for (const auto& p : b.parameters()) params.push_back(p);
  return params;
}

void copy_parameters(torch::nn::Module& target, const torch::nn::Module& source) {
  torch::NoGradGuard no_grad;
  const auto target_params = target.parameters();
  const auto source_params = source.parameters();
  for (std::size_t i = 0; i < target_params.size(); ++i) target_params[i].copy_(source_params[i]);
}

void save_archive(torch::serialize::OutputArchive& archive, const std::string& path) {
  std::ostringstream bytes;
  archive.save_to(bytes);
  write_file(path, bytes.str());
}

void save_tensor(const torch::Tensor& tensor, const std::string& path) {
  std::ostringstream bytes;
  torch::save(tensor, bytes);
  write_file(path, bytes.str());
}

void save_module(const torch::nn::Module& module, const std::string& path) {
  torch::serialize::OutputArchive archive;
  module.save(archive);
  save_archive(archive, path);
}

namespace {

void load_into(torch::nn::Module& module, torch::serialize::InputArchive& archive, const std::string& path) {
  torch::NoGradGuard no_grad;
  const auto copy = [&](const std::string& name, torch::Tensor& into, bool is_buffer) {
    torch::Tensor value;
    archive.read(name, value, is_buffer);
    if (!value.sizes().equals(into.sizes()))
      throw std::invalid_argument("checkpoint: " + path + " holds " + name + " of another size (other networks)");
    into.copy_(value);
  };
  for (auto& p : module.named_parameters(/*recurse=*/false)) copy(p.key(), p.value(), false);
  for (auto& b : module.named_buffers(/*recurse=*/false)) copy(b.key(), b.value(), true);
  for (const auto& child : module.named_children()) {
    torch::serialize::InputArchive child_archive;
    archive.read(child.key(), child_archive);
    load_into(*child.value(), child_archive, path);
  }
}

}  // namespace

void load_module(torch::nn::Module& module, const std::string& path) {
  torch::serialize::InputArchive archive;
  archive.load_from(path);
  load_into(module, archive, path);
}

void save_generator(const at::Generator& generator, const std::string& path) {
  save_tensor(generator.get_state(), path);
}

void load_generator(at::Generator& generator, const std::string& path) {
  torch::Tensor state;
  torch::load(state, path);
  generator.set_state(state);
}

}  // namespace learning
}  // namespace pomdp_rl
