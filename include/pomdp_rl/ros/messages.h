// Conversions between the core's types and the package's messages, shared by every node.
#pragma once

#include <string>
#include <vector>

#include "pomdp_rl/Observation.h"
#include "pomdp_rl/environment/environment.h"
#include "pomdp_rl/tasks/task.h"

namespace pomdp_rl {
namespace ros_graph {

// Writes `layout` into the message's entry_names and entry_kinds.
void set_layout(const base::ObservationLayout& layout, Observation& message);
// The layout carried by (names, kinds); throws std::invalid_argument on unequal lengths or an
// unknown kind.
base::ObservationLayout layout_of(const std::vector<std::string>& names, const std::vector<std::uint8_t>& kinds);
// Empty when `got` equals `expected`, else what differs, for an error message.
using base::layout_mismatch;

// An Observation's step fields and a Transition's, one way and the other: the episode, the step,
// the rewards and the episode's end (terminated, truncated, unstable). The vector, the layout,
// the header and the role are the caller's.
void set_step_fields(const environment::Transition& from, Observation& to);
void take_step_fields(const Observation& from, environment::Transition& to);
// Everything of `from` but the vector and its layout, for a node that transforms the vector.
void copy_all_but_the_vector(const Observation& from, Observation& to);

// A duration in seconds for messages: "60 s", "0.5 s".
std::string seconds_text(double seconds);

using environment::role_of;

}  // namespace ros_graph
}  // namespace pomdp_rl
