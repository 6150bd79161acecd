#include "pomdp_rl/robot/ghost.h"

#include <stdexcept>

namespace pomdp_rl {
namespace robot {

ObservationGhost::ObservationGhost(const TaskConfig& task) : task_(make_task(task)) {
  const mjModel* m = task_->model();
  data_.reset(mj_makeData(m));
  if (!data_) throw std::runtime_error("MuJoCo could not allocate the ghost's data");
  // The task observes qpos[nq - P:] as its P position entries, in order (mujoco_task.h).
  std::vector<std::string> positions;
  for (const ObservationEntry& e : task_->spec().observation_layout)
    if (e.kind == EntryKind::kPosition) positions.push_back(e.name);
  const int first = m->nq - static_cast<int>(positions.size());
  for (int i = 0; i < first; ++i) unobserved_.push_back(i);
  for (std::size_t k = 0; k < positions.size(); ++k) coordinates_.emplace_back(positions[k], first + static_cast<int>(k));
  qpos_.assign(m->nq, 0.0);
}

const mjData& ObservationGhost::pose(const ObservationLayout& layout, const std::vector<double>& observation,
                                     const double* true_qpos) {
  if (observation.size() != layout.size())
    throw std::invalid_argument("ghost: the observation has " + std::to_string(observation.size()) +
                                " values for a layout of " + std::to_string(layout.size()) + " entries");
  if (layout.size() != mapped_layout_.size() || !layout_mismatch(mapped_layout_, layout).empty()) {
    std::vector<int> index(layout.size(), -1);
    for (std::size_t i = 0; i < layout.size(); ++i) {
      if (layout[i].kind != EntryKind::kPosition) continue;
      for (const auto& c : coordinates_)
        if (c.first == layout[i].name) index[i] = c.second;
      if (index[i] < 0) {
        std::string known;
        for (const auto& c : coordinates_) known += (known.empty() ? "" : ", ") + c.first;
        throw std::invalid_argument("ghost: position entry " + std::to_string(i) + " '" + layout[i].name +
                                    "' is no coordinate of " + spec().name + " (its position entries: " + known + ")");
      }
    }
    index_ = index;
    mapped_layout_ = layout;
  }
  std::fill(qpos_.begin(), qpos_.end(), 0.0);
  for (int i : unobserved_) qpos_[i] = true_qpos[i];
  for (std::size_t i = 0; i < index_.size(); ++i)
    if (index_[i] >= 0) qpos_[index_[i]] = observation[i];
  const mjModel* m = task_->model();
  std::copy(qpos_.begin(), qpos_.end(), data_->qpos);
  mj_kinematics(m, data_.get());
  return *data_;
}

}  // namespace robot
}  // namespace pomdp_rl
