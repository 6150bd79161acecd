#include "pomdp_rl/training/policy_export.h"
#include "pomdp_rl/base/text.h"

#include <filesystem>
#include <stdexcept>

#include "pomdp_rl/training/trained_run.h"
#include "pomdp_rl/training/trainer.h"

namespace pomdp_rl {
namespace training {
namespace {

LayerActivation policy_activation(const std::optional<Activation>& activation) {
  if (!activation) return LayerActivation::kNone;
  return *activation == Activation::kRelu ? LayerActivation::kRelu : LayerActivation::kTanh;
}

}  // namespace

std::string exportable_algorithms() {
  std::vector<std::string> names;
  for (const auto& type : algorithm_types())
    if (type.export_actor) names.push_back(type.name);
  return joined(names);
}

PolicyFile export_policy(const std::string& run_folder) {
  // The folder checked as a resume checks it: the policy written is this run's checkpoint, trained
  // with the settings its config.yaml gives.
  const TrainedRun run = verify_trained_run(run_folder);
  const TrainConfig& config = run.config;
  const std::string& checkpoint = run.checkpoint.dir;
  // The layout the agent was given: the task's, through the run's variant; its networks read
  // that through the run's observer.
  const auto env = make_in_process_environment(config, "eval");
  const AgentShape shape = agent_shape(*agent_environment(config, "eval"));

  PolicyFile p;
  p.task = config.task;
  p.algorithm = config.algo;
  const auto* in_process = dynamic_cast<const Environment*>(env.get());
  p.variant = in_process ? in_process->variant() : config.variant;  // canonical, e.g. "rv+flk:p=0.2"
  p.observer = config.observer;  // canonical, e.g. "stack:k=4"
  p.observation_layout = env->observation_layout();
  p.action_low = shape.action_low;
  p.action_high = shape.action_high;
  const AlgorithmType& algorithm = algorithm_type(config.algo);
  if (!algorithm.export_actor)
    throw std::invalid_argument(run_folder + ": algorithm " + config.algo +
                                " cannot be exported (its actor reads the episode's history); allowed: " +
                                exportable_algorithms());
  const ExportedActor actor = algorithm.export_actor(config, shape, checkpoint);
  for (const auto& layer : actor.layers) {
    PolicyLayer& exported = p.layers.emplace_back();
    exported.inputs = layer.inputs;
    exported.outputs = layer.outputs;
    exported.activation = policy_activation(layer.activation);
    exported.weight = layer.weight;
    exported.bias = layer.bias;
  }
  p.output = actor.tanh_output ? PolicyOutput::kTanh : PolicyOutput::kLinear;
  return p;
}

}  // namespace training
}  // namespace pomdp_rl
