// The logger: records the run to a bag with rosbag's C++ API. In the graph's nodelet manager it
// receives every message without serialisation or loss (unbounded queues, one thread, so each
// topic keeps its order); the bag is closed when the logger is unloaded: at a normal end, on
// Ctrl-C, and when another node of the graph fails.
//
// Every message is recorded at its simulation time (its header's stamp; /clock's clock), so the
// bag's clock is the run's one simulated clock, training and evaluation alike: a bag of N
// simulated steps lasts N x dt, and `rosbag play --clock` replays the run at physical speed.
//
// Parameters (private): bag (the file, required; one that exists already is refused, never
// overwritten), config (a file copied beside the bag when the bag closes, normally the run's
// config.yaml; skipped when it is already in the same folder),
// record (the topics to record, separated by spaces or commas, each as in kTopics with or without
// its leading '/'; empty: the default ones), ghost (false; true adds agent/ghost_markers to the
// default topics), record_every (1; N > 1 records the training episodes whose number is a
// multiple of N, and every evaluation episode, whole: each step's messages of every topic, and
// always the episode and evaluation summaries). A topic not in kTopics, or a record_every below
// 1, stops the graph at start with exit code 2, naming it.
//
// Decimation decides by stamp: every message of a step carries that step's stamp, and the step's
// sim/observation says its episode. Topics arrive in no fixed order across one another, so a
// message whose step is not known yet waits until its sim/observation comes.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <rosbag/bag.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/UInt64.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>
#include <mutex>

#include "pomdp_rl/Action.h"
#include "pomdp_rl/EpisodeSummary.h"
#include "pomdp_rl/EvaluationSummary.h"
#include "pomdp_rl/Observation.h"
#include "pomdp_rl/ros/graph_exit.h"
#include "pomdp_rl/ros/topic_setup.h"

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

// The topics the logger knows: name (as resolved in the run's namespace), and whether it is
// recorded by default. agent/ghost_markers comes with ~ghost.
struct KnownTopic {
  const char* name;
  bool by_default;
};
const KnownTopic kTopics[] = {
    {"sim/observation", true}, {"agent/observation", true},   {"agent/action", true},   {"sim/joint_states", true},
    {"/tf", true},             {"/tf_static", true},          {"sim/markers", true},   {"agent/ghost_markers", false},
    {"agent/episode", true},   {"agent/evaluation", true},    {"/clock", true},
};

std::string known_topics() {
  std::string text;
  for (const KnownTopic& t : kTopics) text += (text.empty() ? "" : ", ") + std::string(t.name);
  return text;
}

std::string without_slash(const std::string& topic) { return !topic.empty() && topic[0] == '/' ? topic.substr(1) : topic; }

