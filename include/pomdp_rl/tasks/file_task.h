// FileTask: a MujocoTask whose definition is a task file (task_file.h): the observation, the
// reward terms, the healthy ranges and the reset noise come from the file, the machinery
// (frame skipping, instability, truncation, saved state) from MujocoTask.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <memory>
#include <string>

#include "pomdp_rl/tasks/mujoco_task.h"
#include "pomdp_rl/tasks/task_file.h"

namespace pomdp_rl {
namespace tasks {

// The task a file says, over its own model or over `model_path` (another MJCF file of the same
// robot: the file's joints and the bodies it names). Throws std::invalid_argument
// "task: FILE: FIELD: ..." for a file that read_task_file refuses, or that names a joint, entry or
// body the model lacks, an index out of range, or a model that does not load.
std::unique_ptr<MujocoTask> make_file_task(const std::string& path, const std::string& model_path = "");
std::unique_ptr<MujocoTask> make_file_task(const TaskFile& file, const std::string& model_path = "");

}  // namespace tasks
}  // namespace pomdp_rl
