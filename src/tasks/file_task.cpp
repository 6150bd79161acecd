#include "pomdp_rl/tasks/file_task.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/tasks/urdf_model.h"

namespace pomdp_rl {
namespace tasks {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& message) {
  throw std::invalid_argument(field + ": " + message);
}

// One value of mjData that a quantity reads.
struct Reading {
  enum class Source { kQpos, kQvel, kBody, kCenterOfMass };
  Source source = Source::kQpos;
  int index = 0;  // qpos/qvel entry, or body id
  int axis = 0;
};

struct ResolvedRange {
  std::vector<Reading> readings;
  HealthyRange range;
};

// The file's names as indices of its model.
struct ResolvedFile {
  ModelPtr model;  // the file's own model, loaded once; null when another file is given for it
  TaskDefinition definition;
  std::vector<Reading> forward;  // empty or one
  std::vector<ResolvedRange> healthy;
};

std::string name_list(const std::vector<std::string>& names) {
  constexpr std::size_t kShown = 40;
  std::vector<std::string> shown(names.begin(), names.begin() + std::min(names.size(), kShown));
  return base::joined(shown) + (names.size() > kShown ? ", ..." : "");
}

// The qpos (velocity false) or qvel entry a name or index gives.
int entry_index(const mjModel* m, const std::string& what, bool velocity, const std::string& field) {
  const int n = velocity ? m->nv : m->nq;
  const char* array = velocity ? "qvel" : "qpos";
  if (const auto index = base::strict_integer(what)) {
    if (*index < 0 || *index >= n)
      fail(field, "index " + what + " is out of range (" + array + " has " + std::to_string(n) + " entries, 0-" +
                      std::to_string(n - 1) + ")");
    return static_cast<int>(*index);
  }
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) {
    names.push_back(state_entry_name(m, i, velocity));
    if (names.back() == what) return i;
  }
  const int joint = mj_name2id(m, mjOBJ_JOINT, what.c_str());
  if (joint >= 0 && (m->jnt_type[joint] == mjJNT_HINGE || m->jnt_type[joint] == mjJNT_SLIDE))
    return velocity ? m->jnt_dofadr[joint] : m->jnt_qposadr[joint];
  fail(field, "the model has no hinge or slide joint and no " + std::string(array) + " entry '" + what +
                  "' (allowed: " + name_list(names) + ", or an index 0-" + std::to_string(n - 1) + ")");
}

int range_end(int to, int n, int from, const std::string& field) {
  const int end = to < 0 ? n : to;
  if (from >= n || end > n || from >= end)
    fail(field, "range [" + std::to_string(from) + ", " + std::to_string(end) + ") is out of range (the model has " +
                    std::to_string(n) + " entries)");
  return end;
}

std::vector<Reading> resolve(const mjModel* m, const StateSelector& s) {
  using Source = StateSelector::Source;
  std::vector<Reading> readings;
  switch (s.source) {
    case Source::kQpos:
    case Source::kQvel: {
      const bool velocity = s.source == Source::kQvel;
      const Reading::Source source = velocity ? Reading::Source::kQvel : Reading::Source::kQpos;
      const int n = velocity ? m->nv : m->nq;
      const std::string field = s.field + (velocity ? ".qvel" : ".qpos");
      if (s.every) {
        for (int i = 0; i < n; ++i) readings.push_back({source, i, 0});
      } else if (s.is_range) {
        for (int i = s.from, end = range_end(s.to, n, s.from, field); i < end; ++i) readings.push_back({source, i, 0});
      } else {
        for (const auto& what : s.what) readings.push_back({source, entry_index(m, what, velocity, field), 0});
      }
      break;
    }
    case Source::kState:
      for (int i = s.from, end = range_end(s.to, m->nq + m->nv, s.from, s.field + ".state"); i < end; ++i)
        readings.push_back(i < m->nq ? Reading{Reading::Source::kQpos, i, 0} : Reading{Reading::Source::kQvel, i - m->nq, 0});
      break;
    case Source::kBody: {
      const int body = mj_name2id(m, mjOBJ_BODY, s.what[0].c_str());
      if (body < 0) {
        std::vector<std::string> names;
        for (int b = 0; b < m->nbody; ++b) names.push_back(mj_id2name(m, mjOBJ_BODY, b) ? mj_id2name(m, mjOBJ_BODY, b) : "");
        fail(s.field + ".body", "the model has no body '" + s.what[0] + "' (allowed: " + name_list(names) + ")");
      }
      readings.push_back({Reading::Source::kBody, body, s.axis});
      break;
    }
    case Source::kCenterOfMass:
      readings.push_back({Reading::Source::kCenterOfMass, 0, s.axis});
      break;
  }
  return readings;
}

