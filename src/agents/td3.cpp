#include "pomdp_rl/agents/td3.h"
#include "pomdp_rl/learning/parameters.h"

#include <algorithm>
#include <stdexcept>

namespace pomdp_rl {
namespace agents {
namespace {

PolicyInput current_input(const NStepBatch& b) {
  return {b.observation, b.history_observation, b.history_action, b.history_length};
}

PolicyInput bootstrap_input(const NStepBatch& b) {
  return {b.bootstrap_observation, b.bootstrap_history_observation, b.bootstrap_history_action,
          b.bootstrap_history_length};
}


}  // namespace

Td3Networks mlp_td3_networks(const AgentShape& shape, const Td3Config& config) {
  const ActionScale scale(shape.action_low, shape.action_high);
  const auto hidden = config.loop.hidden;
  return {[=] { return std::make_shared<MlpActor>(shape.obs_dim, shape.act_dim, hidden, scale); },
          [=] { return std::make_shared<MlpCritic>(shape.obs_dim, shape.act_dim, hidden); }};
}

void Td3Config::validate() const {
  loop.validate();
  require_positive("pi_lr", pi_lr);
  require_positive("q_lr", q_lr);
  require_at_least("policy_delay", policy_delay, 1);
  for (const auto& [field, value] : {std::pair{"act_noise", act_noise}, std::pair{"target_noise", target_noise},
                                     std::pair{"noise_clip", noise_clip}})
    if (!(value >= 0)) throw std::invalid_argument(std::string(field) + ": must be >= 0");
  require_at_least("history", history, 0);
  require_at_least("width", width, 1);
}

Td3::Td3(const AgentShape& shape, const Td3Config& config, std::uint64_t seed)
    : Td3(shape, config, seed, mlp_td3_networks(shape, config)) {}

Td3::Td3(const AgentShape& shape, const Td3Config& config, std::uint64_t seed, const Td3Networks& networks)
    : OffPolicyAgent(shape, config.loop, seed), config_(config) {
  config.validate();
  seed_network_init(seed);
  actor_ = networks.make_actor();
  q1_ = networks.make_critic();
  q2_ = networks.make_critic();
  actor_target_ = networks.make_actor();
  q1_target_ = networks.make_critic();
  q2_target_ = networks.make_critic();
  copy_parameters(*actor_target_, *actor_);
  copy_parameters(*q1_target_, *q1_);
  copy_parameters(*q2_target_, *q2_);
  pi_optimizer_ = std::make_unique<FlatAdam>(actor_->parameters(), config.pi_lr);
  q_optimizer_ = std::make_unique<FlatAdam>(joined_parameters(*q1_, *q2_), config.q_lr);
  // The targets in the order of the online parameters' buffers, for Polyak averaging.
  std::vector<torch::Tensor> actor_target_params = actor_target_->parameters();
  std::vector<torch::Tensor> critic_target_params = joined_parameters(*q1_target_, *q2_target_);
  gather_into(actor_target_params, actor_target_values_);
  gather_into(critic_target_params, critic_target_values_);
}

std::vector<double> Td3::act(const std::vector<double>& observation, const EpisodeHistory& history,
                             bool deterministic) {
  torch::NoGradGuard no_grad;
  std::vector<double> action =
      to_vector(actor_->forward(single_input(observation, history, shape_.obs_dim, shape_.act_dim)));
  if (deterministic) return action;
  for (std::size_t i = 0; i < action.size(); ++i)
    action[i] += config_.act_noise * 0.5 * (shape_.action_high[i] - shape_.action_low[i]) * explore_stream_.normal();
  return clip_to_bounds(action);
}

torch::Tensor Td3::critic_target(const NStepBatch& batch) {
  torch::NoGradGuard no_grad;
  const PolicyInput next = bootstrap_input(batch);
  // The targets' forward passes reuse their networks' buffers (no backward follows).
  const torch::Tensor target_action = actor_target_->forward_pass(next).contiguous();
  const torch::Tensor noise = torch::randn(target_action.sizes(), update_noise_);
  // The smoothed action clamp(target_action + clamp(noise * sigma, -c, c) * half_range, low,
  // high), element by element in float, as libtorch's ops in that order would round it.
  torch::Tensor smoothed = torch::empty_like(target_action);
  {
    const long batch_size = target_action.size(0), act_dim = target_action.size(1);
    const float sigma = static_cast<float>(config_.target_noise), clip = static_cast<float>(config_.noise_clip);
    const float *action = target_action.data_ptr<float>(), *draw = noise.data_ptr<float>();
    const float *half = scale_.half_range.data_ptr<float>(), *low = low_.data_ptr<float>(), *high = high_.data_ptr<float>();
    float* out = smoothed.data_ptr<float>();
    for (long r = 0; r < batch_size; ++r)
      for (long j = 0; j < act_dim; ++j) {
        const long i = r * act_dim + j;
        const float offset = std::clamp(draw[i] * sigma, -clip, clip) * half[j];
        out[i] = std::max(std::min(action[i] + offset, high[j]), low[j]);
      }
  }
  const torch::Tensor q1 = q1_target_->forward_pass(next, smoothed).contiguous();
  const torch::Tensor q2 = q2_target_->forward_pass(next, smoothed).contiguous();
  // The paper's n-step target r + discount min(Q1', Q2'); the discount is 0 past a terminal.
  const torch::Tensor reward = batch.reward.contiguous(), discount = batch.bootstrap_discount.contiguous();
  torch::Tensor y = torch::empty_like(reward);
  const float *r = reward.data_ptr<float>(), *d = discount.data_ptr<float>();
  const float *a = q1.data_ptr<float>(), *b = q2.data_ptr<float>();
  float* out = y.data_ptr<float>();
  for (long i = 0; i < y.numel(); ++i) out[i] = r[i] + d[i] * std::min(a[i], b[i]);
  return y;
}

Metrics Td3::update() {
  double q_loss_sum = 0, pi_loss_sum = 0, q_sum = 0;
  int pi_updates = 0;
  for (int j = 0; j < loop_.update_every; ++j) {
    const NStepBatch batch = replay_.sample(loop_.batch_size, loop_.n, loop_.gamma, replay_stream_, config_.history);
    const PolicyInput now = current_input(batch);
    const torch::Tensor y = critic_target(batch);
    const double batch_size = static_cast<double>(batch.reward.size(0));
    const torch::Tensor q1 = q1_->forward_pass(now, batch.action);
    const CriticLoss loss = critic_loss(q1, q2_->forward_pass(now, batch.action), y);
    q1_->backward_pass(loss.grad1, /*weight_gradients=*/true, /*action_gradient=*/false);
    q2_->backward_pass(loss.grad2, /*weight_gradients=*/true, /*action_gradient=*/false);
    q_optimizer_->step();
    q_loss_sum += loss.value;
    q_sum += loss.q1_mean;
    ++gradient_steps_;

    if (gradient_steps_ % config_.policy_delay == 0) {
      // The actor climbs Q1, -mean(Q1(o, mu(o))); Q1 is held fixed (no gradients of its own).
      const torch::Tensor q = q1_->forward_pass(now, actor_->forward_pass(now));
      const torch::Tensor grad_action = q1_->backward_pass(torch::full_like(q, -1.0 / batch_size),
                                                           /*weight_gradients=*/false, /*action_gradient=*/true);
      actor_->backward_pass(grad_action);
      pi_optimizer_->step();
      pi_loss_sum += -q.mean().item<double>();
      ++pi_updates;
      polyak_update(actor_target_values_, pi_optimizer_->values(), loop_.polyak);
      polyak_update(critic_target_values_, q_optimizer_->values(), loop_.polyak);
    }
  }
  return {{"loss_q", q_loss_sum / loop_.update_every},
          {"loss_pi", pi_updates > 0 ? pi_loss_sum / pi_updates : 0.0},
          {"q_mean", q_sum / loop_.update_every}};
}

std::vector<std::pair<std::string, torch::nn::Module*>> Td3::checkpointed_networks() const {
  return {{"actor", actor_.get()}, {"actor_target", actor_target_.get()}, {"q1", q1_.get()},
          {"q2", q2_.get()},       {"q1_target", q1_target_.get()},       {"q2_target", q2_target_.get()}};
}

std::vector<std::pair<std::string, FlatAdam*>> Td3::checkpointed_optimizers() const {
  return {{"pi_optimizer", pi_optimizer_.get()}, {"q_optimizer", q_optimizer_.get()}};
}

ExportedActor Td3::exported_actor(const Td3Config& config, const AgentShape& shape, const std::string& checkpoint) {
  // Loaded into a network built as the agent builds it: a checkpoint of other sizes fails by name.
  MlpActor actor(shape.obs_dim, shape.act_dim, config.loop.hidden, ActionScale(shape.action_low, shape.action_high));
  load_module(actor, checkpoint + "/actor.pt");
  ExportedActor exported;
  append_mlp_layers(exported, actor, "net.", config.loop.hidden.size() + 1, Activation::kRelu, std::nullopt);
  exported.tanh_output = true;
  return exported;
}

}  // namespace agents
}  // namespace pomdp_rl
