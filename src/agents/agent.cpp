#include "pomdp_rl/agents/agent.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

namespace pomdp_rl {
namespace agents {
namespace {

std::string shown(double value) { return YAML::Dump(YAML::Node(value)); }  // .nan, .inf, 0.001

}  // namespace

void require_positive(const std::string& field, double value) {
  if (!(value > 0)) throw std::invalid_argument(field + ": must be > 0, got " + shown(value));
  if (!std::isfinite(value)) throw std::invalid_argument(field + ": must be finite, got " + shown(value));
}

void require_at_least(const std::string& field, long value, long least) {
  if (value < least)
    throw std::invalid_argument(field + ": must be >= " + std::to_string(least) + ", got " + std::to_string(value));
}

void require_unit_interval(const std::string& field, double value) {
  if (!(value >= 0 && value <= 1)) throw std::invalid_argument(field + ": must be in [0, 1], got " + shown(value));
}

void require_in_range(const std::string& field, double value, double low, double high) {
  if (!(value >= low && value <= high))
    throw std::invalid_argument(field + ": must be in [" + shown(low) + ", " + shown(high) + "], got " + shown(value));
}

void require_layers(const std::vector<int>& hidden) {
  if (hidden.empty()) throw std::invalid_argument("hidden: needs at least one layer");
  std::string sizes;
  for (int units : hidden) sizes += (sizes.empty() ? "" : ", ") + std::to_string(units);
  for (int units : hidden)
    if (units < 1) throw std::invalid_argument("hidden: every layer needs at least 1 unit, got [" + sizes + "]");
}

}  // namespace agents
}  // namespace pomdp_rl
