#include "pomdp_rl/training/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "pomdp_rl/base/checked_file.h"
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
  file_.open(path_, !resume);
  if (resume) return;
  std::string header;
  for (const auto& c : columns_) header += (header.empty() ? "" : ",") + c;
  file_.append(header + "\n");
}

void CsvTable::append(const std::vector<std::string>& fields) {
  if (fields.size() != columns_.size())
    throw std::logic_error(path_ + ": a row of " + std::to_string(fields.size()) + " fields under " +
                           std::to_string(columns_.size()) + " columns");
  std::string row;
  for (const auto& f : fields) row += (row.empty() ? "" : ",") + f;
  file_.append(row + "\n");
}

void CsvTable::flush() { file_.sync(); }

void CsvTable::truncate(long step) {
  file_.close();
  const std::string text = load_text(path_);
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
  if (kept != text) replace_file(path_, kept);
  file_.open(path_, false);
}

namespace {

std::uint32_t file_crc32(const std::string& path, std::uint64_t* bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("checkpoint: cannot read " + path);
  std::vector<char> block(1 << 20);
  uLong crc = crc32(0L, Z_NULL, 0);
  *bytes = 0;
  while (in) {
    in.read(block.data(), block.size());
    const std::streamsize n = in.gcount();
    crc = crc32(crc, reinterpret_cast<const Bytef*>(block.data()), static_cast<uInt>(n));
    *bytes += static_cast<std::uint64_t>(n);
  }
  if (in.bad()) throw std::invalid_argument("checkpoint: cannot read " + path);
  return static_cast<std::uint32_t>(crc);
}

std::uint32_t text_crc32(const std::string& text) {
  return static_cast<std::uint32_t>(
      crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size())));
}

std::string hex(std::uint32_t value) {
  char text[9];
  std::snprintf(text, sizeof(text), "%08x", value);
  return text;
}

constexpr const char* kManifestCrcKey = "manifest_crc32: ";

}  // namespace

CheckpointManifest CheckpointManifest::of_folder(const std::string& folder, const std::string& previous,
                                                 const CheckpointManifest* previous_manifest) {
  CheckpointManifest manifest;
  for (const auto& file : fs::directory_iterator(folder)) {
    const std::string name = file.path().filename().string();
    if (name == kFile) continue;
    if (!file.is_regular_file())
      throw std::logic_error("checkpoint: " + file.path().string() + " is not a file (a checkpoint holds only files)");
    std::error_code error;
    if (previous_manifest && file.hard_link_count() > 1 && previous_manifest->entries_.count(name) &&
        fs::equivalent(file.path(), previous + "/" + name, error) && !error &&
        previous_manifest->entries_.at(name).bytes == file.file_size()) {
      manifest.entries_[name] = previous_manifest->entries_.at(name);  // the same bytes on disk
      continue;
    }
    Entry& entry = manifest.entries_[name];
    entry.crc32 = file_crc32(file.path().string(), &entry.bytes);
  }
  return manifest;
}

void CheckpointManifest::write(const std::string& folder) const {
  std::string text = "# Every file of this checkpoint: its size in bytes and its CRC-32 (zlib's); the last line is\n"
                     "# the CRC-32 of the lines above it. A resume verifies them all.\nfiles:\n";
  for (const auto& [name, entry] : entries_)
    text += "  " + name + ": [" + std::to_string(entry.bytes) + ", \"" + hex(entry.crc32) + "\"]\n";
  write_file(folder + "/" + kFile, text + kManifestCrcKey + "\"" + hex(text_crc32(text)) + "\"\n");
}

CheckpointManifest CheckpointManifest::read(const std::string& folder) {
  const std::string path = folder + "/" + kFile;
  if (!fs::exists(path))
    throw std::invalid_argument("checkpoint: " + folder + " has no " + kFile +
                                " (the file a checkpoint writes last): it is damaged, or written by a build before "
                                "checkpoint manifests; the folder is left as it was. Restore the file, or start the "
                                "run again in a new folder");
  const std::string text = load_text(path);
  const auto damaged = [&](const std::string& why) {
    return std::invalid_argument("checkpoint: " + path + " is damaged (" + why + "); the folder is left as it was");
  };
  const std::size_t last = text.rfind(kManifestCrcKey);
  if (last == std::string::npos || (last > 0 && text[last - 1] != '\n')) throw damaged("no checksum line");
  const std::string body = text.substr(0, last);
  if (text.substr(last) != std::string(kManifestCrcKey) + "\"" + hex(text_crc32(body)) + "\"\n")
    throw damaged("its checksum line does not match its text");
  CheckpointManifest manifest;
  try {
    const YAML::Node files = YAML::Load(body)["files"];
    if (!files.IsMap()) throw damaged("no files");
    for (const auto& file : files) {
      Entry& entry = manifest.entries_[file.first.as<std::string>()];
      entry.bytes = file.second[0].as<std::uint64_t>();
      entry.crc32 = static_cast<std::uint32_t>(std::stoul(file.second[1].as<std::string>(), nullptr, 16));
    }
  } catch (const YAML::Exception& e) {
    throw damaged(e.what());
  }
  return manifest;
}

