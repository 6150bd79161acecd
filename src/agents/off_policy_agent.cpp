#include "pomdp_rl/agents/off_policy_agent.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "pomdp_rl/learning/named_state.h"
#include "pomdp_rl/learning/parameters.h"

namespace pomdp_rl {
namespace agents {

void OffPolicyConfig::validate() const {
  require_at_least("n", n, 1);
  require_at_least("batch_size", batch_size, 1);
  require_at_least("update_every", update_every, 1);
  require_at_least("start_steps", start_steps, 0);
  require_at_least("update_after", update_after, 0);
  require_at_least("replay_size", static_cast<long>(replay_size), 1);
  require_unit_interval("gamma", gamma);
  require_unit_interval("polyak", polyak);
  require_layers(hidden);
}

namespace {

const OffPolicyConfig& validated(const OffPolicyConfig& loop) {
  loop.validate();  // before the replay is allocated
  return loop;
}

}  // namespace

OffPolicyAgent::OffPolicyAgent(const AgentShape& shape, const OffPolicyConfig& loop, std::uint64_t seed)
    : shape_(shape),
      loop_(validated(loop)),
      scale_(shape.action_low, shape.action_high),
      replay_(loop.replay_size, shape.obs_dim, shape.act_dim),
      explore_stream_(RandomStream::derived(seed, kExploreStream)),
      replay_stream_(RandomStream::derived(seed, kReplayStream)),
      update_noise_(at::detail::createCPUGenerator(derive_seed(seed, kUpdateNoiseStream))) {
  std::vector<float> low(shape.action_low.begin(), shape.action_low.end());
  std::vector<float> high(shape.action_high.begin(), shape.action_high.end());
  low_ = torch::tensor(low);
  high_ = torch::tensor(high);
}

OffPolicyAgent::CriticLoss OffPolicyAgent::critic_loss(const torch::Tensor& q1, const torch::Tensor& q2,
                                                       const torch::Tensor& y) {
  const torch::Tensor a = q1.contiguous(), b = q2.contiguous(), target = y.contiguous();
  const long batch = target.numel();
  CriticLoss loss{0, 0, torch::empty_like(target), torch::empty_like(target)};
  const float *qa = a.data_ptr<float>(), *qb = b.data_ptr<float>(), *t = target.data_ptr<float>();
  float *ga = loss.grad1.data_ptr<float>(), *gb = loss.grad2.data_ptr<float>();
  const float scale = static_cast<float>(2.0 / batch);
  double squares_a = 0, squares_b = 0, sum_a = 0;
  for (long i = 0; i < batch; ++i) {
    const float error_a = qa[i] - t[i], error_b = qb[i] - t[i];
    ga[i] = error_a * scale;
    gb[i] = error_b * scale;
    squares_a += static_cast<double>(error_a) * error_a;
    squares_b += static_cast<double>(error_b) * error_b;
    sum_a += qa[i];
  }
  loss.value = (squares_a + squares_b) / batch;
  loss.q1_mean = sum_a / batch;
  return loss;
}

std::vector<double> OffPolicyAgent::clip_to_bounds(std::vector<double> action) const {
  for (std::size_t i = 0; i < action.size(); ++i)
    action[i] = std::clamp(action[i], shape_.action_low[i], shape_.action_high[i]);
  return action;
}

std::vector<double> OffPolicyAgent::to_vector(const torch::Tensor& action) {
  const torch::Tensor a = action.reshape({-1}).to(torch::kFloat64).contiguous();
  return std::vector<double>(a.data_ptr<double>(), a.data_ptr<double>() + a.numel());
}

void OffPolicyAgent::save(const std::string& directory, const std::string& previous) const {
  for (const auto& [name, network] : checkpointed_networks()) save_module(*network, directory + "/" + name + ".pt");
  for (const auto& [name, optimizer] : checkpointed_optimizers()) optimizer->save(directory + "/" + name + ".pt");
  save_extra(directory);
  replay_.save(directory, previous);
  save_named_values({{"explore_stream", explore_stream_.save_state()},
                     {"replay_stream", replay_stream_.save_state()},
                     {"gradient_steps", std::to_string(gradient_steps_)}},
                    directory + "/agent_state.yaml");
  save_generator(update_noise_, directory + "/update_noise.pt");
}

void OffPolicyAgent::load(const std::string& directory) {
  for (const auto& [name, network] : checkpointed_networks()) load_module(*network, directory + "/" + name + ".pt");
  // Loading gave the parameters storage of their own: gather them into the optimisers again.
  for (const auto& [name, optimizer] : checkpointed_optimizers()) {
    optimizer->regather();
    optimizer->load(directory + "/" + name + ".pt");
  }
  load_extra(directory);
  replay_.load(directory);
  auto state = load_named_values(directory + "/agent_state.yaml", {"explore_stream", "replay_stream", "gradient_steps"});
  explore_stream_.load_state(state["explore_stream"]);
  replay_stream_.load_state(state["replay_stream"]);
  gradient_steps_ = std::stol(state["gradient_steps"]);
  load_generator(update_noise_, directory + "/update_noise.pt");
}

}  // namespace agents
}  // namespace pomdp_rl
