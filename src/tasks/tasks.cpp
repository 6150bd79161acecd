#include "pomdp_rl/tasks/tasks.h"

#include <stdexcept>

#ifndef POMDP_RL_MODEL_DIR
#error "POMDP_RL_MODEL_DIR must name the folder of the package's MJCF models"
#endif

namespace pomdp_rl {
namespace core {
namespace {

std::string allowed_names() {
  std::string text;
  for (const auto& name : task_names()) text += (text.empty() ? "" : ", ") + name;
  return text;
}

}  // namespace

const std::vector<std::string>& task_names() {
  static const std::vector<std::string> names = {"ant", "half_cheetah", "hopper", "walker2d",
                                                 "inverted_pendulum"};
  return names;
}

std::string default_model_path(const std::string& task_name) {
  return std::string(POMDP_RL_MODEL_DIR) + "/" + task_name + ".xml";
}

std::unique_ptr<MujocoTask> make_task(const TaskConfig& config) {
  const std::string path =
      config.model_path.empty() ? default_model_path(config.name) : config.model_path;
  if (config.name == "ant") return std::make_unique<AntTask>(path);
  if (config.name == "half_cheetah") return std::make_unique<HalfCheetahTask>(path);
  if (config.name == "hopper") return std::make_unique<HopperTask>(path);
  if (config.name == "walker2d") return std::make_unique<Walker2dTask>(path);
  if (config.name == "inverted_pendulum") return std::make_unique<InvertedPendulumTask>(path);
  throw std::invalid_argument("task: unknown task '" + config.name +
                              "' (allowed: " + allowed_names() + ")");
}

}  // namespace core
}  // namespace pomdp_rl
