// A thinned record of what a run saw while it trained, for the coverage analyses (the paper's
// Figs. 7-8): at every `every`-th training step (steps 0, every, 2 every, ...), the true
// observation, the observation the agent saw, the action it took and the original reward that
// action earned, as float32.
//
// Files in the results folder:
//   record.yaml    every, the columns in order, the dtype and the row size
//   record.f32.gz  rows of float32 (little-endian, as this machine writes them), row after
//                  row, as gzip members appended one per checkpoint (gzip readers read them as
//                  one stream: numpy.frombuffer(gzip.open(path).read(), "<f4"))
// Rows are held in memory between checkpoints. A checkpoint appends them and records the file's
// size; a resumed run cuts the file back to that size, so the record of a killed and resumed run
// is the record of the run never interrupted.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <cstdint>
#include <string>
#include <vector>

#include "pomdp_rl/tasks/task.h"

namespace pomdp_rl {
namespace training {

class TrainingRecord {
 public:
  static constexpr const char* kDataFile = "record.f32.gz";
  static constexpr const char* kHeaderFile = "record.yaml";

  // The columns of a row: step, episode_step, true/<entry> (obs_dim), seen/<entry> (the agent's
  // observation), action/<i> (act_dim), reward.
  static std::vector<std::string> columns(const TaskSpec& task, const ObservationLayout& seen);

  // The bytes of the rows a run of `steps` steps records before compression (an upper bound of
  // the file's size: float noise hardly compresses).
  static std::uint64_t raw_bytes(long steps, long every, std::size_t columns);

  // For a new run: writes record.yaml and an empty record.f32.gz in `folder`. For a resumed
  // one: checks record.yaml and cuts record.f32.gz back to `resume_size`, the size its
  // checkpoint recorded (a shorter file is refused, naming it). Throws std::invalid_argument.
  TrainingRecord(const std::string& folder, long every, const std::vector<std::string>& columns);
  void resume(std::uint64_t size);

  bool due(long step) const { return step % every_ == 0; }
  // Adds the row of `step` (the caller asks only when due()).
  void add(long step, int episode_step, const std::vector<double>& true_observation,
           const std::vector<double>& seen_observation, const std::vector<double>& action, double reward);
  // Appends the rows added since the last call as one gzip member; returns the file's size.
  // Throws std::runtime_error naming the file when the write fails (a full disk included).
  std::uint64_t flush();

 private:
  std::string path_;
  long every_;
  std::size_t width_;       // columns per row
  std::vector<float> rows_;  // (rows x width_) not yet written
};

}  // namespace training
}  // namespace pomdp_rl
