#include "pomdp_rl/base/state_io.h"

#include <fstream>
#include <sstream>

namespace pomdp_rl {
namespace base {

std::string load_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("checkpoint: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace base
}  // namespace pomdp_rl
