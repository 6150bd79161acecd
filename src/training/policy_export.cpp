#include "pomdp_rl/training/policy_export.h"

#include <filesystem>
#include <stdexcept>

#include "pomdp_rl/learning/networks.h"
#include "pomdp_rl/training/trainer.h"
#include "pomdp_rl/learning/parameters.h"

namespace pomdp_rl {
namespace training {
namespace {

std::vector<float> values_of(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat32).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

// The Linear layer `prefix`.weight / `prefix`.bias of `module`, as a policy layer.
PolicyLayer linear_layer(const torch::nn::Module& module, const std::string& prefix, LayerActivation activation) {
  const auto parameters = module.named_parameters(true);
  const torch::Tensor* weight = parameters.find(prefix + ".weight");
  const torch::Tensor* bias = parameters.find(prefix + ".bias");
  if (!weight || !bias) throw std::logic_error("export: the actor has no layer " + prefix);
  PolicyLayer layer;
  layer.outputs = static_cast<int>(weight->size(0));
  layer.inputs = static_cast<int>(weight->size(1));
  layer.activation = activation;
  layer.weight = values_of(*weight);
  layer.bias = values_of(*bias);
  return layer;
}

// The layers of an Mlp registered as `prefix`linear0, linear1, ...: `hidden` activations, none after the last.
void add_mlp(PolicyFile& p, const torch::nn::Module& module, const std::string& prefix, std::size_t count,
             LayerActivation hidden, LayerActivation last) {
  for (std::size_t i = 0; i < count; ++i)
    p.layers.push_back(linear_layer(module, prefix + "linear" + std::to_string(i), i + 1 < count ? hidden : last));
}

// The families whose deterministic actor is a plain network of the observation.
bool exportable_family(const std::string& family) {
  return family == "td3" || family == "sac" || family == "ppo" || family == "ppo_nstep";
}

}  // namespace

std::string exportable_algorithms() {
  std::string names;
  for (const auto& type : algorithm_types())
    if (exportable_family(type.family)) names += (names.empty() ? "" : ", ") + type.name;
  return names;
}

PolicyFile export_policy(const std::string& run_folder) {
  const TrainConfig config = make_train_config(read_run_settings(run_folder));
  const std::string checkpoint = run_folder + "/checkpoint";
  if (!std::filesystem::exists(checkpoint))
    throw std::invalid_argument(checkpoint + ": not found (the run has not evaluated yet, or its checkpoint was removed)");
  // The layout the agent saw: the task's, through the run's variant.
  const auto env = make_in_process_environment(config, "eval");
  const AgentShape shape = agent_shape(*env);
  const ActionScale scale(shape.action_low, shape.action_high);

  PolicyFile p;
  p.task = config.task;
  p.algorithm = config.algo;
  const auto* in_process = dynamic_cast<const Environment*>(env.get());
  p.variant = in_process ? in_process->variant() : config.variant;  // canonical, e.g. "rv+flk:p=0.2"
  p.observation_layout = env->observation_layout();
  p.action_low = shape.action_low;
  p.action_high = shape.action_high;
  // The checkpoint's modules are loaded into networks built as the agents build them, so a
  // checkpoint of other sizes fails by name in load_module.
  const std::string& family = algorithm_type(config.algo).family;
  if (!exportable_family(family)) {
    throw std::invalid_argument(run_folder + ": algorithm " + config.algo +
                                " cannot be exported (its actor reads the episode's history); allowed: " +
                                exportable_algorithms());
  } else if (family == "td3") {
    MlpActor actor(shape.obs_dim, shape.act_dim, config.td3.loop.hidden, scale);
    load_module(actor, checkpoint + "/actor.pt");
    add_mlp(p, actor, "net.", config.td3.loop.hidden.size() + 1, LayerActivation::kRelu, LayerActivation::kNone);
    p.output = PolicyOutput::kTanh;
  } else if (family == "sac") {
    SquashedGaussianActor actor(shape.obs_dim, shape.act_dim, config.sac.loop.hidden, scale);
    load_module(*actor, checkpoint + "/actor.pt");
    // The trunk's layers all end in ReLU (its last one too); the mean head is linear.
    add_mlp(p, *actor, "trunk.", config.sac.loop.hidden.size(), LayerActivation::kRelu, LayerActivation::kRelu);
    p.layers.push_back(linear_layer(*actor, "mean", LayerActivation::kNone));
    p.output = PolicyOutput::kTanh;
  } else if (family == "ppo" || family == "ppo_nstep") {
    Mlp mean(shape.obs_dim, config.ppo.hidden, shape.act_dim, Activation::kTanh);
    load_module(*mean, checkpoint + "/pi_mean.pt");
    add_mlp(p, *mean, "", config.ppo.hidden.size() + 1, LayerActivation::kTanh, LayerActivation::kNone);
    p.output = config.ppo.pi_output == "tanh" ? PolicyOutput::kTanh : PolicyOutput::kLinear;
  }
  return p;
}

}  // namespace training
}  // namespace pomdp_rl
