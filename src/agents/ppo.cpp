#include "pomdp_rl/agents/ppo.h"

#include <cmath>
#include <stdexcept>

#include "pomdp_rl/learning/named_state.h"
#include "pomdp_rl/learning/parameters.h"

namespace pomdp_rl {
namespace agents {

Advantages gae_advantages(const AdvantageInputs& in, double gamma, double lam) {
  const std::size_t T = in.reward.size();
  Advantages out{std::vector<double>(T), std::vector<double>(T)};
  double advantage = 0.0, ret = 0.0;
  for (std::size_t i = T; i-- > 0;) {
    const double bootstrap = in.terminated[i] ? 0.0 : in.next_value[i];
    if (in.path_end[i]) {
      advantage = 0.0;
      ret = bootstrap;  // V of the last observation of a cut path, 0 after a terminal one
    }
    const double delta = in.reward[i] + gamma * bootstrap - in.value[i];
    advantage = delta + gamma * lam * advantage;
    ret = in.reward[i] + gamma * ret;
    out.advantage[i] = advantage;
    out.target[i] = ret;
  }
  return out;
}

Advantages n_step_advantages(const AdvantageInputs& in, double gamma, int n) {
  const std::size_t T = in.reward.size();
  Advantages out{std::vector<double>(T), std::vector<double>(T)};
  for (std::size_t t = 0; t < T; ++t) {
    double g = 0.0, discount = 1.0;
    for (std::size_t j = t; j < T && j < t + n; ++j) {
      g += discount * in.reward[j];
      discount *= gamma;
      if (in.terminated[j]) break;
      if (in.path_end[j] || j + 1 == t + n) {
        g += discount * in.next_value[j];
        break;
      }
    }
    out.target[t] = g;
    out.advantage[t] = g - in.value[t];
  }
  return out;
}

void PpoConfig::validate() const {
  require_at_least("steps_per_epoch", steps_per_epoch, 1);
  require_at_least("pi_iters", pi_iters, 1);
  require_at_least("vf_iters", vf_iters, 1);
  require_positive("pi_lr", pi_lr);
  require_positive("vf_lr", vf_lr);
  require_positive("clip", clip);
  require_unit_interval("lam", lam);
  require_unit_interval("gamma", gamma);
  require_at_least("n", n, 1);
  require_layers(hidden);
  // A standard deviation between e^-20 and e^2 (7.4): wider, the first actions are far outside
  // the action range and the losses overflow.
  require_in_range("log_std_init", log_std_init, -20, 2);
  if (pi_output != "tanh" && pi_output != "linear")
    throw std::invalid_argument("pi_output: unknown output '" + pi_output + "' (allowed: tanh, linear)");
}

Ppo::Ppo(const AgentShape& shape, const PpoConfig& config, std::uint64_t seed)
    : shape_(shape), config_(config), explore_stream_(RandomStream::derived(seed, kExploreStream)) {
  config.validate();
  tanh_mean_ = config.pi_output == "tanh";
  scale_ = ActionScale(shape.action_low, shape.action_high);
  seed_network_init(seed);
  mean_ = Mlp(shape.obs_dim, config.hidden, shape.act_dim, Activation::kTanh);
  value_ = Mlp(shape.obs_dim, config.hidden, 1, Activation::kTanh);
  log_std_ = torch::full({shape.act_dim}, config.log_std_init, torch::requires_grad());
  std::vector<torch::Tensor> pi_params = mean_->parameters();
  pi_params.push_back(log_std_);
  pi_optimizer_ = std::make_unique<torch::optim::Adam>(pi_params, torch::optim::AdamOptions(config.pi_lr));
  vf_optimizer_ = std::make_unique<torch::optim::Adam>(value_->parameters(), torch::optim::AdamOptions(config.vf_lr));
}

std::vector<double> Ppo::act(const std::vector<double>& observation, const EpisodeHistory&, bool deterministic) {
  torch::NoGradGuard no_grad;
  torch::Tensor obs = torch::empty({1, shape_.obs_dim});
  std::copy(observation.begin(), observation.end(), obs.data_ptr<float>());
  const torch::Tensor mean = mean_action(obs).reshape({-1}).to(torch::kFloat64).contiguous();
  const torch::Tensor std = torch::exp(log_std_).to(torch::kFloat64).contiguous();
  std::vector<double> action(mean.data_ptr<double>(), mean.data_ptr<double>() + shape_.act_dim);
  if (deterministic) {
    for (int i = 0; i < shape_.act_dim; ++i)
      action[i] = std::clamp(action[i], shape_.action_low[i], shape_.action_high[i]);
    return action;
  }
  for (int i = 0; i < shape_.act_dim; ++i) action[i] += std.data_ptr<double>()[i] * explore_stream_.normal();
  return action;
}

void Ppo::observe(const Experience& e) {
  observation_.insert(observation_.end(), e.observation.begin(), e.observation.end());
  action_.insert(action_.end(), e.action.begin(), e.action.end());
  next_observation_.insert(next_observation_.end(), e.next_observation.begin(), e.next_observation.end());
  reward_.push_back(e.reward);
  terminated_.push_back(e.terminated);
  path_end_.push_back(e.terminated || e.truncated);
}

torch::Tensor Ppo::mean_action(const torch::Tensor& observation) {
  const torch::Tensor out = mean_->forward(observation);
  return tanh_mean_ ? scale_.to_bounds(torch::tanh(out)) : out;
}

torch::Tensor Ppo::log_prob(const torch::Tensor& observation, const torch::Tensor& action) {
  const torch::Tensor z = (action - mean_action(observation)) * torch::exp(-log_std_);
  return (-0.5 * z * z - log_std_ - 0.5 * std::log(2.0 * M_PI)).sum(-1);
}

Metrics Ppo::update() {
  const long T = static_cast<long>(reward_.size());
  const torch::Tensor obs = torch::from_blob(observation_.data(), {T, shape_.obs_dim}).clone();
  const torch::Tensor act = torch::from_blob(action_.data(), {T, shape_.act_dim}).clone();
  const torch::Tensor next_obs = torch::from_blob(next_observation_.data(), {T, shape_.obs_dim}).clone();

  AdvantageInputs in;
  in.reward = reward_;
  in.terminated = terminated_;
  in.path_end = path_end_;
  in.path_end.back() = true;  // the epoch boundary cuts the ongoing path: bootstrap it
  torch::Tensor logp_old;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor v = value_->forward(obs).squeeze(-1).to(torch::kFloat64).contiguous();
    const torch::Tensor v_next = value_->forward(next_obs).squeeze(-1).to(torch::kFloat64).contiguous();
    in.value.assign(v.data_ptr<double>(), v.data_ptr<double>() + T);
    in.next_value.assign(v_next.data_ptr<double>(), v_next.data_ptr<double>() + T);
    logp_old = log_prob(obs, act);
  }
  const Advantages adv = config_.returns == PpoReturns::kGae ? gae_advantages(in, config_.gamma, config_.lam)
                                                              : n_step_advantages(in, config_.gamma, config_.n);
  torch::Tensor advantage = torch::tensor(adv.advantage).to(torch::kFloat32);
  advantage = (advantage - advantage.mean()) / (advantage.std(/*unbiased=*/false) + 1e-8);
  const torch::Tensor target = torch::tensor(adv.target).to(torch::kFloat32);

  double pi_loss_value = 0, kl_value = 0;
  int pi_iters = 0;
  for (; pi_iters < config_.pi_iters; ++pi_iters) {
    const torch::Tensor logp = log_prob(obs, act);
    const torch::Tensor ratio = torch::exp(logp - logp_old);
    const torch::Tensor clipped = torch::clamp(ratio, 1.0 - config_.clip, 1.0 + config_.clip);
    const torch::Tensor pi_loss = -torch::min(ratio * advantage, clipped * advantage).mean();
    kl_value = (logp_old - logp).mean().item<double>();
    if (kl_value > 1.5 * config_.target_kl) break;  // early stop at the target KL
    pi_optimizer_->zero_grad();
    pi_loss.backward();
    pi_optimizer_->step();
    pi_loss_value = pi_loss.item<double>();
  }
  double v_loss_value = 0;
  for (int i = 0; i < config_.vf_iters; ++i) {
    const torch::Tensor v_loss = (value_->forward(obs).squeeze(-1) - target).pow(2).mean();
    vf_optimizer_->zero_grad();
    v_loss.backward();
    vf_optimizer_->step();
    v_loss_value = v_loss.item<double>();
  }
  const double entropy = (log_std_ + 0.5 * std::log(2.0 * M_PI * M_E)).sum().item<double>();

