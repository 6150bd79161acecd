#include "pomdp_rl/base/strict_number.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <stdexcept>

namespace pomdp_rl {
namespace base {
namespace {

bool matches(const std::string& text, const char* pattern) {
  const std::regex form(pattern);
  return std::regex_match(text, form);
}

}  // namespace

std::optional<double> strict_real(const std::string& text) {
  if (!matches(text, R"([+-]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?)")) return std::nullopt;
  errno = 0;
  const double value = std::strtod(text.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<long long> strict_integer(const std::string& text) {
  if (!matches(text, "[+-]?[0-9]+")) return std::nullopt;
  errno = 0;
  const long long value = std::strtoll(text.c_str(), nullptr, 10);
  if (errno == ERANGE) return std::nullopt;
  return value;
}

std::optional<std::uint64_t> strict_unsigned(const std::string& text) {
  if (!matches(text, "[0-9]+")) return std::nullopt;
  errno = 0;
  const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
  if (errno == ERANGE) return std::nullopt;
  return value;
}

double parse_real(const std::string& field, const std::string& text) {
  if (const auto value = strict_real(text)) return *value;
  throw std::invalid_argument(field + ": must be a finite decimal number (such as 0.1 or 1e-4), got '" + text + "'");
}

long long parse_integer(const std::string& field, const std::string& text) {
  if (const auto value = strict_integer(text)) return *value;
  throw std::invalid_argument(field + ": must be a decimal integer (such as 5), got '" + text + "'");
}

std::uint64_t parse_unsigned(const std::string& field, const std::string& text) {
  if (const auto value = strict_unsigned(text)) return *value;
  throw std::invalid_argument(field + ": must be an integer in [0, 2^64 - 1 = 18446744073709551615], got '" + text +
                              "'");
}

std::string shortest_text(double value) {
  char text[32];
  // From 12 significant digits: as short as a person writes it (%g drops trailing zeros), without
  // the exponent form %g takes for short precisions ("1e+02" for 100).
  for (int precision = 12; precision <= 17; ++precision) {
    std::snprintf(text, sizeof(text), "%.*g", precision, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

}  // namespace base
}  // namespace pomdp_rl
