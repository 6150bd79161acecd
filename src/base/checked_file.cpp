#include "pomdp_rl/base/checked_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace pomdp_rl {
namespace base {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
  throw WriteError(path + ": cannot " + what + ": " + std::strerror(error));
}

int open_for_writing(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | flags, 0644);
  if (fd < 0) fail(path, "create it", errno);
  return fd;
}

// The whole of `bytes`, however many write(2) calls it takes; a write that makes no progress
// (ENOSPC, EDQUOT, EIO, EFBIG) is the failure. On failure the descriptor is closed.
void write_all(int fd, const std::string& path, const std::string& bytes) {
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : EIO;
      ::close(fd);
      fail(path, "write it", error);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
}

void sync_and_close(int fd, const std::string& path) {
  if (::fsync(fd) != 0) {
    const int error = errno;
    ::close(fd);
    fail(path, "write it to disk (fsync)", error);
  }
  if (::close(fd) != 0) fail(path, "close it", errno);
}

}  // namespace

void write_file(const std::string& path, const std::string& bytes) {
  const int fd = open_for_writing(path, O_TRUNC);
  write_all(fd, path, bytes);
  sync_and_close(fd, path);
}

void replace_file(const std::string& path, const std::string& bytes) {
  const std::string partial = path + ".partial";
  try {
    write_file(partial, bytes);
    rename_file(partial, path);
  } catch (...) {  // a failed write leaves nothing behind: the old file, or none, as before
    std::remove(partial.c_str());
    throw;
  }
}

void rename_file(const std::string& from, const std::string& to) {
  std::error_code error;
  std::filesystem::rename(from, to, error);
  if (error) throw WriteError(from + ": cannot rename it to " + to + ": " + error.message());
}

void sync_directory(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) fail(path, "open the folder", errno);
  sync_and_close(fd, path);
}

void sync_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail(path, "open it", errno);
  sync_and_close(fd, path);
}

AppendFile::~AppendFile() {
  if (fd_ >= 0) ::close(fd_);
}

void AppendFile::open(const std::string& path, bool truncate) {
  if (fd_ >= 0) close();
  path_ = path;
  // Never through a link: a table replaced by a link to a file elsewhere is not written there.
  fd_ = open_for_writing(path, O_APPEND | O_NOFOLLOW | (truncate ? O_TRUNC : 0));
}

void AppendFile::append(const std::string& bytes) {
  if (fd_ < 0) throw std::logic_error(path_ + ": appended to while closed");
  const int fd = fd_;
  fd_ = -1;  // write_all closes it on failure
  write_all(fd, path_, bytes);
  fd_ = fd;
}

void AppendFile::sync() {
  if (fd_ >= 0 && ::fsync(fd_) != 0) fail(path_, "write it to disk (fsync)", errno);
}

void AppendFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  sync_and_close(fd, path_);
}

std::string read_file(const std::string& path, const std::string& field) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(field + ": cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace base
}  // namespace pomdp_rl
