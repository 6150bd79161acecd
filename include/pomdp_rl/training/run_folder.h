// The results folder of one run, the only writer of its files (docs/training.md, "Results
// folder"): the lock (.lock), config.yaml, progress.csv and episodes.csv, the training record,
// the checkpoint's atomic swap and its recovery after a kill, and COMPLETE. The trainer decides
// what goes in; this unit decides how it is written so that a kill at any moment leaves a folder
// that resumes exactly.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/training/training_record.h"

namespace pomdp_rl {
namespace training {

// An exclusive lock on a results folder, held while a run writes there: flock on the folder
// itself (an open descriptor, so deleting or replacing .lock admits no second writer), with the
// writer's PID in .lock for the message a second writer gets. The kernel releases it when the
// process ends, however it ends.
class FolderLock {
 public:
  // Throws std::invalid_argument naming "out" and the holder's PID when another process holds it.
  explicit FolderLock(const std::string& folder);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  // Writes this process's PID into .lock: called once the run is accepted, so that a refused
  // command leaves .lock as it was.
  void announce();
  // Throws std::runtime_error naming the folder when `folder` no longer names the locked folder
  // (deleted, moved or replaced since the lock was taken).
  void check_in_place() const;

 private:
  std::string folder_;
  int fd_ = -1;  // the folder, open
};

// A CSV file whose header and rows come from one column list: a row of another width is a bug.
// Each row reaches the file when it is appended (one checked write), so that a reader such as
// `watch` sees it at once; flush() makes the rows durable. The table keeps its size and the CRC-32
// of its bytes, which a checkpoint records: a resume verifies the table against them.
class CsvTable {
 public:
  // What a checkpoint knows of a table: its first `bytes` bytes, whose CRC-32 is `crc32`.
  struct Extent {
    std::uint64_t bytes = 0;
    std::uint32_t crc32 = 0;
  };
  CsvTable(std::string path, std::vector<std::string> columns) : path_(std::move(path)), columns_(std::move(columns)) {}
  // A new file with the header only.
  void open_new();
  // The existing file, cut back to `extent` (what the checkpoint resumed from vouches for) and
  // opened for appending; std::invalid_argument naming the table when it is missing, shorter
  // than `extent` or differs from it within `extent` (edited or replaced): never recreated.
  void open_resumed(const Extent& extent);
  // Checks the file at `path` against `extent` without changing it (train --check --resume).
  static void verify(const std::string& path, const Extent& extent);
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
  void close() { file_.close(); }  // checked: the last rows on disk, or a WriteError
  const std::string& path() const { return path_; }
  const Extent& extent() const { return extent_; }

 private:
  void write(const std::string& bytes);
  std::string path_;
  std::vector<std::string> columns_;
  base::AppendFile file_;
  Extent extent_;
};

// What a checkpoint holds: each file's size and CRC-32, written into the checkpoint last (its
// presence marks the checkpoint complete), with the CRC-32 of its own text on its last line.
// A checkpoint is swapped in only after its manifest reads back, and resumed only after every
// file was checked against it: a file missing, cut short, grown, altered or unlisted is refused by name.
class CheckpointManifest {
 public:
  static constexpr const char* kFile = "manifest.yaml";
  struct Entry {
    std::uint64_t bytes = 0;
    std::uint32_t crc32 = 0;
    bool operator==(const Entry& other) const { return bytes == other.bytes && crc32 == other.crc32; }
    bool operator!=(const Entry& other) const { return !(*this == other); }
  };
  // Lists every file of `folder`; a file that is a hard link of `previous`'s file of the same
  // name (a replay segment kept from the last checkpoint) takes its entry from `previous`'s
  // manifest instead of being read again.
  static CheckpointManifest of_folder(const std::string& folder, const std::string& previous = "",
                                      const CheckpointManifest* previous_manifest = nullptr);
  // Reads `folder`'s manifest; std::invalid_argument naming "checkpoint" and the file when it is
  // missing or damaged.
  static CheckpointManifest read(const std::string& folder);
  void write(const std::string& folder) const;
  // Every file of `folder` against this manifest: std::invalid_argument naming the first file
  // that is missing, of another size, altered or not listed.
  void verify(const std::string& folder) const;
  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::map<std::string, Entry> entries_;
};

class RunFolder {
 public:
  // The columns of progress.csv around the agent's metric names, and of episodes.csv.
  static std::vector<std::string> progress_columns(const std::vector<std::string>& metric_names);
  static std::vector<std::string> episode_columns();

