#include "pomdp_rl/degradation/chain.h"

#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/yaml_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace pomdp_rl {
namespace degradation {
namespace {

bool ends_with(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A stage's parameter `key` from its text: as every number the tools read (base/strict_number.h),
// no hex, padding, inf or nan; an integer parameter's as strictly as --set takes integers (digits
// only: "1e3" is refused).
double parse_number(const StageTable& table, const std::string& stage, const std::string& key, const std::string& text) {
  const std::string name = stage + ":" + key;
  const std::vector<StageParameter>& parameters = table.type(stage).parameters;
  const auto parameter = std::find_if(parameters.begin(), parameters.end(), [&](const auto& p) { return p.name == key; });
  if (parameter != parameters.end() && parameter->integer) {
    if (const auto value = strict_integer(text)) return static_cast<double>(*value);
    throw std::invalid_argument(table.field + ": " + name + " must be a decimal integer (digits only), got '" + text + "'");
  }
  if (const auto value = strict_real(text)) return *value;
  throw std::invalid_argument(table.field + ": " + name + " must be a finite decimal number, got '" + text + "'");
}

// Refuses the name of "no stage" (mdp, none) inside a chain: it stands alone.
void check_not_none(const StageTable& table, const std::string& name, const std::string& spec) {
  if (name == table.none)
    throw std::invalid_argument(table.field + ": '" + table.none + "' stands alone (no stage at all) and is not a stage "
                                "of a chain, as in '" + spec + "'; leave it out (allowed stages: " +
                                table.allowed_names().substr(table.none.size() + 2) + ")");
}

// The pieces of `text` between separators, empty ones included ("a+" gives "a" and "").
std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> pieces(1);
  for (char c : text) {
    if (c == separator) pieces.emplace_back();
    else pieces.back() += c;
  }
  return pieces;
}

std::vector<StageSpec> parse_spec_string(const StageTable& table, const std::string& spec) {
  const std::string& field = table.field;
  std::vector<StageSpec> stages;
  if (spec == table.none) return stages;
  if (spec.empty())
    throw std::invalid_argument(field + ": empty (allowed: " + table.allowed_names() + ", stages joined by '+')");
  for (const std::string& part : split(spec, '+')) {
    if (part.empty())
      throw std::invalid_argument(field + ": '" + spec + "' has an empty stage (allowed: " + table.allowed_names() +
                                  ", joined by '+')");
    StageSpec stage;
    const auto colon = part.find(':');
    stage.name = part.substr(0, colon);
    check_not_none(table, stage.name, spec);
    if (colon != std::string::npos) {
      if (colon + 1 == part.size())
        throw std::invalid_argument(field + ": expected key=value after ':' in '" + part + "'");
      const std::vector<StageParameter>& parameters = table.type(stage.name).parameters;
      const std::vector<std::string> given = split(part.substr(colon + 1), ',');
      for (std::size_t i = 0; i < given.size(); ++i) {
        const std::string& param = given[i];
        const auto eq = param.find('=');
        // Without a key, the value is the i-th parameter's ("stack:4").
        if (eq == std::string::npos && i >= parameters.size())
          throw std::invalid_argument(field + ": '" + part + "' gives " + std::to_string(given.size()) + " value" +
                                      (given.size() == 1 ? "" : "s") + ", stage '" + stage.name + "' has " +
                                      std::to_string(parameters.size()) + " parameter" +
                                      (parameters.size() == 1 ? "" : "s") + " (expected key=value)");
        const std::string key = eq == std::string::npos ? parameters[i].name : param.substr(0, eq);
        if (stage.params.count(key))
          throw std::invalid_argument(field + ": " + stage.name + ":" + key + " is given twice in '" + part +
                                      "'; give each parameter once");
        stage.params[key] =
            parse_number(table, stage.name, key, eq == std::string::npos ? param : param.substr(eq + 1));
      }
    }
    stages.push_back(table.check(stage));
  }
  return stages;
}

}  // namespace

std::vector<StageSpec> parse_stages(const StageTable& table, const std::string& spec) {
  const std::string& field = table.field;
  if (ends_with(spec, ".yaml") || ends_with(spec, ".yml")) {
    if (std::filesystem::is_directory(spec))
      throw std::invalid_argument(field + ": '" + spec + "' is a folder, not a YAML file");
    const YAML::Node root = load_yaml_file(spec, field);
    if (!root.IsMap())
      throw std::invalid_argument(field + ": YAML file '" + spec +
                                  "' must be a map with a '" + field + "' string or a 'stages' list, not a " +
                                  (root.IsScalar() ? "scalar" : root.IsSequence() ? "list" : "null document"));
    for (const auto& kv : root) {  // a misspelt key would otherwise leave a stage at its default
      const std::string key = kv.first.Scalar();
      if (key != field && key != "stages")
        throw std::invalid_argument(field + ": YAML file '" + spec + "': unknown key '" + key + "' (allowed: " + field +
                                    ", stages)");
    }
    if (root[field] && root["stages"])
      throw std::invalid_argument(field + ": YAML file '" + spec + "' has both '" + field +
                                  "' and 'stages'; give one of them");
    if (root[field]) return parse_stages_yaml(table, root[field]);
    if (root["stages"]) return parse_stages_yaml(table, root["stages"]);
    throw std::invalid_argument(field + ": YAML file '" + spec + "' needs a '" + field + "' string or a 'stages' list");
  }
  return parse_spec_string(table, spec);
}

std::vector<StageSpec> parse_stages_yaml(const StageTable& table, const YAML::Node& node) {
  const std::string& field = table.field;
  if (node.IsScalar()) return parse_spec_string(table, node.as<std::string>());
  if (!node.IsSequence())
    throw std::invalid_argument(field + ": expected a spec string or a list of stages");
  std::vector<StageSpec> stages;
  for (const auto& item : node) {
    if (!item.IsMap() || !item["stage"])
      throw std::invalid_argument(field + ": each stage needs a 'stage' name, e.g. {stage: " +
                                  table.example + "}");
    if (!item["stage"].IsScalar())
      throw std::invalid_argument(field + ": a stage's 'stage' must be a name such as " + table.example +
                                  ", got " + YAML::Dump(item["stage"]) + " (allowed: " + table.allowed_names() + ")");
    StageSpec stage;
    stage.name = item["stage"].as<std::string>();
    check_not_none(table, stage.name, stage.name);
    for (const auto& kv : item) {
      const std::string key = kv.first.as<std::string>();
      if (key == "stage") continue;
      if (!kv.second.IsScalar())
        throw std::invalid_argument(field + ": " + stage.name + ":" + key + " must be a number, got " +
                                    YAML::Dump(kv.second));
      stage.params[key] = parse_number(table, stage.name, key, kv.second.as<std::string>());
    }
    stages.push_back(table.check(stage));
  }
  return stages;
}

std::string resolved_stages(const StageTable& table, const std::string& spec) {
  std::string text;
  for (const auto& stage : parse_stages(table, spec)) text += (text.empty() ? "" : "+") + table.make(stage)->spec();
  return text.empty() ? table.none : text;
}

std::vector<StageSpec> parse_variant(const std::string& spec) { return parse_stages(degradation_table(), spec); }
std::vector<StageSpec> parse_variant_yaml(const YAML::Node& node) {
  return parse_stages_yaml(degradation_table(), node);
}
std::string resolved_variant(const std::string& spec) { return resolved_stages(degradation_table(), spec); }

DegradationChain::DegradationChain(const std::vector<StageSpec>& stages, const ObservationLayout& input_layout,
                                   std::uint64_t run_seed, const std::string& role, const StageTable& table)
    : table_(&table), input_layout_(input_layout), output_layout_(input_layout) {
  for (const auto& spec : stages) {
    stages_.push_back(table.make(spec));
    try {
      output_layout_ = stages_.back()->configure(output_layout_);
    } catch (const std::invalid_argument& e) {  // a layout the stage cannot take
      throw std::invalid_argument(table.field + ": " + e.what());
    }
  }
  buffers_.resize(stages_.size());
  seed(run_seed, role);
}

void DegradationChain::seed(std::uint64_t run_seed, const std::string& role) {
  for (std::size_t i = 0; i < stages_.size(); ++i)
    stages_[i]->seed(derive_seed(run_seed, stage_stream(role, table_->stream, i, stages_[i]->name())));
}

void DegradationChain::save_state(StateWriter& out) const {
  out.put<std::uint64_t>(stages_.size());
  for (const auto& stage : stages_) {
    out.put_string(stage->random_stream().save_state());
    stage->save_episode(out);
  }
}

void DegradationChain::load_state(StateReader& in, const std::string& what) {
  if (in.get<std::uint64_t>() != stages_.size()) in.fail("of another " + what);
  for (auto& stage : stages_) {
    stage->random_stream().load_state(in.get_string());
    stage->load_episode(in);
  }
}

void DegradationChain::begin_episode() {
  for (auto& stage : stages_) stage->begin_episode();
}

const std::vector<double>& DegradationChain::apply(const std::vector<double>& observation) {
  const std::vector<double>* current = &observation;
  for (std::size_t i = 0; i < stages_.size(); ++i) {
    stages_[i]->apply(*current, buffers_[i]);
    current = &buffers_[i];
  }
  return *current;
}

std::string DegradationChain::spec() const {
  if (stages_.empty()) return table_->none;
  std::string text;
  for (const auto& stage : stages_) text += (text.empty() ? "" : "+") + stage->spec();
  return text;
}

}  // namespace degradation
}  // namespace pomdp_rl
