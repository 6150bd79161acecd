#include "pomdp_rl/agents/agent.h"

#include <malloc.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

// OpenBLAS's thread control, when OpenBLAS is the BLAS in use (a weak symbol otherwise null).
extern "C" void openblas_set_num_threads(int) __attribute__((weak));

namespace pomdp_rl {
namespace core {

void configure_training_process() {
  torch::set_num_threads(1);
  if (openblas_set_num_threads) openblas_set_num_threads(1);
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

void EpisodeHistory::push(const std::vector<double>& observation, const std::vector<double>& action) {
  if (length_ == 0) return;
  pairs_.emplace_back(observation, action);
  if (static_cast<int>(pairs_.size()) > length_) pairs_.pop_front();
}

PolicyInput single_input(const std::vector<double>& observation, const EpisodeHistory& history,
                         int obs_dim, int act_dim) {
  PolicyInput input;
  input.observation = torch::empty({1, obs_dim});
  std::copy(observation.begin(), observation.end(), input.observation.data_ptr<float>());
  const int H = history.length();
  if (H > 0) {
    input.history_observation = torch::zeros({1, H, obs_dim});
    input.history_action = torch::zeros({1, H, act_dim});
    float* o = input.history_observation.data_ptr<float>();
    float* a = input.history_action.data_ptr<float>();
    int i = 0;
    for (const auto& pair : history.pairs()) {
      std::copy(pair.first.begin(), pair.first.end(), o + i * obs_dim);
      std::copy(pair.second.begin(), pair.second.end(), a + i * act_dim);
      ++i;
    }
    input.history_length = torch::full({1}, static_cast<std::int64_t>(history.pairs().size()), torch::kInt64);
  }
  return input;
}

void polyak_update(torch::Tensor& target, const torch::Tensor& source, double polyak) {
  torch::NoGradGuard no_grad;
  target.mul_(polyak).add_(source, 1.0 - polyak);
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

void save_module(const torch::nn::Module& module, const std::string& path) {
  torch::serialize::OutputArchive archive;
  module.save(archive);
  archive.save_to(path);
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

void save_text(const std::string& text, const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string load_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("checkpoint: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void save_generator(const at::Generator& generator, const std::string& path) {
  torch::save(generator.get_state(), path);
}

void load_generator(at::Generator& generator, const std::string& path) {
  torch::Tensor state;
  torch::load(state, path);
  generator.set_state(state);
}

}  // namespace core
}  // namespace pomdp_rl
