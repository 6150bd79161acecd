#include "pomdp_rl/ros/served_queue.h"

#include <sched.h>

namespace pomdp_rl {
namespace ros_graph {

void serve_arrivals(ros::CallbackQueue& queue, std::chrono::microseconds spin, ros::WallDuration wait) {
  if (spin.count() > 0 && queue.isEmpty()) {
    const auto until = std::chrono::steady_clock::now() + spin;
    // Yielding lets a thread of this graph that has work run on this core meanwhile.
    while (queue.isEmpty() && std::chrono::steady_clock::now() < until) sched_yield();
  }
  queue.callAvailable(queue.isEmpty() ? wait : ros::WallDuration(0));
}

void ServedQueue::start(std::chrono::microseconds spin) {
  thread_ = std::thread([this, spin] {
    while (!stopping_) serve_arrivals(queue_, spin, ros::WallDuration(0.05));
  });
}

void ServedQueue::stop() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
}

}  // namespace ros_graph
}  // namespace pomdp_rl
