// The results folder of one run, the only writer of its files (docs/training.md, "Results
// folder"): the lock (.lock), config.yaml, progress.csv and episodes.csv, the training record,
// the checkpoint's atomic swap and its recovery after a kill, and COMPLETE. The trainer decides
// what goes in; this unit decides how it is written so that a kill at any moment leaves a folder
// that resumes exactly.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "pomdp_rl/training/training_record.h"

namespace pomdp_rl {
namespace training {

// An exclusive lock on a results folder (flock on its .lock file, which holds the writer's PID),
// held while a run writes there: a second writer is refused, naming the holder. The kernel
// releases it when the process ends, however it ends.
class FolderLock {
 public:
  // Throws std::invalid_argument naming "out" and the holder's PID when another process holds it.
  explicit FolderLock(const std::string& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// A CSV file whose header and rows come from one column list: a row of another width is a bug.
class CsvTable {
 public:
  CsvTable(std::string path, std::vector<std::string> columns) : path_(std::move(path)), columns_(std::move(columns)) {}
  // A new file with the header only, or (resume) the existing one opened for appending.
  void open(bool resume);
  // A value as the row shows it: as an ostream writes it (a double with 6 significant digits,
  // nan; a bool as 0 or 1).
  template <typename T>
  static std::string field(const T& value) {
    std::ostringstream text;
    text << value;
    return text.str();
  }
  // Appends one row; throws std::logic_error when its width is not the header's.
  void append(const std::vector<std::string>& fields);
  void flush();
  // Keeps the header and the whole rows whose first column (a step) is at most `step`; a row
  // cut off by a kill (no newline, or fewer columns than the header) goes too.
  void truncate(long step);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::ofstream file_;
};

class RunFolder {
 public:
  // The columns of progress.csv around the agent's metric names, and of episodes.csv.
  static std::vector<std::string> progress_columns(const std::vector<std::string>& metric_names);
  static std::vector<std::string> episode_columns();

  // A new run: `path` must not hold one; creates it, takes its lock and writes config.yaml (the
  // run's options, `config`) and the tables' headers. Resuming: `path` must hold a run of the
  // same config (every key compared; a key its config.yaml lacks passes when `config` has it at
  // its value in `defaults`: an option added since the run was written); takes its lock. Throws
  // std::invalid_argument naming "out" or the option that differs. `record_columns` is empty for
  // a run without a training record.
  RunFolder(const std::string& path, const YAML::Node& config, const YAML::Node& defaults, bool resume,
            const std::vector<std::string>& metric_names, long record_every,
            const std::vector<std::string>& record_columns);

  const std::string& path() const { return path_; }
  bool complete() const;
  CsvTable& progress() { return progress_; }
  CsvTable& episodes() { return episodes_; }
  TrainingRecord* record() { return record_.get(); }  // null without one

  // Checkpoints. begin_checkpoint() gives an empty folder to write the next checkpoint into
  // (the tables are flushed first: they hold every row up to the checkpoint that vouches for
  // them); commit_checkpoint() swaps it in for the current one, so that a kill at any moment
  // leaves one complete checkpoint, and returns its path.
  std::string begin_checkpoint();
  std::string commit_checkpoint();
  // The checkpoint to resume from ("" when the run was killed before its first one): the
  // current one, or the previous one when a kill fell between the swap's two renames. `marker`
  // is the file a checkpoint writes last: its presence marks the checkpoint complete. A checkpoint
  // folder without it is damaged, and refused (std::invalid_argument naming it), never restarted.
  std::string checkpoint_to_resume(const std::string& marker) const;
  // After a resume from the checkpoint of `step`: the rows after it go, and COMPLETE.
  void resume_at(long step, std::uint64_t record_bytes);

  void mark_complete(long step);

 private:
  std::string path_;
  std::unique_ptr<FolderLock> lock_;
  CsvTable progress_, episodes_;
  std::unique_ptr<TrainingRecord> record_;
};

}  // namespace training
}  // namespace pomdp_rl
