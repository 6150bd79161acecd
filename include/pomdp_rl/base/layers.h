// The namespaces of the ROS-free layers, one per folder, bottom to top. Each sees the names of
// the layers below it, the ones its folder may include (test/check_layers.py) and its library
// links, so that code in a layer names what lies below without a qualification.
#pragma once

namespace pomdp_rl {
namespace base {}
namespace tasks { using namespace base; }
namespace degradation { using namespace base; }
namespace environment { using namespace tasks; using namespace degradation; }
namespace robot { using namespace environment; }
namespace learning { using namespace base; }
namespace agents { using namespace learning; }
namespace training { using namespace agents; using namespace robot; }
}  // namespace pomdp_rl