// The topics of a record list, in kTopics' order; throws std::invalid_argument naming an unknown one.
std::vector<std::string> record_list(const std::string& text, bool ghost) {
  std::vector<std::string> wanted;
  std::string word;
  for (char c : text + " ") {
    if (c == ' ' || c == ',' || c == '\t' || c == '\n' || c == '[' || c == ']') {
      if (!word.empty()) wanted.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  for (const std::string& w : wanted) {
    bool known = false;
    for (const KnownTopic& t : kTopics) known = known || without_slash(w) == without_slash(t.name);
    if (!known) throw std::invalid_argument("record: unknown topic '" + w + "'; known: " + known_topics());
  }
  std::vector<std::string> topics;
  for (const KnownTopic& t : kTopics) {
    bool chosen = wanted.empty() ? t.by_default || (ghost && std::string(t.name) == "agent/ghost_markers") : false;
    for (const std::string& w : wanted) chosen = chosen || without_slash(w) == without_slash(t.name);
    if (chosen) topics.push_back(t.name);
  }
  return topics;
}

}  // namespace

class BagLoggerNodelet : public nodelet::Nodelet {
 public:
  ~BagLoggerNodelet() override {
    stop_if_unloaded_from_outside(getName());
    close();
  }

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("bag", path_, "");
    pnh.param<std::string>("config", config_, "");
    std::string record_text;
    bool ghost = false;
    pnh.param<std::string>("record", record_text, "");
    pnh.param("ghost", ghost, false);
    pnh.param("record_every", record_every_, 1);
    std::vector<std::string> topics;
    try {
      topics = record_list(record_text, ghost);
      if (record_every_ < 1)
        throw std::invalid_argument("record_every: must be an integer >= 1 (1: every episode), got " +
                                    std::to_string(record_every_));
    } catch (const std::exception& e) {
      NODELET_ERROR("logger: %s", e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    try {
      if (path_.empty()) throw std::invalid_argument("bag: the file to record to is required");
      const fs::path folder = fs::path(path_).parent_path();
      if (!folder.empty()) fs::create_directories(folder);
      // Never over a recording: a re-run into a finished run's folder would otherwise destroy its bag.
      if (fs::exists(fs::symlink_status(path_)))
        throw std::invalid_argument("it exists already (a run's recording is never overwritten); give another "
                                    "folder (out:=), or move the bag away first");
      bag_.open(path_, rosbag::bagmode::Write);
    } catch (const std::exception& e) {
      NODELET_ERROR("logger: cannot record to '%s': %s", path_.c_str(), e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    open_ = true;
    ros::NodeHandle& nh = getNodeHandle();
    // logger/summaries (latched): how many episode and evaluation summaries the bag holds; the
    // agent waits for its own count before it ends the run, so that the last summary, still in
    // flight when a run in separate processes ends, is not lost.
    summaries_pub_ = set_up_topic([&] { return nh.advertise<std_msgs::UInt64>("logger/summaries", 1, true); });
    summary_topics_[0] = nh.resolveName("agent/episode");
    summary_topics_[1] = nh.resolveName("agent/evaluation");
    std::string names;
    for (const std::string& topic : topics) {
      names += " " + topic;
      if (topic == "sim/observation" || topic == "agent/observation") record<Observation>(nh, topic);
      else if (topic == "agent/action") record<Action>(nh, topic);
      else if (topic == "sim/joint_states") record<sensor_msgs::JointState>(nh, topic);
      else if (topic == "/tf" || topic == "/tf_static") record<tf2_msgs::TFMessage>(nh, topic);
      else if (topic == "sim/markers" || topic == "agent/ghost_markers") record<visualization_msgs::MarkerArray>(nh, topic);
      else if (topic == "agent/episode") record<EpisodeSummary>(nh, topic);
      else if (topic == "agent/evaluation") record<EvaluationSummary>(nh, topic);
      else if (topic == "/clock") record<rosgraph_msgs::Clock>(nh, topic);
    }
    // A summary topic left out of the bag is still counted on logger/summaries.
    const auto recorded = [&](const std::string& topic) { return std::find(topics.begin(), topics.end(), topic) != topics.end(); };
    if (!recorded("agent/episode")) count_only<EpisodeSummary>(nh, "agent/episode");
    if (!recorded("agent/evaluation")) count_only<EvaluationSummary>(nh, "agent/evaluation");
    if (record_every_ > 1) {
      steps_sub_ = set_up_topic([&] {
        return nh.subscribe<Observation>(
            "sim/observation", 0, [this](const Observation::ConstPtr& o) { decide(*o); }, ros::VoidConstPtr(),
            ros::TransportHints().tcpNoDelay());
      });
      names += " (training episodes: every " + std::to_string(record_every_) + ")";
    }
    NODELET_INFO("logger: recording %zu topics to %s:%s", subscribers_.size(), path_.c_str(), names.c_str());
    // logger/ready (latched) says when every topic is connected; an agent started with
    // ~wait_for_logger waits for it, so the bag holds the run from its first message.
    ready_pub_ = set_up_topic([&] { return nh.advertise<std_msgs::Bool>("logger/ready", 1, true); });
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
    using Callback = boost::function<void(const boost::shared_ptr<const M>&)>;
    const Callback on_message = [this, name](const boost::shared_ptr<const M>& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!open_) return;
      const ros::Time stamp = stamp_of(*m);
      const bool summary = name == summary_topics_[0] || name == summary_topics_[1];
      if (record_every_ == 1 || summary || stamp.isZero()) return write(name, stamp, *m);
      const auto decided = keep_.find(stamp);
      if (decided == keep_.end())
        waiting_.emplace(stamp, [this, name, stamp, m](bool keep) {
          if (keep) write(name, stamp, *m);
        });
      else if (decided->second)
        write(name, stamp, *m);
    };
    subscribers_.push_back(set_up_topic([&] {
      return nh.subscribe<M>(topic, 0 /* unbounded: nothing is dropped */, on_message, ros::VoidConstPtr(),
                             ros::TransportHints().tcpNoDelay());
    }));
  }

  template <class M>
  void count_only(ros::NodeHandle& nh, const std::string& topic) {
    count_subs_.push_back(set_up_topic([&] {
      return nh.subscribe<M>(topic, 0, [this](const boost::shared_ptr<const M>&) {
        std::lock_guard<std::mutex> lock(mutex_);
        count_summary();
      });
    }));
  }

  template <class M>
  void write(const std::string& name, const ros::Time& stamp, const M& m) {
    // A bag's times are strictly positive; a message without a time takes the latest one.
    if (stamp > latest_) latest_ = stamp;
    bag_.write(name, stamp.isZero() ? std::max(latest_, ros::Time(0, 1)) : stamp, m,
               name == "/tf_static" ? latched_connection(m) : nullptr);
    ++counts_[name];
    if (name == summary_topics_[0] || name == summary_topics_[1]) count_summary();
  }

  // The connection header of a latched topic, as `rosbag record` keeps it: `rosbag play` then
  // latches the topic's last message, so a replay delivers /tf_static to nodes (rviz, tf
  // listeners) that subscribe after it was played.
  template <class M>
  boost::shared_ptr<ros::M_string> latched_connection(const M& m) {
    auto header = boost::make_shared<ros::M_string>();
    (*header)["type"] = ros::message_traits::datatype(m);
    (*header)["md5sum"] = ros::message_traits::md5sum(m);
    (*header)["message_definition"] = ros::message_traits::definition(m);
    (*header)["callerid"] = ros::this_node::getName();
    (*header)["latching"] = "1";
    return header;
  }

  void count_summary() {
    std_msgs::UInt64 recorded;
    recorded.data = ++summaries_;
    summaries_pub_.publish(recorded);
  }

  // The step of `o` is recorded when it belongs to an evaluation or to every record_every-th
  // training episode; the messages that waited for it are written or dropped.
  void decide(const Observation& o) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_) return;
    const bool keep = o.evaluation || o.episode % record_every_ == 0;
    keep_[o.header.stamp] = keep;
    const auto range = waiting_.equal_range(o.header.stamp);
    for (auto it = range.first; it != range.second; ++it) it->second(keep);
    waiting_.erase(range.first, range.second);
    // Stamps only grow: a step's messages come within a few steps of its observation.
    while (keep_.size() > 10000) keep_.erase(keep_.begin());
  }

  void close() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!open_) return;
    open_ = false;
    subscribers_.clear();
    count_subs_.clear();
    steps_sub_.shutdown();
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
  std::vector<ros::Subscriber> subscribers_, count_subs_;
  int record_every_ = 1;
  std::map<ros::Time, bool> keep_;                                  // stamp: its step is recorded
  std::multimap<ros::Time, std::function<void(bool)>> waiting_;     // messages of steps not decided yet
  ros::Subscriber steps_sub_;                                       // sim/observation, for the decisions
  std::string summary_topics_[2];                                   // never decimated
  ros::Publisher ready_pub_, summaries_pub_;
  std::uint64_t summaries_ = 0;  // episode and evaluation summaries written
  ros::WallTimer ready_timer_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::BagLoggerNodelet, nodelet::Nodelet)
