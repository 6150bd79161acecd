#include "pomdp_rl/degradation/chain.h"

#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/yaml_file.h"

#include <yaml-cpp/yaml.h>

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

double parse_number(const std::string& field, const std::string& text) {
  // As every number the tools read (base/strict_number.h): no hex, padding, inf or nan.
  if (const auto value = strict_real(text)) return *value;
  throw std::invalid_argument("variant: " + field + " must be a finite decimal number, got '" + text + "'");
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

std::vector<StageSpec> parse_spec_string(const std::string& spec) {
  std::vector<StageSpec> stages;
  if (spec == "mdp") return stages;
  if (spec.empty())
    throw std::invalid_argument("variant: empty (allowed: " + allowed_stage_names() +
                                ", stages joined by '+')");
  for (const std::string& part : split(spec, '+')) {
    if (part.empty())
      throw std::invalid_argument("variant: '" + spec + "' has an empty stage (allowed: " +
                                  allowed_stage_names() + ", joined by '+')");
    StageSpec stage;
    const auto colon = part.find(':');
    stage.name = part.substr(0, colon);
    if (colon != std::string::npos) {
      if (colon + 1 == part.size())
        throw std::invalid_argument("variant: expected key=value after ':' in '" + part + "'");
      for (const std::string& param : split(part.substr(colon + 1), ',')) {
        const auto eq = param.find('=');
        if (eq == std::string::npos)
          throw std::invalid_argument("variant: expected key=value in '" + part + "', got '" +
                                      param + "'");
        const std::string key = param.substr(0, eq);
        if (stage.params.count(key))
          throw std::invalid_argument("variant: " + stage.name + ":" + key + " is given twice in '" + part +
                                      "'; give each parameter once");
        stage.params[key] = parse_number(stage.name + ":" + key, param.substr(eq + 1));
      }
    }
    stages.push_back(check_stage_spec(stage));
  }
  return stages;
}

}  // namespace

std::vector<StageSpec> parse_variant(const std::string& spec) {
  if (ends_with(spec, ".yaml") || ends_with(spec, ".yml")) {
    if (std::filesystem::is_directory(spec))
      throw std::invalid_argument("variant: '" + spec + "' is a folder, not a YAML file");
    const YAML::Node root = load_yaml_file(spec, "variant");
    if (!root.IsMap())
      throw std::invalid_argument("variant: YAML file '" + spec +
                                  "' must be a map with a 'variant' string or a 'stages' list, not a " +
                                  (root.IsScalar() ? "scalar" : root.IsSequence() ? "list" : "null document"));
    for (const auto& kv : root) {  // a misspelt key would otherwise leave a stage at its default
      const std::string key = kv.first.Scalar();
      if (key != "variant" && key != "stages")
        throw std::invalid_argument("variant: YAML file '" + spec + "': unknown key '" + key +
                                    "' (allowed: variant, stages)");
    }
    if (root["variant"] && root["stages"])
      throw std::invalid_argument("variant: YAML file '" + spec +
                                  "' has both 'variant' and 'stages'; give one of them");
    if (root["variant"]) return parse_variant_yaml(root["variant"]);
    if (root["stages"]) return parse_variant_yaml(root["stages"]);
    throw std::invalid_argument("variant: YAML file '" + spec +
                                "' needs a 'variant' string or a 'stages' list");
  }
  return parse_spec_string(spec);
}

std::vector<StageSpec> parse_variant_yaml(const YAML::Node& node) {
  if (node.IsScalar()) return parse_spec_string(node.as<std::string>());
  if (!node.IsSequence())
    throw std::invalid_argument("variant: expected a spec string or a list of stages");
  std::vector<StageSpec> stages;
  for (const auto& item : node) {
    if (!item.IsMap() || !item["stage"])
      throw std::invalid_argument("variant: each stage needs a 'stage' name, e.g. {stage: rn}");
    if (!item["stage"].IsScalar())
      throw std::invalid_argument("variant: a stage's 'stage' must be a name such as rn, got " +
                                  YAML::Dump(item["stage"]) + " (allowed: " + allowed_stage_names() + ")");
    StageSpec stage;
    stage.name = item["stage"].as<std::string>();
    for (const auto& kv : item) {
      const std::string key = kv.first.as<std::string>();
      if (key == "stage") continue;
      if (!kv.second.IsScalar())
        throw std::invalid_argument("variant: " + stage.name + ":" + key + " must be a number, got " +
                                    YAML::Dump(kv.second));
      stage.params[key] = parse_number(stage.name + ":" + key, kv.second.as<std::string>());
    }
    stages.push_back(check_stage_spec(stage));
  }
  return stages;
}

std::string resolved_variant(const std::string& spec) {
  std::string text;
  for (const auto& stage : parse_variant(spec)) text += (text.empty() ? "" : "+") + make_stage(stage)->spec();
  return text.empty() ? "mdp" : text;
}

DegradationChain::DegradationChain(const std::vector<StageSpec>& stages,
                                   const ObservationLayout& input_layout, std::uint64_t run_seed,
                                   const std::string& role)
    : input_layout_(input_layout), output_layout_(input_layout) {
  for (const auto& spec : stages) {
    stages_.push_back(make_stage(spec));
    output_layout_ = stages_.back()->configure(output_layout_);
  }
  buffers_.resize(stages_.size());
  seed(run_seed, role);
}

void DegradationChain::seed(std::uint64_t run_seed, const std::string& role) {
  for (std::size_t i = 0; i < stages_.size(); ++i)
    stages_[i]->seed(derive_seed(run_seed, degradation_stream(role, i, stages_[i]->name())));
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
  if (stages_.empty()) return "mdp";
  std::string text;
  for (const auto& stage : stages_) text += (text.empty() ? "" : "+") + stage->spec();
  return text;
}

}  // namespace degradation
}  // namespace pomdp_rl
