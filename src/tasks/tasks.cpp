#include "pomdp_rl/tasks/tasks.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/tasks/file_task.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

#if !defined(POMDP_RL_MODEL_DIR) || !defined(POMDP_RL_TASK_DIR)
#error "POMDP_RL_MODEL_DIR and POMDP_RL_TASK_DIR must name the source tree's models/ and config/tasks/"
#endif

namespace pomdp_rl {
namespace tasks {
namespace {

// The folder of `name` beside an installed library (<prefix>/share/pomdp_rl/NAME, catkin's install
// layout, wherever the prefix was copied to), else `source` (a build tree, the devel space).
std::string package_folder(const std::string& name, const std::string& source) {
  Dl_info info{};
  if (dladdr(reinterpret_cast<const void*>(&package_folder), &info) != 0 && info.dli_fname != nullptr) {
    namespace fs = std::filesystem;
    std::error_code error;
    const fs::path library = fs::canonical(info.dli_fname, error);
    if (!error) {
      const fs::path installed = library.parent_path().parent_path() / "share" / "pomdp_rl" / name;
      if (fs::is_directory(installed, error)) return installed.string();
    }
  }
  return source;
}

// The registered tasks' files (config/tasks/<name>.yaml), in the registry's order: the paper's
// tasks, then the others. A task of Gymnasium's v4 family is its file; C++ only for what a file
// cannot say (a TaskType whose make builds a MujocoTask subclass).
const char* const kRegisteredTasks[] = {"ant", "half_cheetah", "hopper", "walker2d", "humanoid", "inverted_pendulum"};

}  // namespace

const std::string& task_folder() {
  static const std::string folder = package_folder("config/tasks", POMDP_RL_TASK_DIR);
  return folder;
}

std::string registered_task_file(const std::string& task_name) { return task_folder() + "/" + task_name + ".yaml"; }

const std::vector<TaskType>& task_types() {
  static const std::vector<TaskType> registry = [] {
    std::vector<TaskType> types;
    for (const char* name : kRegisteredTasks) {
      const TaskFile file = read_task_file(registered_task_file(name));
      types.push_back({file.name, file.title, file.description,
                       [file](const std::string& model_path) { return make_file_task(file, model_path); }});
    }
    return types;
  }();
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
  static const std::string folder = package_folder("models", POMDP_RL_MODEL_DIR);
  return folder;
}

std::string default_model_path(const std::string& task_name) {
  return read_task_file(registered_task_file(task_type(task_name).name)).model;
}

std::unique_ptr<MujocoTask> make_task(const TaskConfig& config) {
  if (is_task_file(config.name)) return make_file_task(config.name, config.model_path);
  const TaskType& type = task_type(config.name);
  return type.make(config.model_path.empty() ? default_model_path(config.name) : config.model_path);
}

}  // namespace tasks
}  // namespace pomdp_rl
