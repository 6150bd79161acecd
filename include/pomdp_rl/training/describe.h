// What the train tool knows, as JSON (train --describe): the registries of tasks, degradation
// stages and algorithms, every option with its type, the algorithms it applies to and each
// algorithm's defaults, and the reward forms. The Python tools (sweep, report, diagnose) and the
// docs' tests read names and defaults from it instead of keeping copies of their own.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <ostream>
#include <string>
#include <vector>

namespace pomdp_rl {
namespace training {

// `flags`: the options that have a command-line flag of their own (--task, ...).
void write_description(std::ostream& out, const std::vector<std::string>& flags);

}  // namespace training
}  // namespace pomdp_rl
