// The logger: records the run to a bag with rosbag's C++ API. In the graph's nodelet manager it
// receives every message without serialisation or loss (unbounded queues, one thread, so each
// topic keeps its order); the bag is closed when the logger is unloaded: at a normal end, on
// Ctrl-C, and when another node of the graph fails.
//
// Every message is recorded at its simulation time (its header's stamp; /clock's clock), so the
// bag's clock is the run's one simulated clock, training and evaluation alike: a bag of N
// simulated steps lasts N x dt, and `rosbag play --clock` replays the run at physical speed.
//
// Parameters (private): bag (the file, required), config (a file copied beside the bag when the
// bag closes, normally the run's config.yaml; skipped when it is already in the same folder).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <rosbag/bag.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <filesystem>
#include <map>
#include <mutex>

#include "pomdp_rl/Action.h"
#include "pomdp_rl/EpisodeSummary.h"
#include "pomdp_rl/EvaluationSummary.h"
#include "pomdp_rl/Observation.h"
#include "pomdp_rl/ros/graph_exit.h"

namespace pomdp_rl {
namespace ros_graph {
namespace fs = std::filesystem;
namespace {

// The simulation time a message carries (zero for one that carries none).
template <class M>
ros::Time stamp_of(const M& m) { return m.header.stamp; }
ros::Time stamp_of(const rosgraph_msgs::Clock& m) { return m.clock; }
ros::Time stamp_of(const tf2_msgs::TFMessage& m) { return m.transforms.empty() ? ros::Time() : m.transforms[0].header.stamp; }
ros::Time stamp_of(const visualization_msgs::MarkerArray& m) {
  return m.markers.empty() ? ros::Time() : m.markers[0].header.stamp;
}

}  // namespace

class BagLoggerNodelet : public nodelet::Nodelet {
 public:
  ~BagLoggerNodelet() override { close(); }

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("bag", path_, "");
    pnh.param<std::string>("config", config_, "");
    try {
      if (path_.empty()) throw std::invalid_argument("bag: the file to record to is required");
      const fs::path folder = fs::path(path_).parent_path();
      if (!folder.empty()) fs::create_directories(folder);
      bag_.open(path_, rosbag::bagmode::Write);
    } catch (const std::exception& e) {
      NODELET_ERROR("logger: cannot record to '%s': %s", path_.c_str(), e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    open_ = true;
    ros::NodeHandle& nh = getNodeHandle();
    record<Observation>(nh, "sim/observation");
    record<Observation>(nh, "agent/observation");
    record<Action>(nh, "agent/action");
    record<sensor_msgs::JointState>(nh, "sim/joint_states");
    record<tf2_msgs::TFMessage>(nh, "/tf");
    record<visualization_msgs::MarkerArray>(nh, "sim/markers");
    record<EpisodeSummary>(nh, "agent/episode");
    record<EvaluationSummary>(nh, "agent/evaluation");
    record<rosgraph_msgs::Clock>(nh, "/clock");
    NODELET_INFO("logger: recording %zu topics to %s", subscribers_.size(), path_.c_str());
    // logger/ready (latched) says when every topic is connected; an agent started with
    // ~wait_for_logger waits for it, so the bag holds the run from its first message.
    ready_pub_ = nh.advertise<std_msgs::Bool>("logger/ready", 1, true);
    ready_timer_ = nh.createWallTimer(ros::WallDuration(0.01), [this](const ros::WallTimerEvent&) {
      for (const auto& s : subscribers_)
        if (s.getNumPublishers() == 0) return;
      std_msgs::Bool ready;
      ready.data = true;
      ready_pub_.publish(ready);
      ready_timer_.stop();
    });
  }

  template <class M>
  void record(ros::NodeHandle& nh, const std::string& topic) {
    const std::string name = nh.resolveName(topic);
    subscribers_.push_back(nh.subscribe<M>(
        topic, 0 /* unbounded: nothing is dropped */,
        [this, name](const boost::shared_ptr<const M>& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!open_) return;
          const ros::Time stamp = stamp_of(*m);
          // A bag's times are strictly positive; a message without a time takes the latest one.
          if (stamp > latest_) latest_ = stamp;
          bag_.write(name, stamp.isZero() ? std::max(latest_, ros::Time(0, 1)) : stamp, *m);
          ++counts_[name];
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
  }

  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_) return;
    open_ = false;
    subscribers_.clear();
    bag_.close();
    std::string summary;
    for (const auto& kv : counts_) summary += " " + kv.first + ":" + std::to_string(kv.second);
    ROS_INFO("logger: closed %s (messages%s)", path_.c_str(), summary.c_str());
    if (!config_.empty() && fs::exists(config_) &&
        fs::absolute(config_).parent_path() != fs::absolute(path_).parent_path()) {
      const fs::path beside = fs::path(path_).replace_extension(".config.yaml");
      fs::copy_file(config_, beside, fs::copy_options::overwrite_existing);
    }
  }

  std::string path_, config_;
  rosbag::Bag bag_;
  bool open_ = false;
  std::mutex mutex_;
  std::map<std::string, long> counts_;
  ros::Time latest_;  // the latest simulation time recorded
  std::vector<ros::Subscriber> subscribers_;
  ros::Publisher ready_pub_;
  ros::WallTimer ready_timer_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::BagLoggerNodelet, nodelet::Nodelet)
