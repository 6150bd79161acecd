#include "pomdp_rl/tasks/mujoco_task.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace pomdp_rl {
namespace tasks {
namespace {

const char* joint_type_name(int type) {
  switch (type) {
    case mjJNT_FREE: return "free";
    case mjJNT_BALL: return "ball";
    case mjJNT_SLIDE: return "slide";
    case mjJNT_HINGE: return "hinge";
    default: return "unknown";
  }
}

std::string joint_types_text(const std::vector<int>& types) {
  std::string text;
  for (int t : types) text += (text.empty() ? "" : ",") + std::string(joint_type_name(t));
  return "[" + text + "]";
}

// The joint that owns coordinate `index` of qpos (use_qvel false) or qvel (use_qvel true).
int owning_joint(const mjModel* m, int index, bool use_qvel) {
  const int* address = use_qvel ? m->jnt_dofadr : m->jnt_qposadr;
  int owner = 0;
  for (int j = 0; j < m->njnt; ++j)
    if (address[j] <= index) owner = j;
  return owner;
}

std::string entry_name(const mjModel* m, int index, bool use_qvel) {
  static const char* free_pos[] = {"x", "y", "z", "qw", "qx", "qy", "qz"};
  static const char* free_vel[] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  static const char* ball_pos[] = {"qw", "qx", "qy", "qz"};
  static const char* ball_vel[] = {"wx", "wy", "wz"};
  const int j = owning_joint(m, index, use_qvel);
  const int offset = index - (use_qvel ? m->jnt_dofadr[j] : m->jnt_qposadr[j]);
  const char* joint = mj_id2name(m, mjOBJ_JOINT, j);
  std::string name = joint ? joint : "joint" + std::to_string(j);
  switch (m->jnt_type[j]) {
    case mjJNT_FREE: return name + "." + (use_qvel ? free_vel : free_pos)[offset];
    case mjJNT_BALL: return name + "." + (use_qvel ? ball_vel : ball_pos)[offset];
    default: return name + (use_qvel ? ".vel" : ".pos");
  }
}

}  // namespace

std::string state_entry_name(const mjModel* m, int index, bool velocity) { return entry_name(m, index, velocity); }

namespace {

// The name of degree of freedom `index`: the joint's for a hinge or slide, "root.vx" ... for the
// coordinates of a free or ball joint.
std::string dof_name(const mjModel* m, int index) {
  std::string name = entry_name(m, index, true);
  const std::string suffix = ".vel";
  if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
    name.resize(name.size() - suffix.size());
  return name;
}

std::string body_name(const mjModel* m, int body) {
  const char* name = mj_id2name(m, mjOBJ_BODY, body);
  return name ? name : "body" + std::to_string(body);
}

// The entries of one block: cinert's 10 values per body are MuJoCo's (inertia about the centre of
// mass, mass times its offset, mass); the spatial vectors put rotation before translation.
void add_block_entries(const mjModel* m, DataBlock block, ObservationLayout& layout) {
  static const char* motion[] = {"wx", "wy", "wz", "vx", "vy", "vz"};
  static const char* force[] = {"tx", "ty", "tz", "fx", "fy", "fz"};
  switch (block) {
    case DataBlock::kComInertia:
      for (int b = 0; b < m->nbody; ++b)
        for (int k = 0; k < 10; ++k)
          layout.push_back({body_name(m, b) + ".cinert" + std::to_string(k), EntryKind::kOther});
      break;
    case DataBlock::kComVelocity:
      for (int b = 0; b < m->nbody; ++b)
        for (const char* c : motion) layout.push_back({body_name(m, b) + ".cvel." + c, EntryKind::kVelocity});
      break;
    case DataBlock::kActuatorForce:
      for (int i = 0; i < m->nv; ++i) layout.push_back({dof_name(m, i) + ".actuator_force", EntryKind::kOther});
      break;
    case DataBlock::kExternalForce:
      for (int b = 0; b < m->nbody; ++b)
        for (const char* c : force) layout.push_back({body_name(m, b) + ".cfrc_ext." + c, EntryKind::kOther});
      break;
  }
}

// Where a block's values are in mjData, and how many.
std::pair<const mjtNum*, int> block_values(const mjModel* m, const mjData* d, DataBlock block) {
  switch (block) {
    case DataBlock::kComInertia: return {d->cinert, 10 * m->nbody};
    case DataBlock::kComVelocity: return {d->cvel, 6 * m->nbody};
    case DataBlock::kActuatorForce: return {d->qfrc_actuator, m->nv};
    case DataBlock::kExternalForce: return {d->cfrc_ext, 6 * m->nbody};
  }
  return {nullptr, 0};
}

void check_signature(const mjModel* m, const RobotSignature& sig, const std::string& path) {
  std::vector<int> types(m->jnt_type, m->jnt_type + m->njnt);
  std::ostringstream problem;
  if (m->nq != sig.nq) problem << "nq is " << m->nq << ", expected " << sig.nq;
  else if (m->nv != sig.nv) problem << "nv is " << m->nv << ", expected " << sig.nv;
  else if (m->nu != sig.nu) problem << "nu is " << m->nu << ", expected " << sig.nu;
  else if (types != sig.joint_types)
    problem << "joints are " << joint_types_text(types) << ", expected "
            << joint_types_text(sig.joint_types);
  else
    for (const auto& body : sig.bodies)
      if (mj_name2id(m, mjOBJ_BODY, body.c_str()) < 0) {
        problem << "it has no body named '" << body << "'";
        break;
      }
  if (problem.tellp() > 0)
    throw std::invalid_argument("model_path: '" + path + "' is not a " + sig.robot + " model: " +
                                problem.str());
  for (int u = 0; u < m->nu; ++u)
    if (!m->actuator_ctrllimited[u])
      throw std::invalid_argument("model_path: '" + path + "': actuator " + std::to_string(u) +
                                  " has no ctrlrange; every actuator needs ctrllimited=\"true\"");
}

}  // namespace

namespace {

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory. A run's
// warnings belong in its log: they go to stderr, the first few of a process (a diverging
// simulation warns at every step; the task counts them itself, as an unstable step).
void warn_on_stderr(const char* message) {
  constexpr int kShown = 20;
  static std::atomic<int> warnings{0};
  const int n = ++warnings;
  if (n <= kShown) std::fprintf(stderr, "MuJoCo warning: %s\n", message);
  if (n == kShown) std::fprintf(stderr, "MuJoCo warning: further warnings of this process are not shown\n");
}

}  // namespace

std::vector<int> index_range(int from, int to) {
  std::vector<int> indices;
  for (int i = from; i < to; ++i) indices.push_back(i);
  return indices;
}

namespace {

void install_warning_handler() {
  static std::once_flag installed;
  std::call_once(installed, [] { mju_user_warning = warn_on_stderr; });
}

// MuJoCo takes non-finite options ("nan" parses as a number) and would simulate garbage.
void check_options(const mjModel* model, const std::string& path, const std::string& field) {
  const mjOption& o = model->opt;
  if (!std::isfinite(o.timestep) || o.timestep <= 0)
    throw std::invalid_argument(field + ": '" + path + "': option timestep must be a finite number > 0, got " +
                                std::to_string(o.timestep));
  const std::pair<const char*, std::vector<mjtNum>> options[] = {
      {"gravity", {o.gravity[0], o.gravity[1], o.gravity[2]}},
      {"wind", {o.wind[0], o.wind[1], o.wind[2]}},
      {"magnetic", {o.magnetic[0], o.magnetic[1], o.magnetic[2]}},
      {"density", {o.density}},
      {"viscosity", {o.viscosity}},
      {"impratio", {o.impratio}},
      {"tolerance", {o.tolerance}}};
  for (const auto& [name, values] : options)
    for (mjtNum v : values)
      if (!std::isfinite(v))
        throw std::invalid_argument(field + ": '" + path + "': option " + name + " must be finite");
}

}  // namespace

ModelPtr load_model(const std::string& path, const std::string& field) {
  install_warning_handler();
  std::error_code missing;
  if (std::filesystem::is_directory(path, missing))
    throw std::invalid_argument(field + ": cannot load MJCF file '" + path + "': it is a folder, not a file");
  if (!std::filesystem::is_regular_file(path, missing))  // MuJoCo's XML reader would print its own line too
    throw std::invalid_argument(field + ": cannot load MJCF file '" + path + "': no such file");
  char error[1024] = "";
  ModelPtr model(mj_loadXML(path.c_str(), nullptr, error, sizeof(error)));
  if (!model)
    throw std::invalid_argument(field + ": cannot load MJCF file '" + path + "': " + error);
  check_options(model.get(), path, field);
  return model;
}

ModelPtr load_model_text(const std::string& text, const std::string& name, const std::string& path,
                         const std::string& field) {
  install_warning_handler();
  const auto vfs = std::make_unique<mjVFS>();  // megabytes of file names: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(text.size())) != 0)
    throw std::runtime_error("MuJoCo could not make a virtual file for " + path);
  std::copy(text.begin(), text.end(), static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs.get(), name.c_str())]));
  char error[1024] = "";
  ModelPtr model(mj_loadXML(name.c_str(), vfs.get(), error, sizeof(error)));
  mj_deleteVFS(vfs.get());
  if (!model) throw std::invalid_argument(field + ": cannot load '" + path + "': " + error);
  check_options(model.get(), path, field);
  return model;
}

