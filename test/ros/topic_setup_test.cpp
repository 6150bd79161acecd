// set_up_topic on a real roscore: a topic advertised in one thread while another thread of the
// same process subscribes to it, as the graph's nodelets do in the manager, is linked once, and
// each message arrives once. Without the lock, roscpp linked 93 of 100 such pairs twice.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/UInt64.h>

#include <atomic>
#include <string>
#include <thread>

#include "pomdp_rl/ros/topic_setup.h"

namespace {

using pomdp_rl::ros_graph::set_up_topic;

// Waits up to a second of wall time for `done`.
template <class Done>
bool wait_for(Done done) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(1.0);
  while (!done() && ros::WallTime::now() < deadline) ros::WallDuration(0.001).sleep();
  return done();
}

TEST(TopicSetup, AConcurrentAdvertiseAndSubscribeInOneProcessLinkOnce) {
  ros::NodeHandle nh;
  constexpr int kPairs = 100;
  int linked_twice = 0, received_twice = 0, unlinked = 0;
  for (int i = 0; i < kPairs; ++i) {
    const std::string topic = "topic_setup_test_" + std::to_string(i);
    std::atomic<int> received{0};
    const boost::function<void(const std_msgs::UInt64::ConstPtr&)> on_message =
        [&received](const std_msgs::UInt64::ConstPtr&) { ++received; };
    ros::Subscriber subscriber;
    ros::Publisher publisher;
    std::atomic<bool> go{false};
    std::thread subscribing([&] {
      while (!go) std::this_thread::yield();
      subscriber = set_up_topic([&] { return nh.subscribe<std_msgs::UInt64>(topic, 10, on_message); });
    });
    std::thread advertising([&] {
      while (!go) std::this_thread::yield();
      publisher = set_up_topic([&] { return nh.advertise<std_msgs::UInt64>(topic, 10); });
    });
    go = true;
    subscribing.join();
    advertising.join();
    if (!wait_for([&] { return subscriber.getNumPublishers() > 0; })) {
      ++unlinked;
      continue;
    }
    // A duplicate link, if roscpp made one, is there by now: both are made inside the two calls.
    if (subscriber.getNumPublishers() > 1) ++linked_twice;
    publisher.publish(std_msgs::UInt64());
    wait_for([&] { return received > 0; });
    ros::WallDuration(0.02).sleep();  // time for a second copy to arrive
    if (received != 1) ++received_twice;
  }
  EXPECT_EQ(unlinked, 0);
  EXPECT_EQ(linked_twice, 0) << "of " << kPairs << " pairs";
  EXPECT_EQ(received_twice, 0) << "of " << kPairs << " pairs";
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "topic_setup_test");
  ros::AsyncSpinner spinner(2);  // the callbacks run on threads of their own, as in the manager
  spinner.start();
  return RUN_ALL_TESTS();
}
