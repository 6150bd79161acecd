// Task files: a locomotion or control task of Gymnasium's v4 family said as YAML over an MJCF
// model (docs/tasks.md lists every field). read_task_file checks everything the file says alone
// (keys, types, numbers, choices); FileTask (file_task.h) checks the names it gives against the
// model. Both throw std::invalid_argument "task: FILE: FIELD: ..." naming the allowed values.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <optional>
#include <string>
#include <vector>

#include "pomdp_rl/tasks/mujoco_task.h"

namespace pomdp_rl {
namespace tasks {

// Whether a task option names a file (it ends in .yaml or .yml) rather than a registered task.
bool is_task_file(const std::string& task);

// One value, or every value of a range, of the simulation state, as a file names it.
struct StateSelector {
  enum class Source {
    kQpos,          // qpos entries: `what` is a joint or entry name, or an index
    kQvel,          // qvel entries, likewise
    kState,         // the state vector (qpos then qvel) from `from` to `to` (-1: the end)
    kBody,          // a body's position (mjData xpos) along `axis`
    kCenterOfMass,  // the mass-weighted mean of the bodies' centres of mass along `axis`
  };
  Source source = Source::kQpos;
  std::string field;           // where the file says it, e.g. "healthy[0]"
  std::vector<std::string> what;  // names or indices (qpos, qvel); the body's name (body)
  bool every = false;          // qpos/qvel: every entry
  int from = 0;                // qpos/qvel/state: the first entry of a range
  int to = -1;                 // its end (exclusive); -1: the last entry
  bool is_range = false;       // qpos/qvel given as {from, to}
  int axis = 0;                // body, center_of_mass: 0 x, 1 y, 2 z
};

struct RewardTermFile {
  enum class Kind { kForwardVelocity, kHealthy, kControlCost, kContactCost };
  std::string name;          // the term's name in the logs, e.g. "forward"
  Kind kind = Kind::kForwardVelocity;
  double weight = 0.0;       // the term is weight * velocity, weight (when healthy), -weight * cost
  double clip_low = 0.0;     // contact cost: each cfrc_ext value clipped to [clip_low, clip_high]
  double clip_high = 0.0;
};

struct HealthyRange {
  StateSelector quantity;
  std::optional<double> above;  // the value must be > above (>= when closed)
  std::optional<double> below;  // the value must be < below (<= when closed)
  bool closed = false;
};

struct ResetNoise {
  enum class Kind { kNone, kUniform, kNormal };
  Kind kind = Kind::kNone;
  double scale = 0.0;  // uniform: U(-scale, scale); normal: scale * N(0, 1)
};

// What a URDF cannot say of a simulated robot, which a task file adds to it.
struct UrdfActuator {
  std::string joint;        // a joint of the URDF
  double gear = 1.0;        // torque (or force) per unit of control
  double ctrl_low = -1.0;   // the control range, low < high
  double ctrl_high = 1.0;
};
struct UrdfAdditions {
  enum class Root { kFixed, kPlanar, kFree };
  Root root = Root::kFixed;  // planar: slides rootx, rootz and hinge rooty (x-z plane); free: joint root
  std::vector<double> position = {0.0, 0.0, 0.0};  // the root link's place at qpos0
  bool floor = true;         // a ground plane at z = 0
  double timestep = 0.002;   // seconds per physics step
  std::vector<UrdfActuator> actuators;  // a motor each, in this order (the action's)
};

struct TaskFile {
  std::string path;         // the file as given
  std::string name;         // the task's name: run folders, reports and messages use it
  std::string title;        // its name in tables (defaults to name)
  std::string description;  // one line
  std::string model;        // the MJCF or URDF (.urdf) file, resolved relative to the task file
  UrdfAdditions urdf;       // for a URDF model
  int frame_skip = 1;
  int max_episode_steps = 1000;
  StateSelector observed_qpos;  // Source kQpos
  StateSelector observed_qvel;  // Source kQvel
  double velocity_clip = 0.0;
  std::vector<DataBlock> observed_data;
  std::optional<StateSelector> forward;  // the position whose change per step is the velocity
  std::vector<RewardTermFile> reward;
  std::vector<HealthyRange> healthy;
  bool terminate_when_unhealthy = true;
  ResetNoise qpos_noise;
  ResetNoise qvel_noise;
};

// Reads and checks a task file; throws std::invalid_argument "task: PATH: FIELD: ..." for a
// file that cannot be read or parsed, an unknown key, a value of the wrong type, a non-finite
// or out-of-range number, or a choice outside its allowed values.
TaskFile read_task_file(const std::string& path);

// Whether a model file is a URDF (it ends in .urdf), read with the task file's urdf additions.
bool is_urdf(const std::string& model);

// The names a data block has in a task file (cinert, cvel, qfrc_actuator, cfrc_ext).
const std::vector<std::string>& data_block_names();

}  // namespace tasks
}  // namespace pomdp_rl