  // A new run: `path` must be a new or empty folder (a sweep's train.log, or the ROS logger's
  // run.bag, may be there already),
  // never a filesystem root, a folder holding another run, a stray COMPLETE or a user's files;
  // creates it, takes its lock and writes config.yaml (the run's options, `config`),
  // provenance.yaml (`provenance`) and the tables' headers; a failure removes what it wrote.
  // Resuming: `path` must hold a run of the same config (every key compared; a key its
  // config.yaml lacks passes when `config` has it at its value in `defaults`: an option added
  // since the run was written); takes its lock; the tables are opened by resume_at(), which
  // writes `provenance` for a run killed before its own was written. Throws
  // std::invalid_argument naming "out" or the option that differs.
  // `record_columns` is empty for a run without a training record.
  RunFolder(const std::string& path, const YAML::Node& config, const YAML::Node& defaults, bool resume,
            const std::vector<std::string>& metric_names, long record_every,
            const std::vector<std::string>& record_columns, const YAML::Node& provenance,
            const std::string& task_file = "");

  // Refuses (std::invalid_argument naming "out") a folder a new run must not write in: a
  // filesystem root, a dangling link, a file, a folder holding a run or a stray COMPLETE, or a
  // folder holding anything a run does not write (a user's files would be overwritten or
  // deleted); writes nothing.
  static void check_new(const std::string& path);

  const std::string& path() const { return path_; }
  bool complete() const;
  CsvTable& progress() { return progress_; }
  CsvTable& episodes() { return episodes_; }
  TrainingRecord* record() { return record_.get(); }  // null without one

  // Checkpoints. begin_checkpoint() gives an empty folder to write the next checkpoint into
  // (the tables are made durable first: they hold every row up to the checkpoint that vouches
  // for them); commit_checkpoint() writes its manifest, verifies it against the files and swaps
  // it in for the current one (fsyncing the folders), so that a kill or a crash at any moment
  // leaves one complete, verified checkpoint, and returns its path. A write that fails throws
  // base::WriteError naming the file; the current checkpoint is then left as it was.
  std::string begin_checkpoint();
  std::string commit_checkpoint();
  // The checkpoint a resume continues from, verified (trained_run.h) against `manifest`: the next
  // checkpoint links its unchanged files from it.
  void resume_from(const std::string& dir, const CheckpointManifest& manifest);
  // The checkpoint to resume from ("" when the run was killed before its first one), verified
  // against its manifest: the current one, or the previous one when a kill fell between the
  // swap's two renames. A checkpoint folder without a manifest, or with a file that does not
  // match it, is refused (std::invalid_argument naming the file), never restarted from. Without
  // the folder's lock, writing nothing; `manifest`, when given, receives the manifest.
  static std::string verified_checkpoint(const std::string& path, CheckpointManifest* manifest = nullptr);
  // The run id of provenance.yaml, which the run's checkpoints carry ("" when the folder has none).
  const std::string& run_id() const { return run_id_; }
  // After a resume from the checkpoint of `step` whose state is `state` (its trainer_state.yaml):
  // the tables verified against the extents it records and cut back to them, the record to its
  // size, COMPLETE removed, the resume listed in provenance.yaml. Without a checkpoint (`state`
  // null: killed before the first one) the tables restart from their headers.
  void resume_at(long step, const YAML::Node& state);
  // The tables' extents into a checkpoint's state, and back.
  void write_extents(YAML::Node& state) const;
  static CsvTable::Extent extent_of(const YAML::Node& state, const std::string& table, const std::string& dir);
  // What resume_at() checks, without changing anything (train --check --resume).
  static void verify_tables(const std::string& path, const YAML::Node& state, const std::string& dir);
  // Throws std::runtime_error naming the folder when it was deleted or moved under the run.
  void check_in_place() const { lock_->check_in_place(); }
  // Removes the checkpoint.new of a checkpoint that failed, so that nothing is left behind.
  void abandon_checkpoint();

  void mark_complete(long step);

 private:
  std::string path_;
  std::unique_ptr<FolderLock> lock_;
  CsvTable progress_, episodes_;
  std::unique_ptr<TrainingRecord> record_;
  std::string last_checkpoint_;  // the checkpoint the next one links its unchanged files from
  CheckpointManifest last_manifest_;
  std::string run_id_;  // provenance.yaml's; empty for a folder without one
  YAML::Node new_provenance_;  // for a resumed folder without one, restarted from step 0
};

}  // namespace training
}  // namespace pomdp_rl
