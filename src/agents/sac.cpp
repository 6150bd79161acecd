#include "pomdp_rl/agents/sac.h"
#include "pomdp_rl/learning/parameters.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pomdp_rl {
namespace agents {

void SacConfig::validate() const {
  loop.validate();
  require_positive("lr", lr);
  if (!(alpha >= 0)) throw std::invalid_argument("alpha: must be >= 0");
  if (automatic_alpha && !(alpha > 0))
    throw std::invalid_argument("alpha: the initial alpha of automatic_alpha must be > 0");
}

Sac::Sac(const AgentShape& shape, const SacConfig& config, std::uint64_t seed)
    : OffPolicyAgent(shape, config.loop, seed), config_(config) {
  config.validate();
  seed_network_init(seed);
  const auto& h = config.loop.hidden;
  actor_ = SquashedGaussianActor(shape.obs_dim, shape.act_dim, h, scale_);
  q1_ = std::make_shared<MlpCritic>(shape.obs_dim, shape.act_dim, h);
  q2_ = std::make_shared<MlpCritic>(shape.obs_dim, shape.act_dim, h);
  q1_target_ = std::make_shared<MlpCritic>(shape.obs_dim, shape.act_dim, h);
  q2_target_ = std::make_shared<MlpCritic>(shape.obs_dim, shape.act_dim, h);
  copy_parameters(*q1_target_, *q1_);
  copy_parameters(*q2_target_, *q2_);
  pi_optimizer_ = std::make_unique<FlatAdam>(actor_->parameters(), config.lr);
  q_optimizer_ = std::make_unique<FlatAdam>(joined_parameters(*q1_, *q2_), config.lr);
  std::vector<torch::Tensor> critic_target_params = joined_parameters(*q1_target_, *q2_target_);
  gather_into(critic_target_params, critic_target_values_);  // in q_optimizer_'s order
  log_alpha_ = torch::full({1}, std::log(std::max(config.alpha, 1e-12)), torch::requires_grad(config.automatic_alpha));
  if (config.automatic_alpha)
    alpha_optimizer_ = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{log_alpha_},
                                                            torch::optim::AdamOptions(config.lr));
}

double Sac::alpha() const { return config_.automatic_alpha ? std::exp(log_alpha_.item<double>()) : config_.alpha; }

std::vector<double> Sac::act(const std::vector<double>& observation, const EpisodeHistory& history,
                             bool deterministic) {
  torch::NoGradGuard no_grad;
  const PolicyInput input = single_input(observation, history, shape_.obs_dim, shape_.act_dim);
  // Only exploring actions draw noise: evaluations leave the training stream untouched.
  torch::Tensor eps = torch::zeros({1, shape_.act_dim});
  float* e = eps.data_ptr<float>();
  if (!deterministic)
    for (int i = 0; i < shape_.act_dim; ++i) e[i] = static_cast<float>(explore_stream_.normal());
  return clip_to_bounds(to_vector(actor_->forward(input.observation, eps, deterministic).action));
}

torch::Tensor Sac::critic_target(const NStepBatch& batch) {
  torch::NoGradGuard no_grad;
  const torch::Tensor eps = torch::randn({batch.bootstrap_observation.size(0), shape_.act_dim}, update_noise_);
  // The written-out pass (its buffers are written again by the policy's own pass below).
  const SquashedSample next = actor_->forward_pass(batch.bootstrap_observation, eps);
  const torch::Tensor q_target = torch::min(q1_target_->forward_pass(batch.bootstrap_observation, next.action),
                                            q2_target_->forward_pass(batch.bootstrap_observation, next.action));
  return batch.reward + batch.bootstrap_discount * (q_target - alpha() * next.log_prob);
}

