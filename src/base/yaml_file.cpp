#include "pomdp_rl/base/yaml_file.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>

namespace pomdp_rl {
namespace base {
namespace {

std::string line_of(const YAML::Mark& mark) { return mark.is_null() ? "?" : std::to_string(mark.line + 1); }

YAML::Node parse(const std::string& text, const std::string& where) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw std::invalid_argument(where + ": not valid YAML at line " + line_of(e.mark) + ": " + e.msg);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(where + ": not valid YAML: " + e.what());
  }
  check_unique_keys(node, where);
  return node;
}

}  // namespace

void check_unique_keys(const YAML::Node& node, const std::string& where) {
  if (node.IsMap()) {
    std::map<std::string, YAML::Mark> seen;
    for (const auto& kv : node) {
      // A key is a name: a list or map as a key ("? [a, b]") is no option of any file the tools read.
      if (!kv.first.IsScalar())
        throw std::invalid_argument(where + ": line " + line_of(kv.first.Mark()) + " has a key that is not a name (" +
                                    YAML::Dump(kv.first) + "); every key is a plain name");
      const std::string key = kv.first.Scalar();
      const auto [it, first] = seen.emplace(key, kv.first.Mark());
      if (!first)
        throw std::invalid_argument(where + ": key '" + key + "' is given twice (lines " + line_of(it->second) +
                                    " and " + line_of(kv.first.Mark()) + "); give each key once");
      check_unique_keys(kv.second, where);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) check_unique_keys(item, where);
  }
}

YAML::Node load_yaml_file(const std::string& path, const std::string& field) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (fs::is_directory(path, error)) throw std::invalid_argument(field + ": " + path + " is a folder, not a YAML file");
  if (!fs::is_regular_file(path, error))
    throw std::invalid_argument(field + ": " + path + (fs::exists(path, error) ? " is not a regular file" : " not found"));
  std::string text;
  try {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::invalid_argument(field + ": cannot read " + path);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::ios_base::failure&) {
    throw std::invalid_argument(field + ": cannot read " + path);
  }
  return parse(text, field + ": " + path);
}

YAML::Node load_yaml_text(const std::string& text, const std::string& where) { return parse(text, where); }

}  // namespace base
}  // namespace pomdp_rl
