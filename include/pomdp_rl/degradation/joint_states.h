// Joint states (what sensor_msgs/JointState carries, without ROS), degraded: a stage run on the
// joint arrays, through the entry vector and layout that every stage already understands
// (position entries, velocity entries, effort as "other"), so RV, RN, FLK, RSM and DLY act on
// joint states exactly as on a task's observation. (A task's observation from joint states is
// robot/joint_state_observer.h.)
#pragma once

#include "pomdp_rl/base/layers.h"

#include <memory>
#include <string>
#include <vector>

#include "pomdp_rl/degradation/stages.h"

namespace pomdp_rl {
namespace degradation {

// One joint state: names (n) and, each either empty or of n values, the arrays.
struct JointArrays {
  std::vector<std::string> name;
  std::vector<double> position, velocity, effort;
};

// Throws std::invalid_argument naming the array and both counts when a non-empty array's length
// differs from the number of names.
void check_joint_arrays(const JointArrays& joints);

// The arrays a stage acts on; the others pass unchanged.
struct JointArraySelection {
  bool position = true, velocity = true, effort = true;
};
// "position,velocity,effort" (any non-empty subset, comma-separated); throws std::invalid_argument
// naming "arrays" and the allowed names.
JointArraySelection parse_joint_arrays(const std::string& text);

// A degradation stage on joint states. The first message fixes the layout (the names and which
// selected arrays are present), as a task's observation layout is fixed; the stage's episode
// begins there. Entries are position[0..n), velocity[0..n), effort[0..n) of the present selected
// arrays, named "<joint>.pos", "<joint>.vel", "<joint>.effort", of kind position, velocity and
// other; the stage's output entries go back to their arrays by kind, so RV empties `velocity`.
class JointStateStage {
 public:
  JointStateStage(std::unique_ptr<DegradationStage> stage, JointArraySelection arrays);

  // Writes the degraded `in` to `out` (names copied). Throws std::invalid_argument, leaving the
  // stage untouched, when an array's length disagrees with the names or when the names or the
  // present arrays differ from the first message's.
  void apply(const JointArrays& in, JointArrays& out);

  DegradationStage& stage() { return *stage_; }
  const ObservationLayout& input_layout() const { return input_layout_; }  // empty before the first message

 private:
  std::unique_ptr<DegradationStage> stage_;
  JointArraySelection arrays_;
  bool configured_ = false;
  std::vector<std::string> names_;  // (n) of the first message
  bool present_[3] = {false, false, false};  // position, velocity, effort among the selected
  ObservationLayout input_layout_, output_layout_;
  std::vector<double> entries_, degraded_;  // (entries) scratch
};

}  // namespace degradation
}  // namespace pomdp_rl
