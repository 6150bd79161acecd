// Binary snapshots of in-memory state, for checkpoints that resume a run exactly where it
// stopped (mid-episode included): values are written in order as their bytes and read back in
// the same order. A snapshot is read only by the build that wrote it (the results folder's
// format_version guards that), so no portability between machines is attempted.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace pomdp_rl {
namespace base {

class StateWriter {
 public:
  template <typename T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values are written as bytes");
    put_bytes(&value, sizeof(T));
  }
  template <typename T>
  void put_vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values are written as bytes");
    put<std::uint64_t>(values.size());
    put_bytes(values.data(), values.size() * sizeof(T));
  }
  void put_string(const std::string& text) {
    put<std::uint64_t>(text.size());
    put_bytes(text.data(), text.size());
  }
  void put_bytes(const void* data, std::size_t size) { bytes_.append(static_cast<const char*>(data), size); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class StateReader {
 public:
  // `what` names the snapshot in errors, e.g. "checkpoint/train_env.state".
  StateReader(std::string bytes, std::string what) : bytes_(std::move(bytes)), what_(std::move(what)) {}

  template <typename T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values are read as bytes");
    T value;
    get_bytes(&value, sizeof(T));
    return value;
  }
  template <typename T>
  std::vector<T> get_vector() {
    const auto size = get<std::uint64_t>();
    if (size > (bytes_.size() - offset_) / sizeof(T)) fail();
    std::vector<T> values(size);
    get_bytes(values.data(), size * sizeof(T));
    return values;
  }
  std::string get_string() {
    const auto size = get<std::uint64_t>();
    if (size > bytes_.size() - offset_) fail();
    std::string text = bytes_.substr(offset_, size);
    offset_ += size;
    return text;
  }
  void get_bytes(void* data, std::size_t size) {
    if (size > bytes_.size() - offset_) fail();
    std::memcpy(data, bytes_.data() + offset_, size);
    offset_ += size;
  }
  // Throws unless every byte was read: a snapshot of another shape is refused, not half-read.
  void expect_end() const {
    if (offset_ != bytes_.size()) fail();
  }
  [[noreturn]] void fail(const std::string& why = "truncated or of another shape") const {
    throw std::invalid_argument("checkpoint: " + what_ + " is " + why);
  }

 private:
  std::string bytes_;
  std::string what_;
  std::size_t offset_ = 0;
};

// A whole file, read; std::invalid_argument naming "checkpoint" when it cannot be. (Files are
// written by checked_file.h's write_file.)
std::string load_text(const std::string& path);

}  // namespace base
}  // namespace pomdp_rl
