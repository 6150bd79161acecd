#include "pomdp_rl/tasks/tasks.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/tasks/file_task.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

#ifndef POMDP_RL_MODEL_DIR
#error "POMDP_RL_MODEL_DIR must name the folder of the package's MJCF models in the source tree"
#endif

namespace pomdp_rl {
namespace tasks {
// Each task's factory, defined in the task's source file (src/tasks/<name>_task.cpp).
std::unique_ptr<MujocoTask> make_ant_task(const std::string& model_path);
std::unique_ptr<MujocoTask> make_half_cheetah_task(const std::string& model_path);
std::unique_ptr<MujocoTask> make_hopper_task(const std::string& model_path);
std::unique_ptr<MujocoTask> make_walker2d_task(const std::string& model_path);
std::unique_ptr<MujocoTask> make_humanoid_task(const std::string& model_path);
std::unique_ptr<MujocoTask> make_inverted_pendulum_task(const std::string& model_path);

const std::vector<TaskType>& task_types() {
  static const std::vector<TaskType> registry = {
      {"ant", "Ant", "Ant-v4 without contact forces: a quadruped with a floating torso", make_ant_task},
      {"half_cheetah", "HalfCheetah", "HalfCheetah-v4: a planar runner that never falls", make_half_cheetah_task},
      {"hopper", "Hopper", "Hopper-v4: a planar one-legged hopper", make_hopper_task},
      {"walker2d", "Walker2d", "Walker2d-v4: a planar biped", make_walker2d_task},
      {"humanoid", "Humanoid", "Humanoid-v4: a 3D biped with arms (not in the paper)", make_humanoid_task},
      {"inverted_pendulum", "InvertedPendulum", "InvertedPendulum-v4: a cart-pole (a smoke task, not in the paper)",
       make_inverted_pendulum_task},
  };
  return registry;
}

const std::vector<std::string>& task_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> list;
    for (const auto& type : task_types()) list.push_back(type.name);
    return list;
  }();
  return names;
}

const TaskType& task_type(const std::string& name) {
  for (const auto& type : task_types())
    if (type.name == name) return type;
  throw std::invalid_argument("task: unknown task '" + name + "' (allowed: " + joined(task_names()) + ")");
}

const std::string& model_folder() {
  // An installed library lives in <prefix>/lib and the models in <prefix>/share/pomdp_rl/models
  // (catkin's install layout), wherever the prefix was copied to; a library of a build tree has no
  // share folder beside it and reads the source tree's models, as the devel space does.
  static const std::string folder = [] {
    Dl_info info{};
    if (dladdr(reinterpret_cast<const void*>(&model_folder), &info) != 0 && info.dli_fname != nullptr) {
      namespace fs = std::filesystem;
      std::error_code error;
      const fs::path library = fs::canonical(info.dli_fname, error);
      if (!error) {
        const fs::path installed = library.parent_path().parent_path() / "share" / "pomdp_rl" / "models";
        if (fs::is_directory(installed, error)) return installed.string();
      }
    }
    return std::string(POMDP_RL_MODEL_DIR);
  }();
  return folder;
}

std::string default_model_path(const std::string& task_name) { return model_folder() + "/" + task_name + ".xml"; }

std::unique_ptr<MujocoTask> make_task(const TaskConfig& config) {
  if (is_task_file(config.name)) return make_file_task(config.name, config.model_path);
  const TaskType& type = task_type(config.name);
  return type.make(config.model_path.empty() ? default_model_path(config.name) : config.model_path);
}

}  // namespace tasks
}  // namespace pomdp_rl
