#include "pomdp_rl/training/run_folder.h"
#include "pomdp_rl/base/text.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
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
#include "pomdp_rl/base/strict_number.h"
#include "pomdp_rl/base/yaml_file.h"
#include "pomdp_rl/tasks/model_files.h"
#include "pomdp_rl/tasks/task_file.h"
#include "pomdp_rl/training/crc32.h"
#include "pomdp_rl/training/provenance.h"

namespace pomdp_rl {
namespace training {
namespace fs = std::filesystem;

FolderLock::FolderLock(const std::string& folder) : folder_(folder) {
  fd_ = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw std::invalid_argument("out: cannot open " + folder + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    std::ifstream in(folder + "/.lock");
    std::string pid;
    std::getline(in, pid);
    throw std::invalid_argument("out: " + folder + " is being written by another run (process " +
                                (pid.empty() ? std::string("unknown") : pid) +
                                " holds its lock); wait for it to end or use another folder");
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

void FolderLock::announce() {
  // The PID for messages only: the lock is the flock on the folder.
  replace_file(folder_ + "/.lock", std::to_string(::getpid()) + "\n");
}

void FolderLock::check_in_place() const {
  struct stat locked {}, named {};
  if (::fstat(fd_, &locked) != 0 || ::stat(folder_.c_str(), &named) != 0 || locked.st_dev != named.st_dev ||
      locked.st_ino != named.st_ino || locked.st_nlink == 0)
    throw std::runtime_error("out: " + folder_ + " was deleted or moved while the run was writing it; the run stops "
                             "(what it wrote is in the folder it was moved to, if any)");
}

namespace {


// The table's bytes that `extent` vouches for; std::invalid_argument naming the table otherwise.
std::string vouched_bytes(const std::string& path, const CsvTable::Extent& extent) {
  const std::string name = fs::path(path).filename().string();
  const std::string left = "; the folder is left as it was (restore the table, or start the run again in a new folder)";
  if (!fs::is_regular_file(path))
    throw std::invalid_argument(name + ": " + path + " is missing; the checkpoint vouches for its first " +
                                std::to_string(extent.bytes) + " bytes" + left);
  const std::string text = load_text(path);
  if (text.size() < extent.bytes)
    throw std::invalid_argument(name + ": " + path + " holds " + std::to_string(text.size()) +
                                " bytes, fewer than the " + std::to_string(extent.bytes) +
                                " the checkpoint vouches for (rows deleted)" + left);
  const std::string vouched = text.substr(0, extent.bytes);
  if (crc32_of(vouched) != extent.crc32)
    throw std::invalid_argument(name + ": " + path + " differs from what the checkpoint vouches for in its first " +
                                std::to_string(extent.bytes) + " bytes (CRC-32 " + crc32_hex(crc32_of(vouched)) +
                                ", the checkpoint's " + crc32_hex(extent.crc32) + "): rows edited, or another run's" + left);
  return vouched;
}

}  // namespace

void CsvTable::write(const std::string& bytes) {
  file_.append(bytes);
  extent_.bytes += bytes.size();
  extent_.crc32 = crc32_of(bytes, extent_.crc32);
}

void CsvTable::open_new() {
  file_.open(path_, true);
  extent_ = {};
  write(joined(columns_, ",") + "\n");
}

void CsvTable::verify(const std::string& path, const Extent& extent) { vouched_bytes(path, extent); }

void CsvTable::open_resumed(const Extent& extent) {
  const std::string vouched = vouched_bytes(path_, extent);
  // The rows after the checkpoint (and a row cut off by a kill) go; a kill while cutting loses
  // nothing (base::replace_file).
  if (fs::file_size(path_) != vouched.size()) replace_file(path_, vouched);
  file_.open(path_, false);
  extent_ = extent;
}

void CsvTable::append(const std::vector<std::string>& fields) {
  if (fields.size() != columns_.size())
    throw std::logic_error(path_ + ": a row of " + std::to_string(fields.size()) + " fields under " +
                           std::to_string(columns_.size()) + " columns");
  write(joined(fields, ",") + "\n");
}

void CsvTable::flush() { file_.sync(); }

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
    text += "  " + name + ": [" + std::to_string(entry.bytes) + ", \"" + crc32_hex(entry.crc32) + "\"]\n";
  write_file(folder + "/" + kFile, text + kManifestCrcKey + "\"" + crc32_hex(crc32_of(text)) + "\"\n");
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
  if (text.substr(last) != std::string(kManifestCrcKey) + "\"" + crc32_hex(crc32_of(body)) + "\"\n")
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
      throw std::invalid_argument("checkpoint: " + path + " is altered (CRC-32 " + crc32_hex(it->second.crc32) +
                                  ", its manifest says " + crc32_hex(entry.crc32) + "); the folder is left as it was");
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

namespace {

// Two option values alike: as text, or as numbers where both are numbers (a hand-written 0.3
// reads back as the double 0.3, which yaml-cpp writes 0.29999999999999999).
bool same_value(const YAML::Node& a, const YAML::Node& b) {
  if (a.IsScalar() && b.IsScalar()) {
    const auto x = strict_real(a.Scalar()), y = strict_real(b.Scalar());
    if (x && y) return *x == *y;
  }
  return YAML::Dump(a) == YAML::Dump(b);
}

}  // namespace

void RunFolder::check_new(const std::string& path) {
  std::error_code error;
  const fs::path absolute = fs::weakly_canonical(fs::absolute(path), error);
  if (error) throw std::invalid_argument("out: " + path + ": " + error.message());
  if (absolute == absolute.root_path())
    throw std::invalid_argument("out: " + path + " is the filesystem root; give a folder of its own for the run");
  if (fs::is_symlink(fs::symlink_status(path, error)) && !fs::exists(path, error))
    throw std::invalid_argument("out: " + path + " is a symbolic link to " + fs::read_symlink(path, error).string() +
                                ", which does not exist; give a folder, or make the link's target first");
  if (!fs::exists(path, error)) return;
  if (!fs::is_directory(path, error)) throw std::invalid_argument("out: " + path + " is a file, not a results folder");
  if (fs::exists(path + "/config.yaml"))
    throw std::invalid_argument("out: " + path + " already holds a run; use --resume or another folder");
  if (fs::exists(path + "/COMPLETE"))
    throw std::invalid_argument("out: " + path + " holds a COMPLETE but no run (no config.yaml); remove it, or use "
                                "another folder");
  std::vector<std::string> foreign;
  for (const auto& entry : fs::directory_iterator(path, error)) {
    const std::string name = entry.path().filename().string();
    // A sweep's log, and the bag the ROS graph's logger opens beside the run before it starts.
    if (name != "train.log" && name != "run.bag" && name != "run.bag.active") foreign.push_back(name);
  }
  if (error) throw std::invalid_argument("out: cannot list " + path + ": " + error.message());
  if (!foreign.empty()) {
    std::sort(foreign.begin(), foreign.end());
    std::string names;
    for (std::size_t i = 0; i < foreign.size() && i < 5; ++i) names += (i ? ", " : "") + foreign[i];
    if (foreign.size() > 5) names += ", ...";
    throw std::invalid_argument("out: " + path + " is not empty (" + names +
                                "); a new run takes a new or empty folder, so that nothing there is overwritten");
  }
}

namespace {

// A run keeps its task file and its model (with the files the model names) in its folder, at
// `copy` (task/<name>.yaml), so that it resumes, plays and reports without the originals. The copy
// is the file's content with the model named beside it.
void keep_task_file(const std::string& task_file, const std::string& folder, const std::string& copy,
                    std::vector<std::string>& written) {
  const fs::path target = fs::path(folder) / copy;
  const fs::path dir = target.parent_path();
  YAML::Node node = load_yaml_file(task_file, "task");
  const fs::path model = tasks::read_task_file(task_file).model;
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::invalid_argument("out: cannot create " + dir.string() + ": " + error.message());
  // The model and every file it names, placed so that the copy loads as the original does.
  const std::vector<std::string> named = tasks::files_a_model_names(model.string());
  const fs::path place = tasks::model_place_in_copy(model.string(), named);
  std::vector<std::pair<fs::path, fs::path>> copies = {{model, place}};
  for (const auto& file : named)
    copies.emplace_back(model.parent_path() / file, (place.parent_path() / file).lexically_normal());
  for (const auto& [from, to] : copies) {
    const fs::path destination = dir / to;
    fs::create_directories(destination.parent_path(), error);
    if (error) throw std::invalid_argument("out: cannot create " + destination.parent_path().string() + ": " + error.message());
    written.push_back(destination.string());
    replace_file(written.back(), read_file(from.string(), "model"));
  }
  node["model"] = place.string();
  written.push_back(target.string());
  replace_file(written.back(), "# This run's copy of " + fs::absolute(task_file).lexically_normal().string() + "\n" +
                                   YAML::Dump(node) + "\n");
  sync_directory(dir.string());
}

}  // namespace

RunFolder::RunFolder(const std::string& path, const YAML::Node& config, const YAML::Node& defaults, bool resume,
                     const std::vector<std::string>& metric_names, long record_every,
                     const std::vector<std::string>& record_columns, const YAML::Node& provenance,
                     const std::string& task_file)
    : path_(path),
      progress_(path + "/progress.csv", progress_columns(metric_names)),
      episodes_(path + "/episodes.csv", episode_columns()) {
  if (path.empty()) throw std::invalid_argument("out: a results folder is required");
  std::error_code error;
  if (fs::exists(path, error) && !fs::is_directory(path, error))
    throw std::invalid_argument("out: " + path + " is a file, not a results folder");
  const std::string config_path = path + "/config.yaml";
  if (resume) {
    if (!fs::exists(config_path)) throw std::invalid_argument("out: no run to resume in " + path);
    lock_ = std::make_unique<FolderLock>(path);
    const YAML::Node existing = load_yaml_file(config_path, "config");
    for (const auto& kv : config) {
      const std::string key = kv.first.as<std::string>();
      // An option the folder's config.yaml lacks, here at its default: the run was written before
      // the option existed, and ran as its default runs.
      if (!existing[key] && defaults[key] && YAML::Dump(defaults[key]) == YAML::Dump(kv.second)) continue;
      if (!existing[key] || !same_value(existing[key], kv.second))
        throw std::invalid_argument(key + ": the run in " + path + " has " +
                                    (existing[key] ? YAML::Dump(existing[key]) : std::string("no value")) +
                                    ", this config " + YAML::Dump(kv.second) +
                                    " (a checkpoint resumes only its own config and version)");
    }
    // The run id; a folder without provenance.yaml (killed before it was written, or written
    // before provenance existed) has none: resume_at() refuses it when a checkpoint is there.
    const std::string provenance_path = path + "/" + kProvenanceFile;
    if (fs::exists(provenance_path)) {
      const YAML::Node existing_provenance = load_yaml_file(provenance_path, kProvenanceFile);
      if (!existing_provenance["run_id"] || !existing_provenance["run_id"].IsScalar())
        throw std::invalid_argument(std::string(kProvenanceFile) + ": " + provenance_path + " has no run_id");
      run_id_ = existing_provenance["run_id"].Scalar();
    }
    new_provenance_ = provenance;
    if (record_every > 0) record_ = std::make_unique<TrainingRecord>(path, record_every, record_columns);
    return;  // the tables open in resume_at(), once the checkpoint vouching for them is known
  }
  check_new(path);
  const bool created = !fs::exists(path, error);
  fs::create_directories(path, error);
  if (error) throw std::invalid_argument("out: cannot create " + path + ": " + error.message());
  std::vector<std::string> written;  // what this constructor wrote, to remove if a write fails
  try {
    lock_ = std::make_unique<FolderLock>(path);
    check_new(path);  // a run that started here while this one was being set up
    run_id_ = provenance["run_id"].Scalar();
    if (!task_file.empty() && config["task_file"]) keep_task_file(task_file, path, config["task_file"].Scalar(), written);
    written.push_back(config_path);
    replace_file(config_path, YAML::Dump(config));
    written.push_back(path + "/" + kProvenanceFile);
    replace_file(written.back(), YAML::Dump(provenance) + "\n");
    if (record_every > 0) {
      written.push_back(path + "/record.f32.gz");
      record_ = std::make_unique<TrainingRecord>(path, record_every, record_columns);
    }
    written.push_back(progress_.path());
    progress_.open_new();
    written.push_back(episodes_.path());
    episodes_.open_new();
    lock_->announce();
  } catch (...) {
    // Refused, or a write failed (a full disk): the folder is left as it was, so that a retry
    // starts cleanly. (The lock is held: no other run wrote these files.)
    record_.reset();
    for (const auto& file : written) fs::remove(file, error);
    // The folders made for the task's copy too: a new run's folder held no task/ before
    // (check_new), so all of it is this start's.
    if (!task_file.empty()) fs::remove_all(fs::path(path) / "task", error);
    lock_.reset();
    if (created) fs::remove(path, error);
    throw;
  }
}

bool RunFolder::complete() const { return fs::exists(path_ + "/COMPLETE"); }

std::string RunFolder::begin_checkpoint() {
  check_in_place();  // a folder deleted or moved under the run: stop, never a checkpoint elsewhere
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

void RunFolder::resume_from(const std::string& dir, const CheckpointManifest& manifest) {
  last_checkpoint_ = dir;
  last_manifest_ = manifest;
}

void RunFolder::write_extents(YAML::Node& state) const {
  for (const CsvTable* table : {&progress_, &episodes_}) {
    YAML::Node extent;
    extent["bytes"] = table->extent().bytes;
    extent["crc32"] = crc32_hex(table->extent().crc32);
    state[table == &progress_ ? "progress_csv" : "episodes_csv"] = extent;
  }
}

CsvTable::Extent RunFolder::extent_of(const YAML::Node& state, const std::string& table, const std::string& dir) {
  const YAML::Node node = state[table + "_csv"];
  if (!node || !node["bytes"] || !node["crc32"])
    throw std::invalid_argument("checkpoint: " + dir + " records no extent of " + table +
                                ".csv (written by an older build); resume it with the build that wrote it");
  CsvTable::Extent extent;
  extent.bytes = node["bytes"].as<std::uint64_t>();
  extent.crc32 = static_cast<std::uint32_t>(std::stoul(node["crc32"].as<std::string>(), nullptr, 16));
  return extent;
}

void RunFolder::verify_tables(const std::string& path, const YAML::Node& state, const std::string& dir) {
  CsvTable::verify(path + "/progress.csv", extent_of(state, "progress", dir));
  CsvTable::verify(path + "/episodes.csv", extent_of(state, "episodes", dir));
}

void RunFolder::resume_at(long step, const YAML::Node& state) {
  if (!state || state.IsNull()) {  // killed before the first checkpoint: nothing is vouched for; start over
    if (record_) record_->resume(0);
    progress_.open_new();
    episodes_.open_new();
  } else {
    const std::string dir = last_checkpoint_;
    const CsvTable::Extent progress = extent_of(state, "progress", dir), episodes = extent_of(state, "episodes", dir);
    CsvTable::verify(progress_.path(), progress);  // both checked before either is cut
    CsvTable::verify(episodes_.path(), episodes);
    if (record_) record_->resume(state["record_bytes"].as<std::uint64_t>());
    progress_.open_resumed(progress);
    episodes_.open_resumed(episodes);
  }
  fs::remove(path_ + "/COMPLETE");
  const std::string provenance_path = path_ + "/" + kProvenanceFile;
  if (run_id_.empty()) {  // killed before provenance.yaml was written: the run starts over, as new
    run_id_ = new_provenance_["run_id"].Scalar();
    replace_file(provenance_path, YAML::Dump(new_provenance_) + "\n");
  }
  YAML::Node provenance = load_yaml_file(provenance_path, kProvenanceFile);
  provenance["resumes"].push_back(resume_entry(step));
  replace_file(provenance_path, YAML::Dump(provenance) + "\n");
  lock_->announce();
}

void RunFolder::abandon_checkpoint() {
  std::error_code error;
  fs::remove_all(path_ + "/checkpoint.new", error);
}

void RunFolder::mark_complete(long step) {
  check_in_place();
  progress_.close();
  episodes_.close();
  write_file(path_ + "/COMPLETE", "step: " + std::to_string(step) + "\n");
  sync_directory(path_);
}

}  // namespace training
}  // namespace pomdp_rl