Metrics Sac::update() {
  double q_loss_sum = 0, pi_loss_sum = 0, entropy_sum = 0;
  for (int j = 0; j < loop_.update_every; ++j) {
    const NStepBatch batch = replay_.sample(loop_.batch_size, loop_.n, loop_.gamma, replay_stream_);
    const torch::Tensor y = critic_target(batch);
    const double batch_size = static_cast<double>(batch.reward.size(0));
    const CriticLoss loss = critic_loss(q1_->forward_pass(batch.observation, batch.action),
                                        q2_->forward_pass(batch.observation, batch.action), y);
    q1_->backward_pass(loss.grad1, /*weight_gradients=*/true, /*action_gradient=*/false);
    q2_->backward_pass(loss.grad2, /*weight_gradients=*/true, /*action_gradient=*/false);
    q_optimizer_->step();

    // The policy is updated at every gradient step against the online critics, held fixed:
    // loss mean(alpha log pi(a|o) - min(Q1, Q2)(o, a)), a = the reparameterised sample.
    const torch::Tensor eps = torch::randn({batch.observation.size(0), shape_.act_dim}, update_noise_);
    const SquashedSample sample = actor_->forward_pass(batch.observation, eps);
    const torch::Tensor qa1 = q1_->forward_pass(batch.observation, sample.action);
    const torch::Tensor qa2 = q2_->forward_pass(batch.observation, sample.action);
    // loss mean(alpha log pi - min(Q1, Q2)) and the entropy -mean(log pi) (in double, for the
    // metrics); the minimum's gradient -1/B goes to the smaller critic (half to each on a tie,
    // as autograd's), in one pass.
    const double current_alpha = alpha();
    const torch::Tensor a1 = qa1.contiguous(), a2 = qa2.contiguous(), log_prob = sample.log_prob.contiguous();
    torch::Tensor grad_q1 = torch::empty_like(a1), grad_q2 = torch::empty_like(a2);
    double pi_loss = 0, entropy = 0;
    {
      const float *q1v = a1.data_ptr<float>(), *q2v = a2.data_ptr<float>(), *lp = log_prob.data_ptr<float>();
      float *g1 = grad_q1.data_ptr<float>(), *g2 = grad_q2.data_ptr<float>();
      const float grad_min = static_cast<float>(-1.0 / batch_size);
      for (long i = 0; i < a1.numel(); ++i) {
        const float to_q1 = q1v[i] < q2v[i] ? 1.0f : q1v[i] == q2v[i] ? 0.5f : 0.0f;
        g1[i] = grad_min * to_q1;
        g2[i] = grad_min * (1.0f - to_q1);
        pi_loss += current_alpha * lp[i] - std::min(q1v[i], q2v[i]);
        entropy -= lp[i];
      }
      pi_loss /= batch_size;
      entropy /= batch_size;
    }
    const torch::Tensor grad_action =
        q1_->backward_pass(grad_q1, /*weight_gradients=*/false, /*action_gradient=*/true) +
        q2_->backward_pass(grad_q2, /*weight_gradients=*/false, /*action_gradient=*/true);
    actor_->backward_pass(grad_action, torch::full_like(qa1, current_alpha / batch_size));
    pi_optimizer_->step();

    if (config_.automatic_alpha) {
      const double target_entropy = -shape_.act_dim;
      const torch::Tensor alpha_loss = -(log_alpha_ * (sample.log_prob + target_entropy)).mean();
      alpha_optimizer_->zero_grad();
      alpha_loss.backward();
      alpha_optimizer_->step();
    }
    polyak_update(critic_target_values_, q_optimizer_->values(), loop_.polyak);
    ++gradient_steps_;
    q_loss_sum += loss.value;
    pi_loss_sum += pi_loss;
    entropy_sum += entropy;
  }
  return {{"loss_q", q_loss_sum / loop_.update_every},
          {"loss_pi", pi_loss_sum / loop_.update_every},
          {"entropy", entropy_sum / loop_.update_every},
          {"alpha", alpha()}};
}

std::vector<std::pair<std::string, torch::nn::Module*>> Sac::checkpointed_networks() const {
  return {{"actor", actor_.ptr().get()}, {"q1", q1_.get()}, {"q2", q2_.get()},
          {"q1_target", q1_target_.get()}, {"q2_target", q2_target_.get()}};
}

std::vector<std::pair<std::string, FlatAdam*>> Sac::checkpointed_optimizers() const {
  return {{"pi_optimizer", pi_optimizer_.get()}, {"q_optimizer", q_optimizer_.get()}};
}

ExportedActor Sac::exported_actor(const SacConfig& config, const AgentShape& shape, const std::string& checkpoint) {
  SquashedGaussianActor actor(shape.obs_dim, shape.act_dim, config.loop.hidden,
                              ActionScale(shape.action_low, shape.action_high));
  load_module(*actor, checkpoint + "/actor.pt");
  // The trunk's layers all end in ReLU (its last one too); the mean head is linear.
  ExportedActor exported;
  append_mlp_layers(exported, *actor, "trunk.", config.loop.hidden.size(), Activation::kRelu, Activation::kRelu);
  exported.layers.push_back(exported_linear(*actor, "mean", std::nullopt));
  exported.tanh_output = true;
  return exported;
}

void Sac::save_extra(const std::string& d) const {
  save_tensor(log_alpha_, d + "/log_alpha.pt");
  if (alpha_optimizer_) save_optimizer(*alpha_optimizer_, d + "/alpha_optimizer.pt");
}

void Sac::load_extra(const std::string& d) {
  torch::Tensor log_alpha;
  torch::load(log_alpha, d + "/log_alpha.pt");
  {
    torch::NoGradGuard no_grad;
    log_alpha_.copy_(log_alpha);
  }
  if (alpha_optimizer_) load_optimizer(*alpha_optimizer_, d + "/alpha_optimizer.pt");
}

}  // namespace agents
}  // namespace pomdp_rl
