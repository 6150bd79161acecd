#include "pomdp_rl/training/crc32.h"

#include <zlib.h>

#include <cstdio>

namespace pomdp_rl {
namespace training {

std::uint32_t crc32_of(const std::string& bytes, std::uint32_t crc) {
  return static_cast<std::uint32_t>(
      crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size())));
}

std::string crc32_hex(std::uint32_t crc) {
  char text[9];
  std::snprintf(text, sizeof(text), "%08x", crc);
  return text;
}

}  // namespace training
}  // namespace pomdp_rl
