#include "pomdp_rl/learning/named_state.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/learning/parameters.h"

namespace pomdp_rl {
namespace learning {
namespace {

std::invalid_argument missing(const std::string& path, const std::string& name) {
  return std::invalid_argument("checkpoint: " + path + " has no '" + name + "' (a checkpoint of another format)");
}

}  // namespace

void save_named_tensors(const std::vector<std::pair<std::string, torch::Tensor>>& tensors, const std::string& path) {
  torch::serialize::OutputArchive archive;
  for (const auto& [name, tensor] : tensors) archive.write(name, tensor);
  save_archive(archive, path);
}

NamedTensors::NamedTensors(const std::string& path) : path_(path) {
  try {
    archive_.load_from(path);
  } catch (const c10::Error&) {
    throw std::invalid_argument("checkpoint: cannot read " + path);
  }
}

torch::Tensor NamedTensors::get(const std::string& name) {
  torch::Tensor value;
  if (!archive_.try_read(name, value)) throw missing(path_, name);
  return value;
}

void save_named_values(const std::map<std::string, std::string>& values, const std::string& path) {
  YAML::Node node(YAML::NodeType::Map);
  for (const auto& [name, value] : values) node[name] = value;
  write_file(path, YAML::Dump(node) + "\n");
}

std::map<std::string, std::string> load_named_values(const std::string& path, const std::vector<std::string>& names) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("checkpoint: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  YAML::Node node;
  try {
    node = YAML::Load(text.str());
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("checkpoint: cannot read " + path + ": " + e.what());
  }
  std::map<std::string, std::string> values;
  for (const auto& name : names) {
    if (!node.IsMap() || !node[name]) throw missing(path, name);
    values[name] = node[name].as<std::string>();
  }
  return values;
}

}  // namespace learning
}  // namespace pomdp_rl
