// A URDF robot as a MuJoCo model: MuJoCo's own URDF import, then what a URDF cannot say, from
// the task file (urdf block): the root joint, a floor, the actuators and the physics step.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <string>

#include "pomdp_rl/tasks/mujoco_task.h"
#include "pomdp_rl/tasks/task_file.h"

namespace pomdp_rl {
namespace tasks {

// Loads `path` (a URDF file) with `additions`. Links keep their bodies (MuJoCo's URDF import
// would fuse the links fixed to the world, the root among them, into the world body); visual
// geometry is left out. Throws std::invalid_argument "FIELD: ..." for a file that MuJoCo cannot
// load (a joint type it cannot take among them), or an actuator's joint that the URDF lacks.
ModelPtr load_urdf_model(const std::string& path, const UrdfAdditions& additions, const std::string& field = "model");

// The MJCF text that load_urdf_model compiles (for `urdf --mjcf` and the tests).
std::string urdf_as_mjcf(const std::string& path, const UrdfAdditions& additions, const std::string& field = "model");

}  // namespace tasks
}  // namespace pomdp_rl