MujocoTask::MujocoTask(const TaskDefinition& definition, const std::string& model_path)
    : MujocoTask(definition, load_model(model_path), model_path) {}

MujocoTask::MujocoTask(const TaskDefinition& definition, ModelPtr model, const std::string& model_path)
    : model_(std::move(model)),
      observed_qpos_(definition.observed_qpos),
      observed_qvel_(definition.observed_qvel),
      velocity_clip_(definition.velocity_clip),
      observed_data_(definition.observed_data),
      computes_contact_forces_(!definition.observed_data.empty() || definition.reads_contact_forces) {
  check_signature(model_.get(), definition.signature, model_path);
  // At most 10,000 position and velocity entries: a model of more (thousands of free bodies) steps
  // at a few steps a second and its observation fills the networks' first layer.
  constexpr int kMaxEntries = 10000;
  if (model_->nq > kMaxEntries || model_->nv > kMaxEntries || model_->nu > kMaxEntries)
    throw std::invalid_argument("model: " + model_path + " has nq = " + std::to_string(model_->nq) + ", nv = " +
                                std::to_string(model_->nv) + ", nu = " + std::to_string(model_->nu) + "; at most " +
                                std::to_string(kMaxEntries) + " each");
  for (int i : observed_qpos_)
    if (i < 0 || i >= model_->nq) throw std::invalid_argument("observed qpos index " + std::to_string(i) + " out of range");
  for (int i : observed_qvel_)
    if (i < 0 || i >= model_->nv) throw std::invalid_argument("observed qvel index " + std::to_string(i) + " out of range");
  data_.reset(mj_makeData(model_.get()));
  if (!data_) throw std::runtime_error("MuJoCo could not allocate data for " + model_path);

  spec_.name = definition.name;
  spec_.observation_layout = make_layout();
  for (int u = 0; u < model_->nu; ++u) {
    spec_.action_low.push_back(model_->actuator_ctrlrange[2 * u]);
    spec_.action_high.push_back(model_->actuator_ctrlrange[2 * u + 1]);
  }
  spec_.reward_terms = definition.reward_terms;
  spec_.timestep = model_->opt.timestep;
  spec_.frame_skip = definition.frame_skip;
  spec_.dt = spec_.timestep * spec_.frame_skip;
  spec_.max_episode_steps = definition.max_episode_steps;

  result_.observation.assign(spec_.observation_size(), 0.0);
  result_.reward_terms.assign(spec_.reward_terms.size(), 0.0);
  ctrl_.assign(spec_.action_size(), 0.0);
  qpos_init_.assign(model_->nq, 0.0);
  qvel_init_.assign(model_->nv, 0.0);
  mj_forward(model_.get(), data_.get());
  write_observation(result_.observation);
}

