// Numbers as the package's tools write them, and nothing else: decimal digits with an optional
// sign, point and exponent, finite, with nothing around them. Every number a user gives (the
// command line, --config, --set, variant files) is read through these, so that " 5", "5 ",
// "0x10", ".inf" and "nan" are refused alike wherever they come from (std::stod and yaml-cpp
// take some of them silently).
#pragma once

#include "pomdp_rl/base/layers.h"

#include <cstdint>
#include <optional>
#include <string>

namespace pomdp_rl {
namespace base {

// A finite real such as 0.1, -3, 1e-4, .5; std::nullopt for anything else.
std::optional<double> strict_real(const std::string& text);
// An integer such as 42 or -7 (no point, no exponent) that fits a long long; std::nullopt otherwise.
std::optional<long long> strict_integer(const std::string& text);
// An integer in [0, 2^64 - 1] (digits only); std::nullopt otherwise.
std::optional<std::uint64_t> strict_unsigned(const std::string& text);

// The same, throwing std::invalid_argument "FIELD: must be ..., got 'TEXT'" for anything else.
double parse_real(const std::string& field, const std::string& text);
long long parse_integer(const std::string& field, const std::string& text);
std::uint64_t parse_unsigned(const std::string& field, const std::string& text);

// A decimal text that reads back as `value`, as short as %g makes it with 12 to 17 significant
// digits (0.1 is "0.1", not 0.10000000000000001; 100 is "100").
std::string shortest_text(double value);

}  // namespace base
}  // namespace pomdp_rl
