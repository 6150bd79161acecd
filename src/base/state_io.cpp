#include "pomdp_rl/base/state_io.h"

#include <fstream>
#include <sstream>

namespace pomdp_rl {
namespace base {

void save_text(const std::string& text, const std::string& path) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::string load_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("checkpoint: cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace base
}  // namespace pomdp_rl
