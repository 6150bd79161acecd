#include "pomdp_rl/training/describe.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

#include "pomdp_rl/base/build_info.h"
#include "pomdp_rl/environment/reward_accumulator.h"
#include "pomdp_rl/degradation/observers.h"
#include "pomdp_rl/degradation/stages.h"
#include "pomdp_rl/tasks/tasks.h"
#include "pomdp_rl/training/train_config.h"
#include "pomdp_rl/training/trainer.h"

namespace pomdp_rl {
namespace training {
namespace {

std::string quote(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\u%04x", c);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The shortest text that reads back as the same double; null for an infinite bound.
std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  if (value == std::floor(value) && std::abs(value) < 1e15) return std::to_string(static_cast<long long>(value));
  for (int precision = 1; precision <= 17; ++precision) {
    std::ostringstream out;
    out.precision(precision);
    out << value;
    if (std::stod(out.str()) == value) return out.str();
  }
  return std::to_string(value);
}

std::string boolean(bool value) { return value ? "true" : "false"; }

template <typename T, typename F>
std::string array(const std::vector<T>& items, F each) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + each(items[i]);
  return out + "]";
}

// {"key": value, ...} from (key, JSON text) pairs, in order.
std::string object(const std::vector<std::pair<std::string, std::string>>& fields) {
  std::string out = "{";
  for (std::size_t i = 0; i < fields.size(); ++i)
    out += (i ? ", " : "") + quote(fields[i].first) + ": " + fields[i].second;
  return out + "}";
}

std::string strings(const std::vector<std::string>& items) { return array(items, quote); }

// A value of config.yaml as JSON, by the option's type.
std::string option_value(const YAML::Node& value, const std::string& type) {
  if (type == "string") return quote(value.as<std::string>());
  if (type == "boolean") return boolean(value.as<bool>());
  if (type == "integer") return std::to_string(value.as<long long>());
  if (type == "real") return json_number(value.as<double>());
  return array(value.as<std::vector<long long>>(), [](long long v) { return std::to_string(v); });
}

std::string task_json(const TaskType& type) {
  const auto task = type.make(default_model_path(type.name));
  const TaskSpec& spec = task->spec();
  return object({
      {"name", quote(type.name)},
      {"title", quote(type.title)},
      {"description", quote(type.description)},
      {"model", quote(default_model_path(type.name))},
      {"observation", array(spec.observation_layout,
                            [](const ObservationEntry& e) {
                              return object({{"name", quote(e.name)}, {"kind", quote(to_string(e.kind))}});
                            })},
      {"action_low", array(spec.action_low, json_number)},
      {"action_high", array(spec.action_high, json_number)},
      {"dt", json_number(spec.dt)},
      {"max_episode_steps", std::to_string(spec.max_episode_steps)},
  });
}

std::string stage_json(const StageType& type) {
  return object({
      {"name", quote(type.name)},
      {"description", quote(type.description)},
      {"parameters", array(type.parameters,
                           [](const StageParameter& p) {
                             return object({{"name", quote(p.name)},
                                            {"type", quote(p.integer ? "integer" : "real")},
                                            {"default", json_number(p.default_value)},
                                            {"min", json_number(p.min)},
                                            {"min_open", boolean(p.min_open)},
                                            {"max", json_number(p.max)},
                                            {"run_time", boolean(p.run_time)},
                                            {"description", quote(p.description)}});
                           })},
  });
}

std::string algorithm_json(const AlgorithmType& type, const std::vector<OptionInfo>& options) {
  YAML::Node settings;
  settings["algo"] = type.name;
  const YAML::Node defaults = to_yaml(make_train_config(settings));
  std::vector<std::pair<std::string, std::string>> values;
  for (const std::string& name : option_names(type.name))
    for (const auto& o : options)
      if (o.name == name)  // a config without an observer holds no observer line (to_yaml)
        values.emplace_back(name, defaults[name] ? option_value(defaults[name], o.type) : quote("none"));
  return object({
      {"name", quote(type.name)},
      {"family", quote(type.family)},
      {"description", quote(type.description)},
      {"label", quote(type.label)},
      {"multi_step_label", type.multi_step_label.empty() ? "null" : quote(type.multi_step_label)},
      {"options", strings(option_names(type.name))},
      {"defaults", object(values)},
  });
}

}  // namespace

void write_description(std::ostream& out, const std::vector<std::string>& flags) {
  const std::vector<OptionInfo> options = option_infos();
  out << "{\n  " << quote("format_version") << ": 1,\n";
  out << "  " << quote("results_format_version") << ": " << Trainer::kFormatVersion << ",\n";
  // The build, as each run's provenance.yaml records it: a sweep keeps a study to one build.
  out << "  " << quote("build") << ": "
      << object({{"commit", quote(base::build_commit())},
                 {"modified", base::build_modified() ? "true" : "false"},
                 {"id", quote(base::build_id())}})
      << ",\n";
  out << "  " << quote("tasks") << ": " << array(task_types(), task_json) << ",\n";
  out << "  " << quote("task_files") << ": "
      << quote("a task file (a .yaml path, docs/tasks.md) goes wherever a task name goes") << ",\n";
  out << "  " << quote("fully_observed_variant") << ": " << quote("mdp") << ",\n";
  out << "  " << quote("stages") << ": " << array(stage_types(), stage_json) << ",\n";
  out << "  " << quote("no_observer") << ": " << quote(degradation::observer_table().none) << ",\n";
  out << "  " << quote("observers") << ": " << array(degradation::observer_types(), stage_json) << ",\n";
  out << "  " << quote("reward_forms") << ": " << strings(reward_forms()) << ",\n";
  out << "  " << quote("algorithms") << ": "
      << array(algorithm_types(), [&](const AlgorithmType& t) { return algorithm_json(t, options); }) << ",\n";
  out << "  " << quote("options") << ": "
      << array(options,
               [&](const OptionInfo& o) {
                 const bool flag = std::find(flags.begin(), flags.end(), o.name) != flags.end();
                 return object({{"name", quote(o.name)},
                                {"type", quote(o.type)},
                                {"description", quote(o.description)},
                                {"algorithms", strings(o.algorithms)},
                                {"flag", flag ? quote("--" + o.name) : "null"}});
               })
      << "\n}\n";
}

}  // namespace training
}  // namespace pomdp_rl
