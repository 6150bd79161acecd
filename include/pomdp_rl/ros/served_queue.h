// Lockstep messages without the nodelet manager's hand-offs.
//
// In a nodelet manager a subscription's callback travels from the publishing thread to the
// manager's dispatch thread and from there to a worker thread: two wake-ups of sleeping threads
// per message, and a lockstep step crosses three nodes in turn. A node's lockstep input served
// by a thread of its own costs at most one wake-up, and none while that thread polls: after each
// message it polls for `spin` before it sleeps, because in lockstep the next message usually
// follows within tens of microseconds while a wake-up costs about as much again.
#pragma once

#include <ros/callback_queue.h>

#include <atomic>
#include <chrono>
#include <thread>

namespace pomdp_rl {
namespace ros_graph {

// The nodes' default for their ~spin_us parameter.
constexpr int kDefaultSpinMicroseconds = 100;

// Calls the callbacks that have arrived on `queue`. When none has, polls it for up to `spin`
// and then sleeps on it for up to `wait`.
void serve_arrivals(ros::CallbackQueue& queue, std::chrono::microseconds spin, ros::WallDuration wait);

// A callback queue served by a thread of its own. Subscribe through a NodeHandle whose callback
// queue is get(); start() once the subscriptions exist. Callbacks run one at a time, in order.
class ServedQueue {
 public:
  ~ServedQueue() { stop(); }

  ros::CallbackQueue* get() { return &queue_; }
  void start(std::chrono::microseconds spin);
  // Returns once the thread has finished its callback and ended. The owner calls it before
  // anything the callbacks use is destroyed; the queue itself lives on until the subscriptions
  // on it are gone (declare the ServedQueue before them).
  void stop();

 private:
  ros::CallbackQueue queue_;
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl
