// A lockstep topic has exactly one publisher: the node before this one in the graph. When the
// launch names that node (`expected`), only its messages are used from the start; otherwise the
// first node a message comes from is the topic's publisher. A message from any other node (a
// stray publisher, or a stage left running by an earlier run on the same roscore, even one that
// was publishing before the run began) is an intruder's: it is never used, and the graph stops
// with exit code 1, naming the intruder.
#pragma once

#include <string>

namespace pomdp_rl {
namespace ros_graph {

class SinglePublisher {
 public:
  explicit SinglePublisher(std::string topic, std::string expected = "")
      : topic_(std::move(topic)), publisher_(std::move(expected)) {}

  // True when a message from `caller_id` may be used; false for an intruder's, once the error
  // has been logged and the graph asked to stop. Called from one thread at a time.
  bool accept(const std::string& caller_id);

 private:
  std::string topic_;
  std::string publisher_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl
