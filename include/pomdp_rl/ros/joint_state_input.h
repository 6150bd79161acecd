// A task's Observation from a robot's sensor_msgs/JointState and, for a floating-base task (Ant),
// its root's nav_msgs/Odometry: the ROS side of robot::JointStateObserver, shared by the
// JointStateAdapter and Policy nodelets.
//
// Parameters (private): task (hopper; the Policy takes its file's), model_path (""),
// joint_states_topic (joint_states), odometry_topic (odometry), sync_tolerance (0.005 s).
// A joint state and an odometry message belong together when their stamps differ by at most
// sync_tolerance; each joint state gives at most one observation, built once both have come (in
// whichever order they arrive). A task without a free joint reads joint states alone.
#pragma once

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include "pomdp_rl/Observation.h"
#include "pomdp_rl/robot/joint_state_observer.h"

namespace pomdp_rl {
namespace ros_graph {

class JointStateInput {
 public:
  using ObservationCallback = std::function<void(const Observation::Ptr&)>;
  using ErrorCallback = std::function<void(const std::string&)>;

  // Reads the parameters and subscribes; `task` overrides ~task when not empty. Throws
  // std::invalid_argument naming a bad parameter (unknown task, a negative tolerance).
  JointStateInput(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& task, ObservationCallback on_observation,
                  ErrorCallback on_error);

  const robot::JointStateObserver& observer() const { return *observer_; }
  std::string topics() const;  // for the start-up log line
  // Every topic it reads has a publisher connected.
  bool connected() const;
  // Starts a new episode: the next observation is step 0 of episode + 1, so that an observer
  // downstream (the Policy's) starts anew, as it does at a simulator's reset. Safe to call from
  // the observation callback.
  void begin_episode();

 private:
  void on_joint_state(const sensor_msgs::JointState::ConstPtr& message);
  void on_odometry(const nav_msgs::Odometry::ConstPtr& message);
  void emit_if_paired();  // with mutex_ held

  std::unique_ptr<robot::JointStateObserver> observer_;
  ObservationCallback on_observation_;
  ErrorCallback on_error_;
  double sync_tolerance_ = 0.005;
  std::string joint_topic_, odometry_topic_;
  std::mutex mutex_;
  sensor_msgs::JointState::ConstPtr joints_;  // the latest
  nav_msgs::Odometry::ConstPtr odometry_;     // the latest
  bool joints_used_ = true;                   // the latest joint state has given its observation
  unsigned episode_ = 0, step_ = 0;            // the episode, and its observations given so far
  std::atomic<bool> restart_{false};           // begin_episode() asked for a new episode
  Observation layout_;                         // the task's entry names and kinds
  degradation::JointArrays arrays_;                   // scratch
  ros::Subscriber joint_sub_, odometry_sub_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl
