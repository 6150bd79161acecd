// Every file a run writes goes through these, so that a write that fails (a full disk, a quota,
// an I/O error) is noticed where it happens: each write(2), the fsync(2) and the close(2) are
// checked, and a failure throws WriteError naming the file and the cause ("No space left on
// device"). A file is fsynced before it is closed, so that a rename or a checkpoint that vouches
// for it finds it on disk after a crash. (A std::ofstream reports a failed write of a small file
// only at its close, which a destructor does not check: the file is left short without a word.)
#pragma once

#include "pomdp_rl/base/layers.h"

#include <stdexcept>
#include <string>

namespace pomdp_rl {
namespace base {

// An I/O failure while writing: the run cannot go on, but nothing it vouched for is lost.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The whole file at `path`, as bytes; throws std::invalid_argument "FIELD: cannot read PATH" when
// it cannot be opened.
std::string read_file(const std::string& path, const std::string& field);

// Writes `bytes` to `path`, replacing what it held, and fsyncs it.
void write_file(const std::string& path, const std::string& bytes);
// Writes `bytes` to `path`.partial and renames it over `path`: a reader (or a kill) meets the old
// file or the new one, never half of one.
void replace_file(const std::string& path, const std::string& bytes);
// Renames `from` to `to` (std::filesystem::rename's rules), a failure a WriteError naming both.
void rename_file(const std::string& from, const std::string& to);
// fsyncs a directory: the files created in it and the renames into it survive a crash.
void sync_directory(const std::string& path);
// fsyncs a file written by something else (zlib's gzip appends).
void sync_file(const std::string& path);

// A file written a piece at a time (a CSV table): each append reaches the file at once, whole,
// through one write(2); sync() makes what was appended durable.
class AppendFile {
 public:
  AppendFile() = default;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;
  ~AppendFile();  // closes without a check; close() checks
  // Opens `path` for appending, emptied first when `truncate`.
  void open(const std::string& path, bool truncate);
  void append(const std::string& bytes);
  void sync();
  void close();
  bool is_open() const { return fd_ >= 0; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace base
}  // namespace pomdp_rl
