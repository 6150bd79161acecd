// The five MuJoCo tasks with exactly the Gymnasium v4 semantics (see docs/tasks.md), and their
// registry, the one place where task names live.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/tasks/mujoco_task.h"

namespace pomdp_rl {
namespace core {

struct TaskConfig {
  std::string name;        // one of task_names()
  std::string model_path;  // an MJCF file of the same robot; empty: the package's model
};

struct TaskType {
  std::string name;
  std::string title;        // its name in the paper's tables: Ant, HalfCheetah, ...
  std::string description;  // one line, for --describe
  std::function<std::unique_ptr<MujocoTask>(const std::string& model_path)> make;
};

// Every task, in the paper's order, then the smoke task.
const std::vector<TaskType>& task_types();
// The registered task; an unknown name throws std::invalid_argument naming the field "task"
// and listing every registered name.
const TaskType& task_type(const std::string& name);
// The registry's names, in its order.
const std::vector<std::string>& task_names();

// The package's own MJCF file for a task name.
std::string default_model_path(const std::string& task_name);

// Builds a task; throws std::invalid_argument naming the field ("task" or "model_path").
std::unique_ptr<MujocoTask> make_task(const TaskConfig& config);

// Ant-v4 without contact forces: 27 observations (qpos[2:15], qvel), reward
// x-velocity of the torso + 1 - 0.5 |a|^2, terminated when torso z leaves [0.2, 1.0].
class AntTask : public MujocoTask {
 public:
  explicit AntTask(const std::string& model_path);

 private:
  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override;
  double forward_position() const override;
  void score(double x_velocity, const std::vector<double>& action,
             StepResult& result) const override;
  int torso_ = 0;  // body id
};

// HalfCheetah-v4: 17 observations (qpos[1:9], qvel), reward x-velocity - 0.1 |a|^2, never terminates.
class HalfCheetahTask : public MujocoTask {
 public:
  explicit HalfCheetahTask(const std::string& model_path);

 private:
  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override;
  void score(double x_velocity, const std::vector<double>& action,
             StepResult& result) const override;
};

// The planar walkers of v4 (Hopper, Walker2d): reward x-velocity + 1 - 1e-3 |a|^2, reset noise
// U(-5e-3, 5e-3) on qpos and qvel; they differ in their healthy ranges only.
class PlanarWalkerTask : public MujocoTask {
 protected:
  using MujocoTask::MujocoTask;
  virtual bool is_healthy() const = 0;

 private:
  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override;
  void score(double x_velocity, const std::vector<double>& action,
             StepResult& result) const override;
};

// Hopper-v4: 11 observations (qpos[1:6], clip(qvel, -10, 10)).
class HopperTask : public PlanarWalkerTask {
 public:
  explicit HopperTask(const std::string& model_path);

 private:
  bool is_healthy() const override;
};

// Walker2d-v4: 17 observations (qpos[1:9], clip(qvel, -10, 10)).
class Walker2dTask : public PlanarWalkerTask {
 public:
  explicit Walker2dTask(const std::string& model_path);

 private:
  bool is_healthy() const override;
};

// InvertedPendulum-v4 (a smoke task, not in the paper): 4 observations (qpos, qvel), reward 1
// per step, terminated when |pole angle| > 0.2.
class InvertedPendulumTask : public MujocoTask {
 public:
  explicit InvertedPendulumTask(const std::string& model_path);

 private:
  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override;
  void score(double x_velocity, const std::vector<double>& action,
             StepResult& result) const override;
};

}  // namespace core
}  // namespace pomdp_rl
