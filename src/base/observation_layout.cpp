#include "pomdp_rl/base/observation_layout.h"

namespace pomdp_rl {
namespace base {

std::string to_string(EntryKind kind) {
  switch (kind) {
    case EntryKind::kPosition: return "position";
    case EntryKind::kVelocity: return "velocity";
    default: return "other";
  }
}

std::string layout_mismatch(const ObservationLayout& expected, const ObservationLayout& got) {
  if (expected.size() != got.size())
    return std::to_string(got.size()) + " entries where " + std::to_string(expected.size()) + " were expected";
  for (std::size_t i = 0; i < expected.size(); ++i)
    if (expected[i].name != got[i].name || expected[i].kind != got[i].kind)
      return "entry " + std::to_string(i) + " is " + got[i].name + " (" + to_string(got[i].kind) + ") where " +
             expected[i].name + " (" + to_string(expected[i].kind) + ") was expected";
  return "";
}

}  // namespace base
}  // namespace pomdp_rl
