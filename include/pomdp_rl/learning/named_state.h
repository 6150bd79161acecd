// Checkpoint pieces stored by name rather than by position: tensors in one torch archive, and
// values (random streams, counters) in a YAML map. Reading a name the file lacks, as a file of
// another format does, throws std::invalid_argument naming the file and the name.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <torch/torch.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace pomdp_rl {
namespace learning {

void save_named_tensors(const std::vector<std::pair<std::string, torch::Tensor>>& tensors, const std::string& path);

class NamedTensors {
 public:
  explicit NamedTensors(const std::string& path);
  torch::Tensor get(const std::string& name);

 private:
  std::string path_;
  torch::serialize::InputArchive archive_;
};

void save_named_values(const std::map<std::string, std::string>& values, const std::string& path);
// The values of `names`, each of which the file must hold.
std::map<std::string, std::string> load_named_values(const std::string& path, const std::vector<std::string>& names);

}  // namespace learning
}  // namespace pomdp_rl
