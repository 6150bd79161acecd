// The registry of the MuJoCo tasks, the one place where task names live. Each task (Gymnasium v4
// semantics exactly, see docs/tasks.md) is a task file in config/tasks, read by FileTask.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/tasks/mujoco_task.h"

namespace pomdp_rl {
namespace tasks {

struct TaskConfig {
  std::string name;        // one of task_names(), or a task file (is_task_file)
  std::string model_path;  // an MJCF file of the same robot; empty: the package's model
};

struct TaskType {
  std::string name;
  std::string title;        // its name in the paper's tables: Ant, HalfCheetah, ...
  std::string description;  // one line, for --describe
  std::function<std::unique_ptr<MujocoTask>(const std::string& model_path)> make;
};

// Every task: the paper's, in its order, then the others (Humanoid, the smoke task).
const std::vector<TaskType>& task_types();
// The registered task; an unknown name throws std::invalid_argument naming the field "task"
// and listing every registered name.
const TaskType& task_type(const std::string& name);
// The registry's names, in its order.
const std::vector<std::string>& task_names();

// The folders of the package's MJCF models and task files: <prefix>/share/pomdp_rl/models and
// .../config/tasks beside an installed library, else the source tree's (a build tree, the devel space).
const std::string& model_folder();
const std::string& task_folder();
// A registered task's file (in task_folder()) and the MJCF file it names (in model_folder()).
std::string registered_task_file(const std::string& task_name);
std::string default_model_path(const std::string& task_name);

// Builds a task, a registered one or a task file's; throws std::invalid_argument naming the
// field ("task" or "model_path").
std::unique_ptr<MujocoTask> make_task(const TaskConfig& config);

}  // namespace tasks
}  // namespace pomdp_rl
