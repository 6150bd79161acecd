// The parameters of torch modules: averaged and copied between networks, and saved and loaded
// as checkpoint pieces (with optimisers and generators).
#pragma once

#include "pomdp_rl/base/layers.h"

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace pomdp_rl {
namespace learning {

// target <- polyak * target + (1 - polyak) * source, over parameters gathered into flat buffers
// of the same order (gather_into, FlatAdam::values): one pass (std::logic_error when the two
// differ in size or are not contiguous).
void polyak_update(torch::Tensor& target, const torch::Tensor& source, double polyak);
// The parameters of a, then those of b (twin critics, optimised and averaged together).
std::vector<torch::Tensor> joined_parameters(const torch::nn::Module& a, const torch::nn::Module& b);
// target <- source, parameter by parameter.
void copy_parameters(torch::nn::Module& target, const torch::nn::Module& source);

// Checkpoint pieces. Each is serialised in memory and written by base::write_file, which checks
// every byte reaches the disk: torch's own file writer reports a full disk from a destructor, as
// a terminate.
void save_archive(torch::serialize::OutputArchive& archive, const std::string& path);
void save_tensor(const torch::Tensor& tensor, const std::string& path);
void save_module(const torch::nn::Module& module, const std::string& path);
// Loads the saved values into the module's own parameter and buffer tensors (by name, sizes
// checked), so that views of them (flat buffers of optimisers and targets) stay valid.
void load_module(torch::nn::Module& module, const std::string& path);
template <typename Optimizer>
void save_optimizer(const Optimizer& optimizer, const std::string& path) {
  torch::serialize::OutputArchive archive;
  optimizer.save(archive);
  save_archive(archive, path);
}
template <typename Optimizer>
void load_optimizer(Optimizer& optimizer, const std::string& path) {
  torch::serialize::InputArchive archive;
  archive.load_from(path);
  optimizer.load(archive);
}
void save_generator(const at::Generator& generator, const std::string& path);
void load_generator(at::Generator& generator, const std::string& path);

// Seeds torch's global generator, which initialises network weights, from the run seed (its
// stream kNetworkInitStream).
void seed_network_init(std::uint64_t seed);

}  // namespace learning
}  // namespace pomdp_rl
