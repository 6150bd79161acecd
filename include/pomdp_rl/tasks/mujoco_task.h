// MujocoTask: the shared machinery of the MuJoCo tasks (model loading and validation, action
// checks, frame skipping, instability detection, truncation). Each robot derives from it and
// implements only its reset noise, observation and reward/termination, as in Gymnasium v4.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/base/state_io.h"
#include "pomdp_rl/tasks/task.h"

namespace pomdp_rl {
namespace tasks {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using DataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Loads an MJCF file; throws std::invalid_argument naming `field` and the loader's message.
ModelPtr load_model(const std::string& path, const std::string& field = "model_path");
// Loads MJCF (or URDF) text as the file `name` (its kind: .xml or .urdf); `path` names it in
// messages. Throws as load_model does.
ModelPtr load_model_text(const std::string& text, const std::string& name, const std::string& path,
                         const std::string& field);

// What a model must have to be the named robot (a user's own MJCF must match it too).
struct RobotSignature {
  std::string robot;
  int nq = 0;
  int nv = 0;
  int nu = 0;
  std::vector<int> joint_types;         // mjtJoint of every joint, in order
  std::vector<std::string> bodies;      // bodies that tell this robot from others of its size
};

// Quantities of mjData beyond qpos and qvel that an observation may append, per body (cinert: 10,
// cvel: 6, cfrc_ext: 6 values, the world body included) or per degree of freedom (qfrc_actuator).
enum class DataBlock { kComInertia, kComVelocity, kActuatorForce, kExternalForce };

// The per-robot figures the shared machinery needs.
struct TaskDefinition {
  std::string name;                       // "hopper", ...
  int frame_skip = 1;
  RobotSignature signature;
  std::vector<std::string> reward_terms;  // names, in the order score() fills them
  int max_episode_steps = 1000;           // truncation limit
  // The observation is the qpos entries observed_qpos, then the qvel entries observed_qvel (v4:
  // qpos[k:] and every qvel), the velocities clipped to [-velocity_clip, velocity_clip]
  // (0: no clipping).
  std::vector<int> observed_qpos;
  std::vector<int> observed_qvel;
  double velocity_clip = 0.0;
  // Blocks appended after the velocities, in this order, as v4 reads them right after the
  // frame_skip mj_step calls and mj_rnePostConstraint (which computes cfrc_ext). Humanoid has all four.
  std::vector<DataBlock> observed_data;
  // Whether score() reads cfrc_ext (a contact cost) when no block is observed.
  bool reads_contact_forces = false;
};

// The name of entry `index` of qpos (velocity false) or qvel (velocity true), as observation
// layouts give it: "<joint>.pos" / "<joint>.vel" for a hinge or slide, "<joint>.x" ... "<joint>.qz"
// and "<joint>.vx" ... "<joint>.wz" for a free joint's coordinates.
std::string state_entry_name(const mjModel* m, int index, bool velocity);

// The integers from, from + 1, ..., to - 1.
std::vector<int> index_range(int from, int to);

class MujocoTask : public Task {
 public:
  const TaskSpec& spec() const override { return spec_; }
  const std::vector<double>& reset(RandomStream& rng) override;
  const StepResult& step(const std::vector<double>& action) override;
  int episode_step() const override { return episode_step_; }

  // Sets the physical state (nq and nv values) and recomputes derived quantities, as
  // Gymnasium's set_state does; the episode step count is kept. For constructed-state tests.
  void set_state(const std::vector<double>& qpos, const std::vector<double>& qvel);
  // The current observation (obs_dim), as the next step or reset would report it.
  const std::vector<double>& observation();
  // The observation (obs_dim) of the state (qpos, qvel) (nq and nv values), computed as for the
  // current state but without touching the simulation: for joint states of another simulator.
  // Observed mjData blocks are computed on a scratch copy at rest control (zero actuator force),
  // as joint states carry no control.
  void observation_of(const double* qpos, const double* qvel, std::vector<double>& out) const;

  // The simulation state that the next step builds on (qpos, qvel, act, ctrl, time, the
  // solver's warm start, and the body positions as the last step left them) and the episode's
  // step count: a task loaded with it steps on exactly, bit for bit, as this one would.
  void save_state(StateWriter& out) const;
  void load_state(StateReader& in);  // throws std::invalid_argument for another model

  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }

 protected:
  // Loads `model_path` and checks it against definition.signature; throws
  // std::invalid_argument naming "model_path" when it does not load or is another robot.
  MujocoTask(const TaskDefinition& definition, const std::string& model_path);
  // The same with the model loaded already (a URDF's); `model_path` names it in messages.
  MujocoTask(const TaskDefinition& definition, ModelPtr model, const std::string& model_path);

  // Reset noise: adds the episode's noise to qpos (nq, holding qpos0) and qvel (nv, zeros).
  virtual void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const = 0;
  // The forward position whose change over a step is the x-velocity (v4: qpos[0]).
  virtual double forward_position() const { return data_->qpos[0]; }
  // Fills reward_terms (the reward is their sum) and terminated for a step with this
  // x-velocity and the action as sent (not clamped: v4 charges the control cost on it);
  // data_ holds the (finite) state after the step.
  virtual void score(double x_velocity, const std::vector<double>& action,
                     StepResult& result) const = 0;

  // The sum of squares of `action`, the usual control cost.
  static double squared_norm(const std::vector<double>& action);
  // Adds U(-scale, scale) to each of the n values.
  static void add_uniform_noise(RandomStream& rng, double scale, int n, double* values);
  // Adds scale * N(0, 1) to each of the n values.
  static void add_normal_noise(RandomStream& rng, double scale, int n, double* values);

  ModelPtr model_;
  DataPtr data_;

 private:
  ObservationLayout make_layout() const;
  void write_observation(std::vector<double>& out) const;
  // Writes the qpos and qvel part of an observation from `o` on, then the observed blocks of `d`.
  void write_joint_part(const double* qpos, const double* qvel, double* o) const;
  void write_data_blocks(const mjData* d, double* o) const;
  bool state_is_finite() const;
  int warning_count() const;

  TaskSpec spec_;
  std::vector<int> observed_qpos_;
  std::vector<int> observed_qvel_;
  double velocity_clip_;
  std::vector<DataBlock> observed_data_;
  bool computes_contact_forces_;  // mj_rnePostConstraint after each step
  mutable DataPtr scratch_;  // for observation_of when blocks are observed; made on first use
  StepResult result_;
  std::vector<double> ctrl_;     // (act_dim) the clipped action
  std::vector<double> qpos_init_;  // (nq) scratch for reset
  std::vector<double> qvel_init_;  // (nv) scratch for reset
  int episode_step_ = 0;
};

}  // namespace tasks
}  // namespace pomdp_rl
