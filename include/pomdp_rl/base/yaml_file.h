// Reading the YAML a user gives (a --config file, a variant file, a --set value): a file that
// does not parse, or a map that gives a key twice, is refused naming the field, the file and the
// line. (yaml-cpp keeps both entries of a repeated key and answers a lookup with the first, so
// a loop over the map lets the last one win: a typo'd copy would change a run without a word.)
#pragma once

#include "pomdp_rl/base/layers.h"

#include <yaml-cpp/yaml.h>

#include <string>

namespace pomdp_rl {
namespace base {

// The file at `path`; throws std::invalid_argument "FIELD: PATH: ..." when it cannot be read,
// does not parse, repeats a key in any of its maps, or has a key that is not a plain name.
YAML::Node load_yaml_file(const std::string& path, const std::string& field);
// The same for text (`where` names it in messages, e.g. "--set hidden").
YAML::Node load_yaml_text(const std::string& text, const std::string& where);
// Throws std::invalid_argument "WHERE: key 'K' is given twice (lines A and B)" for the first key
// any map under `node` repeats, or a key that is a list or a map.
void check_unique_keys(const YAML::Node& node, const std::string& where);

}  // namespace base
}  // namespace pomdp_rl
