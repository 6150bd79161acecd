// The CRC-32 (zlib's) that run folders vouch for their files with, and its text.
#pragma once

#include <cstdint>
#include <string>

namespace pomdp_rl {
namespace training {

// The CRC-32 of `bytes`, continuing `crc` (the CRC-32 of the bytes before them; 0: none).
std::uint32_t crc32_of(const std::string& bytes, std::uint32_t crc = 0);
// `crc` as run folders write it: eight lower-case hex digits.
std::string crc32_hex(std::uint32_t crc);

}  // namespace training
}  // namespace pomdp_rl
