#include "pomdp_rl/base/text.h"

namespace pomdp_rl {
namespace base {

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
  std::string text;
  for (std::size_t i = 0; i < items.size(); ++i) text += (i == 0 ? "" : separator) + items[i];
  return text;
}

}  // namespace base
}  // namespace pomdp_rl
