// Lists as the package's messages write them: "ant, hopper" in an error's allowed values, "a,b"
// in a CSV header.
#pragma once

#include <string>
#include <vector>

namespace pomdp_rl {
namespace base {

// The items in order with `separator` between them; "" for none.
std::string joined(const std::vector<std::string>& items, const std::string& separator = ", ");

}  // namespace base
}  // namespace pomdp_rl
