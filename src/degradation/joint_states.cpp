#include "pomdp_rl/degradation/joint_states.h"
#include "pomdp_rl/base/text.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

namespace pomdp_rl {
namespace degradation {
namespace {

const char* const kArrayNames[3] = {"position", "velocity", "effort"};
const char* const kEntrySuffix[3] = {".pos", ".vel", ".effort"};
const EntryKind kArrayKinds[3] = {EntryKind::kPosition, EntryKind::kVelocity, EntryKind::kOther};

const std::vector<double>& array_of(const JointArrays& j, int a) {
  return a == 0 ? j.position : a == 1 ? j.velocity : j.effort;
}
std::vector<double>& array_of(JointArrays& j, int a) { return a == 0 ? j.position : a == 1 ? j.velocity : j.effort; }

}  // namespace

void check_joint_arrays(const JointArrays& joints) {
  for (int a = 0; a < 3; ++a) {
    const std::size_t n = array_of(joints, a).size();
    if (n != 0 && n != joints.name.size())
      throw std::invalid_argument("joint state: " + std::string(kArrayNames[a]) + " has " + std::to_string(n) +
                                  " values but name has " + std::to_string(joints.name.size()) + " joints");
  }
}

JointArraySelection parse_joint_arrays(const std::string& text) {
  JointArraySelection s{false, false, false};
  std::stringstream in(text);
  std::string item;
  bool any = false;
  while (std::getline(in, item, ',')) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (item == "position") s.position = true;
    else if (item == "velocity") s.velocity = true;
    else if (item == "effort") s.effort = true;
    else
      throw std::invalid_argument("arrays: unknown array '" + item +
                                  "' (allowed: position, velocity, effort, comma-separated)");
    any = true;
  }
  if (!any) throw std::invalid_argument("arrays: empty (allowed: position, velocity, effort, comma-separated)");
  return s;
}

JointStateStage::JointStateStage(std::unique_ptr<DegradationStage> stage, JointArraySelection arrays)
    : stage_(std::move(stage)), arrays_(arrays) {}

void JointStateStage::apply(const JointArrays& in, JointArrays& out) {
  check_joint_arrays(in);
  const bool selected[3] = {arrays_.position, arrays_.velocity, arrays_.effort};
  if (!configured_) {
    names_ = in.name;
    for (int a = 0; a < 3; ++a) {
      present_[a] = selected[a] && !array_of(in, a).empty();
      if (!present_[a]) continue;
      for (const auto& joint : names_) input_layout_.push_back({joint + kEntrySuffix[a], kArrayKinds[a]});
    }
    output_layout_ = stage_->configure(input_layout_);
    stage_->begin_episode();
    configured_ = true;
  } else {
    if (in.name != names_)
      throw std::invalid_argument("joint state: the names changed from [" + joined(names_) + "] to [" +
                                  joined(in.name) + "]; a stage keeps the layout of its first message");
    for (int a = 0; a < 3; ++a)
      if (selected[a] && present_[a] != !array_of(in, a).empty())
        throw std::invalid_argument("joint state: " + std::string(kArrayNames[a]) + " is " +
                                    (present_[a] ? "empty" : "present") + " where the first message had it " +
                                    (present_[a] ? "present" : "empty"));
  }
  entries_.clear();
  for (int a = 0; a < 3; ++a)
    if (present_[a]) entries_.insert(entries_.end(), array_of(in, a).begin(), array_of(in, a).end());
  stage_->apply(entries_, degraded_);

  // The output entries keep the input's order, so each array's entries are contiguous there;
  // RV has dropped the velocity entries, so that array comes back empty.
  out.name = in.name;
  std::size_t next = 0;
  for (int a = 0; a < 3; ++a) {
    std::vector<double>& target = array_of(out, a);
    if (!present_[a]) {
      target = array_of(in, a);  // not selected, or absent: passes unchanged
      continue;
    }
    const std::size_t n = next < output_layout_.size() && output_layout_[next].kind == kArrayKinds[a] ? names_.size() : 0;
    target.assign(degraded_.begin() + next, degraded_.begin() + next + n);
    next += n;
  }
}

}  // namespace degradation
}  // namespace pomdp_rl