ObservationLayout MujocoTask::make_layout() const {
  ObservationLayout layout;
  for (int i : observed_qpos_) layout.push_back({entry_name(model_.get(), i, false), EntryKind::kPosition});
  for (int i : observed_qvel_) layout.push_back({entry_name(model_.get(), i, true), EntryKind::kVelocity});
  for (DataBlock block : observed_data_) add_block_entries(model_.get(), block, layout);
  return layout;
}

void MujocoTask::write_joint_part(const double* qpos, const double* qvel, double* o) const {
  for (int i : observed_qpos_) *o++ = qpos[i];
  for (int i : observed_qvel_) {
    const double v = qvel[i];
    *o++ = velocity_clip_ > 0.0 ? std::clamp(v, -velocity_clip_, velocity_clip_) : v;
  }
}

void MujocoTask::write_data_blocks(const mjData* d, double* o) const {
  o += observed_qpos_.size() + observed_qvel_.size();
  for (DataBlock block : observed_data_) {
    const auto [values, n] = block_values(model_.get(), d, block);
    o = std::copy(values, values + n, o);
  }
}

void MujocoTask::write_observation(std::vector<double>& out) const {
  out.resize(spec_.observation_size());
  write_joint_part(data_->qpos, data_->qvel, out.data());
  write_data_blocks(data_.get(), out.data());
}

