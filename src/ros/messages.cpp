#include "pomdp_rl/ros/messages.h"

#include <cstdio>
#include <stdexcept>

namespace pomdp_rl {
namespace ros_graph {
namespace {

std::uint8_t kind_code(base::EntryKind kind) {
  switch (kind) {
    case base::EntryKind::kPosition: return Observation::POSITION;
    case base::EntryKind::kVelocity: return Observation::VELOCITY;
    default: return Observation::OTHER;
  }
}

}  // namespace

void set_layout(const base::ObservationLayout& layout, Observation& message) {
  message.entry_names.resize(layout.size());
  message.entry_kinds.resize(layout.size());
  for (std::size_t i = 0; i < layout.size(); ++i) {
    message.entry_names[i] = layout[i].name;
    message.entry_kinds[i] = kind_code(layout[i].kind);
  }
}

base::ObservationLayout layout_of(const std::vector<std::string>& names, const std::vector<std::uint8_t>& kinds) {
  if (names.size() != kinds.size())
    throw std::invalid_argument("layout: " + std::to_string(names.size()) + " entry_names but " +
                                std::to_string(kinds.size()) + " entry_kinds");
  base::ObservationLayout layout(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    layout[i].name = names[i];
    switch (kinds[i]) {
      case Observation::POSITION: layout[i].kind = base::EntryKind::kPosition; break;
      case Observation::VELOCITY: layout[i].kind = base::EntryKind::kVelocity; break;
      case Observation::OTHER: layout[i].kind = base::EntryKind::kOther; break;
      default:
        throw std::invalid_argument("layout: entry_kinds[" + std::to_string(i) + "] is " + std::to_string(kinds[i]) +
                                    "; allowed: 0 (position), 1 (velocity), 2 (other)");
    }
  }
  return layout;
}

void set_step_fields(const environment::Transition& from, Observation& to) {
  to.episode = static_cast<std::uint32_t>(from.episode);
  to.step = static_cast<std::uint32_t>(from.step);
  to.reward = from.reward;
  to.original_reward = from.original_reward;
  to.terminated = from.terminated;
  to.truncated = from.truncated;
  to.unstable = from.unstable;
}

void take_step_fields(const Observation& from, environment::Transition& to) {
  to.episode = static_cast<int>(from.episode);
  to.step = static_cast<int>(from.step);
  to.reward = from.reward;
  to.original_reward = from.original_reward;
  to.terminated = from.terminated;
  to.truncated = from.truncated;
  to.unstable = from.unstable;
}

void copy_all_but_the_vector(const Observation& from, Observation& to) {
  to.header = from.header;
  to.episode = from.episode;
  to.step = from.step;
  to.evaluation = from.evaluation;
  to.reward = from.reward;
  to.original_reward = from.original_reward;
  to.terminated = from.terminated;
  to.truncated = from.truncated;
  to.unstable = from.unstable;
}

std::string seconds_text(double seconds) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g s", seconds);
  return text;
}

}  // namespace ros_graph
}  // namespace pomdp_rl
