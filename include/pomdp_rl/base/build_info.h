// The build this program came from, so that a run folder can say which build trained it (its
// provenance.yaml) and a study can refuse runs of two builds. Written at every build by
// cmake/build_info.cmake from the source tree's git state.
#pragma once

#include "pomdp_rl/base/layers.h"

namespace pomdp_rl {
namespace base {

// The commit the sources were built from (40 hex digits), or "unknown" outside a git checkout.
const char* build_commit();
// Whether tracked files (but those under results/) differed from that commit at build time.
bool build_modified();
// What "one build" means: the commit's first 12 digits, and "+" with 8 hex digits of a hash of the
// uncommitted changes when modified. Two programs of equal ids were built from the same sources.
const char* build_id();

}  // namespace base
}  // namespace pomdp_rl
