#include "pomdp_rl/training/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iterator>
#include <stdexcept>

#include "pomdp_rl/base/state_io.h"

namespace pomdp_rl {
namespace training {
namespace fs = std::filesystem;

FolderLock::FolderLock(const std::string& folder) {
  const std::string path = folder + "/.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::invalid_argument("out: cannot write in " + folder + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = "";
    const ssize_t n = ::pread(fd_, holder, sizeof(holder) - 1, 0);
    holder[std::max<ssize_t>(n, 0)] = '\0';
    ::close(fd_);
    fd_ = -1;
    std::string pid(holder);
    pid.erase(pid.find_last_not_of(" \n") + 1);
    throw std::invalid_argument("out: " + folder + " is being written by another run (process " +
                                (pid.empty() ? std::string("unknown") : pid) +
                                " holds its lock); wait for it to end or use another folder");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size()))
    throw std::invalid_argument("out: cannot write in " + folder + ": " + std::strerror(errno));
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

void CsvTable::open(bool resume) {
  if (resume) {
    file_.open(path_, std::ios::app);
    return;
  }
  file_.open(path_, std::ios::trunc);
  std::string header;
  for (const auto& c : columns_) header += (header.empty() ? "" : ",") + c;
  file_ << header << "\n";
  file_.flush();
}

void CsvTable::append(const std::vector<std::string>& fields) {
  if (fields.size() != columns_.size())
    throw std::logic_error(path_ + ": a row of " + std::to_string(fields.size()) + " fields under " +
                           std::to_string(columns_.size()) + " columns");
  std::string row;
  for (const auto& f : fields) row += (row.empty() ? "" : ",") + f;
  file_ << row << "\n";
}

void CsvTable::flush() { file_.flush(); }

void CsvTable::truncate(long step) {
  file_.close();
  std::ifstream in(path_);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  std::string kept;
  long columns = -1;
  for (std::size_t begin = 0, end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1) {
    const std::string line = text.substr(begin, end - begin);
    const long fields = std::count(line.begin(), line.end(), ',') + 1;
    if (columns < 0) {
      columns = fields;
      kept += line + "\n";
      continue;
    }
    if (fields == columns && std::stol(line.substr(0, line.find(','))) <= step) kept += line + "\n";
  }
  save_text(kept, path_);
  file_.open(path_, std::ios::app);
}

std::vector<std::string> RunFolder::progress_columns(const std::vector<std::string>& metric_names) {
  std::vector<std::string> columns = {"step",           "eval_return_mean", "eval_return_std", "eval_length_mean",
                                      "train_return_mean", "train_episodes"};
  columns.insert(columns.end(), metric_names.begin(), metric_names.end());
  columns.push_back("wall_time_s");
  columns.push_back("wall_steps_per_s");
  return columns;
}

std::vector<std::string> RunFolder::episode_columns() {
  return {"end_step", "episode", "length", "return", "learning_return", "terminated", "truncated", "unstable"};
}

RunFolder::RunFolder(const std::string& path, const YAML::Node& config, const YAML::Node& defaults, bool resume,
                     const std::vector<std::string>& metric_names, long record_every,
                     const std::vector<std::string>& record_columns)
    : path_(path),
      progress_(path + "/progress.csv", progress_columns(metric_names)),
      episodes_(path + "/episodes.csv", episode_columns()) {
  if (path.empty()) throw std::invalid_argument("out: a results folder is required");
  if (fs::exists(path) && !fs::is_directory(path))
    throw std::invalid_argument("out: " + path + " is a file, not a results folder");
  const std::string config_path = path + "/config.yaml";
  if (resume) {
    if (!fs::exists(config_path)) throw std::invalid_argument("out: no run to resume in " + path);
    lock_ = std::make_unique<FolderLock>(path);
    const YAML::Node existing = YAML::LoadFile(config_path);
    for (const auto& kv : config) {
      const std::string key = kv.first.as<std::string>();
      // An option the folder's config.yaml lacks, here at its default: the run was written before
      // the option existed, and ran as its default runs.
      if (!existing[key] && defaults[key] && YAML::Dump(defaults[key]) == YAML::Dump(kv.second)) continue;
      if (!existing[key] || YAML::Dump(existing[key]) != YAML::Dump(kv.second))
        throw std::invalid_argument(key + ": the run in " + path + " has " +
                                    (existing[key] ? YAML::Dump(existing[key]) : std::string("no value")) +
                                    ", this config " + YAML::Dump(kv.second) +
                                    " (a checkpoint resumes only its own config and version)");
    }
  } else {
    const auto holds_a_run = [&] {
      if (fs::exists(config_path))
        throw std::invalid_argument("out: " + path + " already holds a run; use --resume or another folder");
    };
    holds_a_run();
    std::error_code error;
    fs::create_directories(path, error);
    if (error) throw std::invalid_argument("out: cannot create " + path + ": " + error.message());
    lock_ = std::make_unique<FolderLock>(path);
    holds_a_run();  // a run that started here while this one was being set up
    save_text(YAML::Dump(config), config_path);
  }
  if (record_every > 0) record_ = std::make_unique<TrainingRecord>(path, record_every, record_columns);
  progress_.open(resume);
  episodes_.open(resume);
}

bool RunFolder::complete() const { return fs::exists(path_ + "/COMPLETE"); }

std::string RunFolder::begin_checkpoint() {
  progress_.flush();
  episodes_.flush();
  const std::string next = path_ + "/checkpoint.new";
  fs::remove_all(next);
  fs::create_directories(next);
  return next;
}

std::string RunFolder::commit_checkpoint() {
  const std::string next = path_ + "/checkpoint.new", current = path_ + "/checkpoint", old = path_ + "/checkpoint.old";
  fs::remove_all(old);
  if (fs::exists(current)) fs::rename(current, old);
  fs::rename(next, current);
  fs::remove_all(old);
  return current;
}

std::string RunFolder::checkpoint_to_resume(const std::string& marker) const {
  const std::string current = path_ + "/checkpoint", old = path_ + "/checkpoint.old";
  if (fs::exists(current + "/" + marker)) return current;
  if (fs::exists(old + "/" + marker)) return old;  // killed between the two renames
  // A checkpoint swapped in is complete: one without its last file was damaged afterwards. Never
  // a restart, which would cut the tables back to their headers.
  for (const std::string& damaged : {current, old})
    if (fs::exists(damaged))
      throw std::invalid_argument("checkpoint: " + damaged + " has no " + marker +
                                  " (the file a checkpoint writes last): it is damaged; the folder is left as it was. "
                                  "Restore the file, or start the run again in a new folder");
  return "";  // killed before its first checkpoint was swapped in
}

void RunFolder::resume_at(long step, std::uint64_t record_bytes) {
  if (record_) record_->resume(record_bytes);
  progress_.truncate(step);
  episodes_.truncate(step);
  fs::remove(path_ + "/COMPLETE");
}

void RunFolder::mark_complete(long step) {
  progress_.flush();
  episodes_.flush();
  save_text("step: " + std::to_string(step) + "\n", path_ + "/COMPLETE");
}

}  // namespace training
}  // namespace pomdp_rl
