#include "pomdp_rl/training/training_record.h"

#include <yaml-cpp/yaml.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "pomdp_rl/base/checked_file.h"
#include "pomdp_rl/base/state_io.h"

namespace pomdp_rl {
namespace training {
namespace fs = std::filesystem;
namespace {

std::string header_text(long every, const std::vector<std::string>& columns) {
  YAML::Node header;
  header["every"] = every;
  header["dtype"] = "float32 little-endian";
  header["row_bytes"] = columns.size() * sizeof(float);
  header["data"] = TrainingRecord::kDataFile;
  for (const auto& c : columns) header["columns"].push_back(c);
  return YAML::Dump(header) + "\n";
}

}  // namespace

std::vector<std::string> TrainingRecord::columns(const TaskSpec& task, const ObservationLayout& seen) {
  std::vector<std::string> names = {"step", "episode_step"};
  for (const auto& e : task.observation_layout) names.push_back("true/" + e.name);
  for (const auto& e : seen) names.push_back("seen/" + e.name);
  for (std::size_t i = 0; i < task.action_size(); ++i) names.push_back("action/" + std::to_string(i));
  names.push_back("reward");
  return names;
}

std::uint64_t TrainingRecord::raw_bytes(long steps, long every, std::size_t columns) {
  const std::uint64_t rows = (static_cast<std::uint64_t>(steps) + every - 1) / every;
  return rows * columns * sizeof(float);
}

TrainingRecord::TrainingRecord(const std::string& folder, long every, const std::vector<std::string>& columns)
    : path_(folder + "/" + kDataFile), every_(every), width_(columns.size()) {
  if (every < 1) throw std::invalid_argument("record_every: must be >= 1 for a record, got " + std::to_string(every));
  const std::string header_path = folder + "/" + kHeaderFile, header = header_text(every, columns);
  if (fs::exists(header_path)) {
    if (load_text(header_path) != header)
      throw std::invalid_argument("record_every: " + header_path +
                                  " describes another record than this run's (other columns or thinning)");
  } else {
    write_file(header_path, header);
    write_file(path_, "");
  }
}

void TrainingRecord::resume(std::uint64_t size) {
  std::error_code error;
  const std::uint64_t have = fs::file_size(path_, error);
  if (error || have < size)
    throw std::invalid_argument("record_every: " + path_ + " holds " + (error ? std::string("nothing") : std::to_string(have)) +
                                " bytes, its checkpoint recorded " + std::to_string(size) +
                                "; the record is lost, start the run again in a new folder");
  fs::resize_file(path_, size);  // what was appended after the checkpoint is written again
  rows_.clear();
}

void TrainingRecord::add(long step, int episode_step, const std::vector<double>& true_observation,
                         const std::vector<double>& seen_observation, const std::vector<double>& action,
                         double reward) {
  const std::size_t before = rows_.size();
  rows_.push_back(static_cast<float>(step));  // exact up to 2^24 steps
  rows_.push_back(static_cast<float>(episode_step));
  for (double x : true_observation) rows_.push_back(static_cast<float>(x));
  for (double x : seen_observation) rows_.push_back(static_cast<float>(x));
  for (double x : action) rows_.push_back(static_cast<float>(x));
  rows_.push_back(static_cast<float>(reward));
  if (rows_.size() - before != width_)
    throw std::logic_error("training record: a row of " + std::to_string(rows_.size() - before) +
                           " values, the header has " + std::to_string(width_) + " columns");
}

std::uint64_t TrainingRecord::flush() {
  if (!rows_.empty()) {
    const auto fail = [&](const std::string& what) {
      throw WriteError(path_ + ": " + what + ": " + std::strerror(errno ? errno : EIO));
    };
    errno = 0;
    gzFile file = gzopen(path_.c_str(), "ab6");  // a new gzip member at the end
    if (!file) fail("cannot open for appending");
    const std::size_t bytes = rows_.size() * sizeof(float);
    const bool written = gzfwrite(rows_.data(), 1, bytes, file) == bytes;
    const bool closed = gzclose(file) == Z_OK;  // the last bytes reach the file only here
    if (!written || !closed) fail("cannot write the training record");
    rows_.clear();
  }
  sync_file(path_);  // the checkpoint about to record this size vouches for these bytes
  return fs::file_size(path_);
}

}  // namespace training
}  // namespace pomdp_rl