void CheckpointManifest::verify(const std::string& folder) const {
  const CheckpointManifest found = of_folder(folder);
  for (const auto& [name, entry] : entries_) {
    const std::string path = folder + "/" + name;
    const auto it = found.entries_.find(name);
    if (it == found.entries_.end())
      throw std::invalid_argument("checkpoint: " + path + " is missing (its manifest lists it, " +
                                  std::to_string(entry.bytes) + " bytes); the folder is left as it was");
    if (it->second.bytes != entry.bytes)
      throw std::invalid_argument("checkpoint: " + path + " holds " + std::to_string(it->second.bytes) +
                                  " bytes, its manifest says " + std::to_string(entry.bytes) +
                                  " (cut short or grown); the folder is left as it was");
    if (it->second.crc32 != entry.crc32)
      throw std::invalid_argument("checkpoint: " + path + " is altered (CRC-32 " + hex(it->second.crc32) +
                                  ", its manifest says " + hex(entry.crc32) + "); the folder is left as it was");
  }
  for (const auto& [name, entry] : found.entries_)
    if (!entries_.count(name))
      throw std::invalid_argument("checkpoint: " + folder + "/" + name +
                                  " is not in its manifest (added after the checkpoint was written); the folder is "
                                  "left as it was");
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
    write_file(config_path, YAML::Dump(config));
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
  const CheckpointManifest manifest =
      CheckpointManifest::of_folder(next, last_checkpoint_, last_checkpoint_.empty() ? nullptr : &last_manifest_);
  manifest.write(next);
  // The manifest as a resume will read it, before it replaces anything. (Its entries were just
  // computed from the files on disk: reading every file again, the kept replay segments too,
  // would check nothing more.)
  if (CheckpointManifest::read(next).entries() != manifest.entries())
    throw WriteError(next + "/" + CheckpointManifest::kFile + ": reads back other than it was written");
  sync_directory(next);
  fs::remove_all(old);
  if (fs::exists(current)) rename_file(current, old);
  rename_file(next, current);
  sync_directory(path_);
  fs::remove_all(old);
  last_checkpoint_ = current;
  last_manifest_ = manifest;
  return current;
}

std::string RunFolder::verified_checkpoint(const std::string& path, CheckpointManifest* manifest) {
  const std::string current = path + "/checkpoint", old = path + "/checkpoint.old";
  // The current one, or the previous one when a kill fell between the two renames; a folder
  // without its manifest (the file written last) is damaged: refused, never a restart, which
  // would cut the tables back to their headers.
  std::string dir;
  if (fs::exists(current)) dir = current;
  else if (fs::exists(old)) dir = old;
  if (dir.empty()) return "";  // killed before its first checkpoint was swapped in
  CheckpointManifest found = CheckpointManifest::read(dir);
  found.verify(dir);
  if (manifest) *manifest = std::move(found);
  return dir;
}

std::string RunFolder::checkpoint_to_resume() {
  CheckpointManifest manifest;
  const std::string dir = verified_checkpoint(path_, &manifest);
  if (dir.empty()) return "";
  last_checkpoint_ = dir;
  last_manifest_ = std::move(manifest);
  return dir;
}

void RunFolder::resume_at(long step, std::uint64_t record_bytes) {
  if (record_) record_->resume(record_bytes);
  progress_.truncate(step);
  episodes_.truncate(step);
  fs::remove(path_ + "/COMPLETE");
}

void RunFolder::mark_complete(long step) {
  progress_.close();
  episodes_.close();
  write_file(path_ + "/COMPLETE", "step: " + std::to_string(step) + "\n");
  sync_directory(path_);
}

}  // namespace training
}  // namespace pomdp_rl