std::vector<int> indices_of(const std::vector<Reading>& readings) {
  std::vector<int> indices;
  for (const auto& r : readings) indices.push_back(r.index);
  return indices;
}

// The file's model, or `path` (another file of the same robot) read as the file reads its model.
ModelPtr load_task_model(const TaskFile& file, const std::string& path, const std::string& field) {
  return is_urdf(path) ? load_urdf_model(path, file.urdf, field) : load_model(path, field);
}

ResolvedFile resolve_file(const TaskFile& file) {
  ModelPtr model = load_task_model(file, file.model, "model");
  const mjModel* m = model.get();
  ResolvedFile r;
  TaskDefinition& d = r.definition;
  d.name = file.name;
  d.frame_skip = file.frame_skip;
  d.max_episode_steps = file.max_episode_steps;
  d.signature = {file.name, m->nq, m->nv, m->nu, std::vector<int>(m->jnt_type, m->jnt_type + m->njnt), {}};
  for (const auto& term : file.reward) d.reward_terms.push_back(term.name);
  d.observed_qpos = indices_of(resolve(m, file.observed_qpos));
  d.observed_qvel = indices_of(resolve(m, file.observed_qvel));
  d.velocity_clip = file.velocity_clip;
  d.observed_data = file.observed_data;
  for (const auto& term : file.reward) d.reads_contact_forces |= term.kind == RewardTermFile::Kind::kContactCost;
  if (file.forward) r.forward = resolve(m, *file.forward);
  for (const auto& range : file.healthy) r.healthy.push_back({resolve(m, range.quantity), range});
  // Another MJCF file given for this one (--model) must be the same robot: its joints, and a body
  // of each name.
  for (int b = 1; b < m->nbody; ++b)
    if (const char* body = mj_id2name(m, mjOBJ_BODY, b)) d.signature.bodies.push_back(body);
  for (int u = 0; u < m->nu; ++u) {
    const mjtNum low = m->actuator_ctrlrange[2 * u], high = m->actuator_ctrlrange[2 * u + 1];
    if (m->actuator_ctrllimited[u] && !(low < high))
      fail("model", "actuator " + std::to_string(u) + " has ctrlrange [" + base::shortest_text(low) + ", " +
                        base::shortest_text(high) + "]: low must be < high");
  }
  r.model = std::move(model);
  return r;
}

class FileTask : public MujocoTask {
 public:
  FileTask(const TaskFile& file, ResolvedFile resolved, const std::string& model_path)
      : MujocoTask(resolved.definition,
                   resolved.model ? std::move(resolved.model) : load_task_model(file, model_path, "model_path"),
                   model_path),
        file_(file),
        forward_(std::move(resolved.forward)),
        healthy_(std::move(resolved.healthy)) {
    for (int b = 0; b < model_->nbody; ++b) total_mass_ += model_->body_mass[b];
  }

 private:
  double read(const Reading& r) const {
    switch (r.source) {
      case Reading::Source::kQpos: return data_->qpos[r.index];
      case Reading::Source::kQvel: return data_->qvel[r.index];
      // As v4 reads them right after the mj_step calls: MuJoCo computed the bodies' positions at
      // the start of the last physics step, and v4 adds no mj_forward.
      case Reading::Source::kBody: return data_->xpos[3 * r.index + r.axis];
      case Reading::Source::kCenterOfMass: {
        double moment = 0.0;
        for (int b = 0; b < model_->nbody; ++b) moment += model_->body_mass[b] * data_->xipos[3 * b + r.axis];
        return moment / total_mass_;
      }
    }
    return 0.0;
  }

  void add_reset_noise(RandomStream& rng, double* qpos, double* qvel) const override {
    add_noise(rng, file_.qpos_noise, model_->nq, qpos);
    add_noise(rng, file_.qvel_noise, model_->nv, qvel);
  }

  static void add_noise(RandomStream& rng, const ResetNoise& noise, int n, double* values) {
    if (noise.kind == ResetNoise::Kind::kUniform) add_uniform_noise(rng, noise.scale, n, values);
    if (noise.kind == ResetNoise::Kind::kNormal) add_normal_noise(rng, noise.scale, n, values);
  }

  double forward_position() const override { return forward_.empty() ? 0.0 : read(forward_[0]); }

  // Every range holds for every value it reads, strictly unless closed; a NaN is unhealthy.
  bool is_healthy() const {
    for (const auto& h : healthy_)
      for (const auto& reading : h.readings) {
        const double v = read(reading);
        const HealthyRange& r = h.range;
        if (r.above && !(r.closed ? v >= *r.above : v > *r.above)) return false;
        if (r.below && !(r.closed ? v <= *r.below : v < *r.below)) return false;
      }
    return true;
  }

  // The sum of squares of the contact forces (cfrc_ext of every body), each clipped.
  double contact_cost(const RewardTermFile& term) const {
    double sum = 0.0;
    for (int i = 0; i < 6 * model_->nbody; ++i) {
      const double f = std::clamp(data_->cfrc_ext[i], term.clip_low, term.clip_high);
      sum += f * f;
    }
    return sum;
  }

  // v4: the healthy reward is paid when healthy, and on every step when an unhealthy state ends
  // the episode (the terminating step too).
  void score(double x_velocity, const std::vector<double>& action, StepResult& result) const override {
    const bool healthy = is_healthy();
    for (std::size_t i = 0; i < file_.reward.size(); ++i) {
      const RewardTermFile& term = file_.reward[i];
      switch (term.kind) {
        case RewardTermFile::Kind::kForwardVelocity: result.reward_terms[i] = term.weight * x_velocity; break;
        case RewardTermFile::Kind::kHealthy:
          result.reward_terms[i] = healthy || file_.terminate_when_unhealthy ? term.weight : 0.0;
          break;
        case RewardTermFile::Kind::kControlCost: result.reward_terms[i] = -term.weight * squared_norm(action); break;
        case RewardTermFile::Kind::kContactCost: result.reward_terms[i] = -term.weight * contact_cost(term); break;
      }
    }
    result.terminated = file_.terminate_when_unhealthy && !healthy;
  }

  TaskFile file_;
  std::vector<Reading> forward_;
  std::vector<ResolvedRange> healthy_;
  double total_mass_ = 0.0;
};

}  // namespace

std::unique_ptr<MujocoTask> make_file_task(const TaskFile& file, const std::string& model_path) {
  try {
    ResolvedFile resolved = resolve_file(file);
    if (!model_path.empty()) resolved.model.reset();  // another MJCF file of the robot: that one is simulated
    return std::make_unique<FileTask>(file, std::move(resolved), model_path.empty() ? file.model : model_path);
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    if (what.rfind("model_path:", 0) == 0) throw;  // another robot's model given with --model
    throw std::invalid_argument("task: " + file.path + ": " + what);
  }
}

std::unique_ptr<MujocoTask> make_file_task(const std::string& path, const std::string& model_path) {
  return make_file_task(read_task_file(path), model_path);
}

}  // namespace tasks
}  // namespace pomdp_rl