  observation_.clear();
  action_.clear();
  next_observation_.clear();
  reward_.clear();
  terminated_.clear();
  path_end_.clear();
  return {{"loss_pi", pi_loss_value}, {"loss_v", v_loss_value}, {"kl", kl_value},
          {"pi_iters", static_cast<double>(pi_iters)}, {"entropy", entropy}};
}

void Ppo::save(const std::string& d, const std::string& /*previous: PPO's epoch is small*/) const {
  save_module(*mean_, d + "/pi_mean.pt");
  save_tensor(log_std_, d + "/pi_log_std.pt");
  save_module(*value_, d + "/value.pt");
  save_optimizer(*pi_optimizer_, d + "/pi_optimizer.pt");
  save_optimizer(*vf_optimizer_, d + "/vf_optimizer.pt");
  // The epoch in progress, so that a resumed run completes it.
  const long T = static_cast<long>(reward_.size());
  std::vector<float> obs = observation_, act = action_, next = next_observation_;
  std::vector<double> flags;
  for (long t = 0; t < T; ++t) flags.push_back(terminated_[t] + 2.0 * path_end_[t]);
  save_named_tensors({{"observations", torch::from_blob(obs.data(), {T, shape_.obs_dim}).clone()},
                      {"actions", torch::from_blob(act.data(), {T, shape_.act_dim}).clone()},
                      {"next_observations", torch::from_blob(next.data(), {T, shape_.obs_dim}).clone()},
                      {"rewards", torch::tensor(reward_.empty() ? std::vector<double>{} : reward_, torch::kFloat64)},
                      {"flags", torch::tensor(flags, torch::kFloat64)}},  // terminated + 2 path end
                     d + "/epoch.pt");
  save_named_values({{"explore_stream", explore_stream_.save_state()}}, d + "/agent_state.yaml");
}

ExportedActor Ppo::exported_actor(const PpoConfig& config, const AgentShape& shape, const std::string& checkpoint) {
  Mlp mean(shape.obs_dim, config.hidden, shape.act_dim, Activation::kTanh);
  load_module(*mean, checkpoint + "/pi_mean.pt");
  ExportedActor exported;
  append_mlp_layers(exported, *mean, "", config.hidden.size() + 1, Activation::kTanh, std::nullopt);
  exported.tanh_output = config.pi_output == "tanh";
  return exported;
}

void Ppo::load(const std::string& d) {
  load_module(*mean_, d + "/pi_mean.pt");
  torch::Tensor log_std;
  torch::load(log_std, d + "/pi_log_std.pt");
  {
    torch::NoGradGuard no_grad;
    log_std_.copy_(log_std);
  }
  load_module(*value_, d + "/value.pt");
  load_optimizer(*pi_optimizer_, d + "/pi_optimizer.pt");
  load_optimizer(*vf_optimizer_, d + "/vf_optimizer.pt");
  NamedTensors epoch(d + "/epoch.pt");
  const auto as_floats = [](const torch::Tensor& t) {
    const torch::Tensor c = t.contiguous();
    return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  };
  observation_ = as_floats(epoch.get("observations"));
  action_ = as_floats(epoch.get("actions"));
  next_observation_ = as_floats(epoch.get("next_observations"));
  const torch::Tensor r = epoch.get("rewards").contiguous(), f = epoch.get("flags").contiguous();
  reward_.assign(r.data_ptr<double>(), r.data_ptr<double>() + r.numel());
  terminated_.clear();
  path_end_.clear();
  for (long t = 0; t < f.numel(); ++t) {
    const int flag = static_cast<int>(f.data_ptr<double>()[t]);
    terminated_.push_back(flag & 1);
    path_end_.push_back(flag & 2);
  }
  explore_stream_.load_state(load_named_values(d + "/agent_state.yaml", {"explore_stream"})["explore_stream"]);
}

}  // namespace agents
}  // namespace pomdp_rl
