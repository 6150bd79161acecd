// One topic set-up at a time in a process. roscpp links a subscription twice to a publisher of
// its own process when the topic is advertised in one thread while another thread subscribes to
// it: the subscribe finds the new publication and links to it, and the advertise, which waits
// for the subscribe to end, finds the new subscription and links again. Every message then
// arrives twice (a bag once held each agent/observation twice). The graph's nodelets share the
// manager's process and set up their topics from several threads (onInit, wall timers, the
// agent's thread), so each advertise and subscribe of theirs runs under one process-wide lock:
// one after the other, the two calls link each pair once.
#pragma once

#include <mutex>
#include <utility>

namespace pomdp_rl {
namespace ros_graph {

// The lock; one per process (it lives in the nodelets' shared library).
std::mutex& topic_setup_mutex();

// Runs `setup` (a call to advertise, subscribe or advertiseService) under the lock and returns
// what it returns: `pub_ = set_up_topic([&] { return nh.advertise<M>("topic", 10); });`.
template <class Setup>
auto set_up_topic(Setup&& setup) -> decltype(setup()) {
  std::lock_guard<std::mutex> lock(topic_setup_mutex());
  return std::forward<Setup>(setup)();
}

}  // namespace ros_graph
}  // namespace pomdp_rl
