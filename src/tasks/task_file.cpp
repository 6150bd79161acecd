#include "pomdp_rl/tasks/task_file.h"

#include <filesystem>
#include <stdexcept>
#include <utility>

#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/base/yaml_file.h"

namespace pomdp_rl {
namespace tasks {
namespace {

using base::joined;

// Bounds that keep a task finite and quick: a step of at most 1000 physics steps, reset noise of
// at most 10 (rad, m or per second; Gymnasium's tasks use 0.005 to 0.1).
constexpr int kMaxFrameSkip = 1000;
constexpr double kMaxResetNoise = 10;

[[noreturn]] void fail(const std::string& field, const std::string& message) {
  throw std::invalid_argument(field + ": " + message);
}

// Every key of the map `node` must be one of `allowed`.
void check_keys(const YAML::Node& node, const std::string& field, const std::vector<std::string>& allowed) {
  if (!node.IsMap()) fail(field, "expected a map with keys " + joined(allowed) + ", got " + YAML::Dump(node));
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    bool known = false;
    for (const auto& a : allowed) known = known || a == key;
    if (!known) fail(field.empty() ? key : field + "." + key, "unknown key (allowed: " + joined(allowed) + ")");
  }
}

std::string sub(const std::string& field, const std::string& key) { return field.empty() ? key : field + "." + key; }

std::string scalar(const YAML::Node& node, const std::string& field) {
  if (!node.IsScalar()) fail(field, "expected a single value, got " + YAML::Dump(node));
  return node.as<std::string>();
}

double real(const YAML::Node& node, const std::string& field) { return base::parse_real(field, scalar(node, field)); }

int integer(const YAML::Node& node, const std::string& field, int minimum, int maximum = 1000000000) {
  const long long value = base::parse_integer(field, scalar(node, field));
  if (value < minimum || value > maximum)
    fail(field, (maximum == 1000000000 ? "must be an integer >= " + std::to_string(minimum)
                                       : "must be an integer in [" + std::to_string(minimum) + ", " +
                                             std::to_string(maximum) + "]") +
                    ", got " + std::to_string(value));
  return static_cast<int>(value);
}

bool boolean(const YAML::Node& node, const std::string& field) {
  const std::string text = scalar(node, field);
  if (text == "true") return true;
  if (text == "false") return false;
  fail(field, "must be true or false, got '" + text + "'");
}

// One of `allowed`, as its index.
int choice(const std::string& text, const std::string& field, const std::vector<std::string>& allowed) {
  for (std::size_t i = 0; i < allowed.size(); ++i)
    if (allowed[i] == text) return static_cast<int>(i);
  fail(field, "unknown value '" + text + "' (allowed: " + joined(allowed) + ")");
}

int axis_of(const YAML::Node& node, const std::string& field) {
  return choice(scalar(node, field), field, {"x", "y", "z"});
}

// qpos or qvel entries: `all`, {from, to}, a name or index, or a list of them.
void read_entries(const YAML::Node& node, const std::string& field, StateSelector& s, bool single) {
  if (node.IsScalar() && node.as<std::string>() == "all" && !single) {
    s.every = true;
    return;
  }
  if (node.IsMap() && !single) {
    check_keys(node, field, {"from", "to"});
    s.is_range = true;
    if (node["from"]) s.from = integer(node["from"], sub(field, "from"), 0);
    if (node["to"]) s.to = integer(node["to"], sub(field, "to"), 0);
    return;
  }
  if (node.IsScalar()) {
    s.what.push_back(node.as<std::string>());
    return;
  }
  if (node.IsSequence() && !single) {
    for (std::size_t i = 0; i < node.size(); ++i) s.what.push_back(scalar(node[i], field + "[" + std::to_string(i) + "]"));
    if (s.what.empty()) fail(field, "an empty list observes nothing; give `all`, {from: K} or names");
    return;
  }
  fail(field, single ? "expected a joint or entry name, or an index" : "expected all, {from: K, to: L}, a name or index, or a list of them");
}

// A quantity of the state: {qpos: ...}, {qvel: ...}, {state: {from, to}}, {body: NAME, axis: A} or
// {center_of_mass: A}; `extra` are the keys the caller reads itself.
StateSelector read_selector(const YAML::Node& node, const std::string& field, std::vector<std::string> extra, bool single) {
  std::vector<std::string> keys = {"qpos", "qvel", "state", "body", "axis", "center_of_mass"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  check_keys(node, field, keys);
  StateSelector s;
  s.field = field;
  int given = 0;
  for (const char* k : {"qpos", "qvel", "state", "body", "center_of_mass"}) given += node[k] ? 1 : 0;
  if (given != 1) fail(field, "give exactly one of qpos, qvel, state, body, center_of_mass");
  if (node["axis"] && !node["body"]) fail(sub(field, "axis"), "goes with body only");
  if (node["qpos"] || node["qvel"]) {
    const bool qpos = bool(node["qpos"]);
    s.source = qpos ? StateSelector::Source::kQpos : StateSelector::Source::kQvel;
    read_entries(node[qpos ? "qpos" : "qvel"], sub(field, qpos ? "qpos" : "qvel"), s, single);
  } else if (node["state"]) {
    s.source = StateSelector::Source::kState;
    const YAML::Node range = node["state"];
    if (range.IsScalar() && range.as<std::string>() == "all") return s;
    check_keys(range, sub(field, "state"), {"from", "to"});
    if (range["from"]) s.from = integer(range["from"], sub(field, "state.from"), 0);
    if (range["to"]) s.to = integer(range["to"], sub(field, "state.to"), 0);
  } else if (node["body"]) {
    s.source = StateSelector::Source::kBody;
    s.what.push_back(scalar(node["body"], sub(field, "body")));
    if (!node["axis"]) fail(field, "a body needs an axis (x, y or z)");
    s.axis = axis_of(node["axis"], sub(field, "axis"));
  } else {
    s.source = StateSelector::Source::kCenterOfMass;
    s.axis = axis_of(node["center_of_mass"], sub(field, "center_of_mass"));
  }
  return s;
}

StateSelector read_observed(const YAML::Node& node, const std::string& field, StateSelector::Source source) {
  StateSelector s;
  s.source = source;
  s.field = "observation";  // the entries' field is observation.qpos or observation.qvel
  if (!node) {
    s.every = true;
    return s;
  }
  read_entries(node, field, s, false);
  return s;
}

ResetNoise read_noise(const YAML::Node& node, const std::string& field) {
  ResetNoise noise;
  if (!node) return noise;
  if (node.IsScalar() && node.as<std::string>() == "none") return noise;
  check_keys(node, field, {"uniform", "normal"});
  if (node.size() != 1) fail(field, "give one of uniform, normal (or none)");
  const bool uniform = bool(node["uniform"]);
  noise.kind = uniform ? ResetNoise::Kind::kUniform : ResetNoise::Kind::kNormal;
  noise.scale = real(node[uniform ? "uniform" : "normal"], sub(field, uniform ? "uniform" : "normal"));
  if (!(noise.scale >= 0 && noise.scale <= kMaxResetNoise))
    fail(sub(field, uniform ? "uniform" : "normal"), "must be in [0, " + std::to_string(static_cast<int>(kMaxResetNoise)) +
                                                         "] (qpos in rad or m, qvel per second), got " + base::shortest_text(noise.scale));
  return noise;
}

RewardTermFile read_term(const YAML::Node& node, const std::string& field) {
  static const std::vector<std::string> kinds = {"forward_velocity", "healthy", "control_cost", "contact_cost"};
  check_keys(node, field, {"term", "forward_velocity", "healthy", "control_cost", "contact_cost", "clip"});
  RewardTermFile term;
  if (!node["term"]) fail(field, "needs a 'term' name (the term's name in the logs)");
  term.name = scalar(node["term"], sub(field, "term"));
  int given = 0;
  for (std::size_t k = 0; k < kinds.size(); ++k)
    if (node[kinds[k]]) {
      ++given;
      term.kind = static_cast<RewardTermFile::Kind>(k);
      term.weight = real(node[kinds[k]], sub(field, kinds[k]));
    }
  if (given != 1) fail(field, "give exactly one of " + joined(kinds) + " with its weight");
  const bool contact = term.kind == RewardTermFile::Kind::kContactCost;
  if (node["clip"] && !contact) fail(sub(field, "clip"), "goes with contact_cost only");
  if (contact) {
    const YAML::Node clip = node["clip"];
    if (!clip || !clip.IsSequence() || clip.size() != 2) fail(sub(field, "clip"), "contact_cost needs clip: [low, high]");
    term.clip_low = real(clip[0], sub(field, "clip[0]"));
    term.clip_high = real(clip[1], sub(field, "clip[1]"));
    if (!(term.clip_low < term.clip_high)) fail(sub(field, "clip"), "needs low < high");
  }
  return term;
}

UrdfAdditions read_urdf(const YAML::Node& node) {
  UrdfAdditions urdf;
  check_keys(node, "urdf", {"root", "position", "floor", "timestep", "actuators"});
  if (node["root"])
    urdf.root = static_cast<UrdfAdditions::Root>(choice(scalar(node["root"], "urdf.root"), "urdf.root", {"fixed", "planar", "free"}));
  if (const YAML::Node position = node["position"]) {
    if (!position.IsSequence() || position.size() != 3) fail("urdf.position", "expected [x, y, z]");
    for (int i = 0; i < 3; ++i) urdf.position[i] = real(position[i], "urdf.position[" + std::to_string(i) + "]");
  }
  if (node["floor"]) urdf.floor = boolean(node["floor"], "urdf.floor");
  if (node["timestep"]) {
    urdf.timestep = real(node["timestep"], "urdf.timestep");
    if (!(urdf.timestep > 0)) fail("urdf.timestep", "must be > 0");
  }
  const YAML::Node actuators = node["actuators"];
  if (!actuators || !actuators.IsSequence() || actuators.size() == 0)
    fail("urdf.actuators", "is required: a list such as [{joint: hip, gear: 100, ctrl: [-1, 1]}]");
  for (std::size_t i = 0; i < actuators.size(); ++i) {
    const std::string field = "urdf.actuators[" + std::to_string(i) + "]";
    check_keys(actuators[i], field, {"joint", "gear", "ctrl"});
    UrdfActuator a;
    if (!actuators[i]["joint"]) fail(field, "needs the joint it drives");
    a.joint = scalar(actuators[i]["joint"], sub(field, "joint"));
    if (actuators[i]["gear"]) a.gear = real(actuators[i]["gear"], sub(field, "gear"));
    if (const YAML::Node ctrl = actuators[i]["ctrl"]) {
      if (!ctrl.IsSequence() || ctrl.size() != 2) fail(sub(field, "ctrl"), "expected [low, high]");
      a.ctrl_low = real(ctrl[0], sub(field, "ctrl[0]"));
      a.ctrl_high = real(ctrl[1], sub(field, "ctrl[1]"));
    }
    if (!(a.ctrl_low < a.ctrl_high))
      fail(sub(field, "ctrl"), "needs low < high, got [" + base::shortest_text(a.ctrl_low) + ", " +
                                   base::shortest_text(a.ctrl_high) + "]");
    urdf.actuators.push_back(a);
  }
  return urdf;
}

TaskFile parse(const YAML::Node& root, const std::string& path) {
  check_keys(root, "", {"name", "title", "description", "model", "urdf", "frame_skip", "max_episode_steps",
                        "observation", "forward", "reward", "healthy", "reset_noise"});
  TaskFile file;
  file.path = path;
  if (!root["name"]) fail("name", "is required (the task's name in run folders and reports)");
  file.name = scalar(root["name"], "name");
  // At most 64 characters: the name is part of run folders' and files' names.
  const bool valid = !file.name.empty() && file.name.size() <= 64 && file.name[0] >= 'a' && file.name[0] <= 'z' &&
                     file.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") == std::string::npos;
  if (!valid) fail("name", "must be 1 to 64 lower-case letters, digits and _, starting with a letter, got '" +
                           (file.name.size() > 80 ? file.name.substr(0, 80) + "...' (" + std::to_string(file.name.size()) +
                                                        " characters)" : file.name + "'"));
  file.title = root["title"] ? scalar(root["title"], "title") : file.name;
  file.description = root["description"] ? scalar(root["description"], "description") : "";
  if (!root["model"]) fail("model", "is required (an MJCF file, relative to the task file)");
  const std::filesystem::path model = scalar(root["model"], "model");
  file.model = (model.is_absolute() ? model : std::filesystem::path(path).parent_path() / model).lexically_normal().string();
  if (is_urdf(file.model)) {
    if (!root["urdf"]) fail("urdf", "a URDF model needs it: its actuators, and its root, floor and timestep");
    file.urdf = read_urdf(root["urdf"]);
  } else if (root["urdf"]) {
    fail("urdf", "goes with a URDF model (a .urdf file) only; an MJCF file says all of it");
  }
  if (root["frame_skip"]) file.frame_skip = integer(root["frame_skip"], "frame_skip", 1, kMaxFrameSkip);
  if (root["max_episode_steps"]) file.max_episode_steps = integer(root["max_episode_steps"], "max_episode_steps", 1);

  const YAML::Node observation = root["observation"];
  if (observation) check_keys(observation, "observation", {"qpos", "qvel", "velocity_clip", "data"});
  file.observed_qpos = read_observed(observation ? observation["qpos"] : YAML::Node(), "observation.qpos",
                                     StateSelector::Source::kQpos);
  file.observed_qvel = read_observed(observation ? observation["qvel"] : YAML::Node(), "observation.qvel",
                                     StateSelector::Source::kQvel);
  if (observation && observation["velocity_clip"]) {
    file.velocity_clip = real(observation["velocity_clip"], "observation.velocity_clip");
    if (file.velocity_clip < 0) fail("observation.velocity_clip", "must be >= 0 (0: no clipping)");
  }
  if (observation && observation["data"]) {
    const YAML::Node data = observation["data"];
    if (!data.IsSequence()) fail("observation.data", "expected a list of " + joined(data_block_names()));
    for (std::size_t i = 0; i < data.size(); ++i) {
      const std::string field = "observation.data[" + std::to_string(i) + "]";
      file.observed_data.push_back(static_cast<DataBlock>(choice(scalar(data[i], field), field, data_block_names())));
    }
  }

  if (root["forward"]) file.forward = read_selector(root["forward"], "forward", {}, true);

  if (!root["reward"] || !root["reward"].IsSequence() || root["reward"].size() == 0)
    fail("reward", "is required: a list of terms such as {term: forward, forward_velocity: 1.0}");
  for (std::size_t i = 0; i < root["reward"].size(); ++i) {
    const std::string field = "reward[" + std::to_string(i) + "]";
    file.reward.push_back(read_term(root["reward"][i], field));
    for (std::size_t j = 0; j + 1 < file.reward.size(); ++j)
      if (file.reward[j].name == file.reward.back().name) fail(sub(field, "term"), "'" + file.reward.back().name + "' is named twice");
    if (file.reward.back().kind == RewardTermFile::Kind::kForwardVelocity && !root["forward"])
      fail(field, "forward_velocity needs a 'forward' quantity, e.g. forward: {qpos: rootx}");
  }

  if (const YAML::Node healthy = root["healthy"]) {
    check_keys(healthy, "healthy", {"terminate_when_unhealthy", "ranges"});
    if (healthy["terminate_when_unhealthy"])
      file.terminate_when_unhealthy = boolean(healthy["terminate_when_unhealthy"], "healthy.terminate_when_unhealthy");
    const YAML::Node ranges = healthy["ranges"];
    if (ranges && !ranges.IsSequence()) fail("healthy.ranges", "expected a list such as [{qpos: rootz, above: 0.7}]");
    for (std::size_t i = 0; ranges && i < ranges.size(); ++i) {
      const std::string field = "healthy.ranges[" + std::to_string(i) + "]";
      HealthyRange range;
      range.quantity = read_selector(ranges[i], field, {"above", "below", "closed"}, false);
      if (ranges[i]["above"]) range.above = real(ranges[i]["above"], sub(field, "above"));
      if (ranges[i]["below"]) range.below = real(ranges[i]["below"], sub(field, "below"));
      if (ranges[i]["closed"]) range.closed = boolean(ranges[i]["closed"], sub(field, "closed"));
      if (!range.above && !range.below) fail(field, "give above, below or both");
      if (range.above && range.below && !(*range.above < *range.below)) fail(field, "needs above < below");
      file.healthy.push_back(range);
    }
  }

  if (const YAML::Node noise = root["reset_noise"]) {
    check_keys(noise, "reset_noise", {"qpos", "qvel"});
    file.qpos_noise = read_noise(noise["qpos"], "reset_noise.qpos");
    file.qvel_noise = read_noise(noise["qvel"], "reset_noise.qvel");
  }
  return file;
}

}  // namespace

bool is_task_file(const std::string& task) {
  const auto ends_with = [&](const std::string& suffix) {
    return task.size() > suffix.size() && task.compare(task.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  return ends_with(".yaml") || ends_with(".yml");
}

bool is_urdf(const std::string& model) {
  return model.size() > 5 && model.compare(model.size() - 5, 5, ".urdf") == 0;
}

const std::vector<std::string>& data_block_names() {
  static const std::vector<std::string> names = {"cinert", "cvel", "qfrc_actuator", "cfrc_ext"};  // DataBlock's order
  return names;
}

TaskFile read_task_file(const std::string& path) {
  const YAML::Node root = base::load_yaml_file(path, "task");  // "task: PATH: ..." already
  try {
    return parse(root, path);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("task: " + path + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("task: " + path + ": " + e.what());
  }
}

}  // namespace tasks
}  // namespace pomdp_rl
