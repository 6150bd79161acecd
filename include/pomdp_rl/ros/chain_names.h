// The node names degradation_chain gives its stages, relative to its namespace: stage i of a
// variant is <group>stage_<i>_<name> (stage_<i> for the pass-through). The agent names the last
// one as agent/observation's only publisher (observation_publisher:=degradation_chain).
#pragma once

#include <string>

namespace pomdp_rl {
namespace ros_graph {

inline std::string chain_group(bool joint_states) { return joint_states ? "joint_state_degradation/" : "degradation/"; }

inline std::string chain_stage_name(std::size_t index, const std::string& stage, bool joint_states = false) {
  return chain_group(joint_states) + "stage_" + std::to_string(index) + (stage == "mdp" ? "" : "_" + stage);
}

}  // namespace ros_graph
}  // namespace pomdp_rl
