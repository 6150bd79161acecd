// Agent-side observers: what an engineer puts between a noisy or incomplete sensor and a policy
// (a stack of the last observations, finite differences, a filter, the last good value). They
// are stages of a table of their own (observer_table(): the option "observer", none "none"),
// with the stages' spec grammar ("hold+fd+stack:3", chain.h) and chain. An observer sees only
// what the agent sees (the degraded observation and its layout), never the true one, is reset
// at each episode, and keeps its episode in checkpoints. Equations: docs/observers.md.
//
// A new observer is a class and a row of observer_table(), both in observers.cpp.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <string>
#include <vector>

#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/degradation/stages.h"

namespace pomdp_rl {
namespace degradation {

// Every observer, in the order of the docs and --describe.
const StageTable& observer_table();
const std::vector<StageType>& observer_types();

// parse_stages / resolved_stages of observer_table(): "none", or observers joined by '+'.
std::vector<StageSpec> parse_observer(const std::string& spec);
std::string resolved_observer(const std::string& spec);

}  // namespace degradation
}  // namespace pomdp_rl