void MujocoTask::observation_of(const double* qpos, const double* qvel, std::vector<double>& out) const {
  out.resize(spec_.observation_size());
  write_joint_part(qpos, qvel, out.data());
  if (observed_data_.empty()) return;
  if (!scratch_) scratch_.reset(mj_makeData(model_.get()));
  std::copy(qpos, qpos + model_->nq, scratch_->qpos);
  std::copy(qvel, qvel + model_->nv, scratch_->qvel);
  mj_forward(model_.get(), scratch_.get());
  mj_rnePostConstraint(model_.get(), scratch_.get());
  write_data_blocks(scratch_.get(), out.data());
}

const std::vector<double>& MujocoTask::reset(RandomStream& rng) {
  mj_resetData(model_.get(), data_.get());
  std::copy(model_->qpos0, model_->qpos0 + model_->nq, qpos_init_.begin());
  std::fill(qvel_init_.begin(), qvel_init_.end(), 0.0);
  add_reset_noise(rng, qpos_init_.data(), qvel_init_.data());
  std::copy(qpos_init_.begin(), qpos_init_.end(), data_->qpos);
  std::copy(qvel_init_.begin(), qvel_init_.end(), data_->qvel);
  mj_forward(model_.get(), data_.get());
  episode_step_ = 0;
  write_observation(result_.observation);
  return result_.observation;
}

void MujocoTask::set_state(const std::vector<double>& qpos, const std::vector<double>& qvel) {
  if (qpos.size() != static_cast<std::size_t>(model_->nq) ||
      qvel.size() != static_cast<std::size_t>(model_->nv))
    throw std::invalid_argument("set_state: expected " + std::to_string(model_->nq) +
                                " qpos and " + std::to_string(model_->nv) + " qvel values");
  std::copy(qpos.begin(), qpos.end(), data_->qpos);
  std::copy(qvel.begin(), qvel.end(), data_->qvel);
  mj_forward(model_.get(), data_.get());
}

namespace {

// The parts of mjData that the next step does not recompute: the state proper (qpos, qvel, act,
// ctrl, time), the solver's warm start, and the body positions a task reads between steps
// (Ant's torso x, as the last step left it). mj_step derives everything else from these. A task
// that observes mjData blocks also reads them, and the bodies' centres of mass, between steps.
template <typename Visit>
void visit_state(const mjModel* m, mjData* d, bool observes_data, Visit visit) {
  visit(d->qpos, m->nq);
  visit(d->qvel, m->nv);
  visit(d->act, m->na);
  visit(d->ctrl, m->nu);
  visit(d->qacc_warmstart, m->nv);
  visit(d->xpos, 3 * m->nbody);
  visit(&d->time, 1);
  if (!observes_data) return;
  visit(d->xipos, 3 * m->nbody);
  for (DataBlock block : {DataBlock::kComInertia, DataBlock::kComVelocity, DataBlock::kActuatorForce,
                          DataBlock::kExternalForce}) {
    const auto [values, n] = block_values(m, d, block);
    visit(const_cast<mjtNum*>(values), n);
  }
}

}  // namespace

