// The layout of an observation vector: each entry's name and the physical quantity it measures.
// Messages carry it, so that a degradation stage never needs to know the task.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <string>
#include <vector>

namespace pomdp_rl {
namespace base {

// What physical quantity an observation entry measures. Degradation stages select entries
// by kind (velocity removal keeps the positions), so they never need to know the task.
enum class EntryKind { kPosition, kVelocity, kOther };

std::string to_string(EntryKind kind);  // "position", "velocity", "other"

struct ObservationEntry {
  std::string name;  // e.g. "thigh_joint.pos", "root.qw", "rootx.vel"
  EntryKind kind;
};

using ObservationLayout = std::vector<ObservationEntry>;

// Empty when `got` equals `expected`, else what differs (the first entry), for an error message.
std::string layout_mismatch(const ObservationLayout& expected, const ObservationLayout& got);

}  // namespace base
}  // namespace pomdp_rl