void MujocoTask::save_state(StateWriter& out) const {
  visit_state(model_.get(), data_.get(), !observed_data_.empty(), [&](const mjtNum* values, int n) {
    out.put(n);
    out.put_bytes(values, n * sizeof(mjtNum));
  });
  out.put(episode_step_);
}

void MujocoTask::load_state(StateReader& in) {
  visit_state(model_.get(), data_.get(), !observed_data_.empty(), [&](mjtNum* values, int n) {
    if (in.get<int>() != n) in.fail("of another " + spec_.name + " model");
    in.get_bytes(values, n * sizeof(mjtNum));
  });
  episode_step_ = in.get<int>();
}

const std::vector<double>& MujocoTask::observation() {
  write_observation(result_.observation);
  return result_.observation;
}

const StepResult& MujocoTask::step(const std::vector<double>& action) {
  if (action.size() != spec_.action_size())
    throw std::invalid_argument("action: " + spec_.name + " takes " +
                                std::to_string(spec_.action_size()) + " values, got " +
                                std::to_string(action.size()));
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i]))
      throw std::invalid_argument("action[" + std::to_string(i) + "]: must be finite, got " +
                                  std::to_string(action[i]));
    ctrl_[i] = std::clamp(action[i], spec_.action_low[i], spec_.action_high[i]);
  }

  // MuJoCo answers a diverging simulation with a warning and, for a bad state, a reset of
  // mjData that also clears the counters; so count this step's warnings from zero.
  for (auto& warning : data_->warning) warning.number = 0;
  const double x_before = forward_position();
  std::copy(ctrl_.begin(), ctrl_.end(), data_->ctrl);
  for (int k = 0; k < spec_.frame_skip; ++k) mj_step(model_.get(), data_.get());
  // v4 then computes the contact forces, which mj_step leaves out without a force sensor.
  if (computes_contact_forces_) mj_rnePostConstraint(model_.get(), data_.get());
  ++episode_step_;

  result_.unstable = warning_count() > 0 || !state_is_finite();
  if (result_.unstable) {
    // Keep the last finite observation and end the episode; nothing non-finite leaves here.
    result_.reward = 0.0;
    std::fill(result_.reward_terms.begin(), result_.reward_terms.end(), 0.0);
    result_.terminated = true;
  } else {
    const double x_velocity = (forward_position() - x_before) / spec_.dt;
    // Gymnasium v4 charges the control cost on the action as sent; only the physics sees it
    // clamped to the control range.
    score(x_velocity, action, result_);
    result_.reward = 0.0;
    for (double term : result_.reward_terms) result_.reward += term;
    write_observation(result_.observation);
  }
  result_.truncated = episode_step_ >= spec_.max_episode_steps;
  return result_;
}

bool MujocoTask::state_is_finite() const {
  for (int i = 0; i < model_->nq; ++i)
    if (!std::isfinite(data_->qpos[i])) return false;
  for (int i = 0; i < model_->nv; ++i)
    if (!std::isfinite(data_->qvel[i])) return false;
  return true;
}

int MujocoTask::warning_count() const {
  int count = 0;
  for (int i = 0; i < mjNWARNING; ++i)
    if (i != mjWARN_VGEOMFULL) count += data_->warning[i].number;  // visual-only warning
  return count;
}

double MujocoTask::squared_norm(const std::vector<double>& action) {
  double sum = 0.0;
  for (double a : action) sum += a * a;
  return sum;
}

void MujocoTask::add_uniform_noise(RandomStream& rng, double scale, int n, double* values) {
  for (int i = 0; i < n; ++i) values[i] += rng.uniform(-scale, scale);
}

void MujocoTask::add_normal_noise(RandomStream& rng, double scale, int n, double* values) {
  for (int i = 0; i < n; ++i) values[i] += scale * rng.normal();
}

}  // namespace tasks
}  // namespace pomdp_rl
