// pomdp_rl/Ghost: the robot as the agent sees it. For each (degraded) Observation on
// observation_topic it poses a copy of the task's model from the observation's position entries
// (robot::ObservationGhost: the root's unobserved x, Ant's x and y, from the true state, every
// other coordinate as the observation says it) and publishes the geoms as a MarkerArray on
// markers_topic, drawn in one translucent colour, at the stamp of the observation. The true state
// comes from the simulator's sim/joint_states (and sim/odometry for Ant), paired by stamp, so the
// ghost works wherever those come from: the live graph or a bag's replay.
//
// Parameters (private): those of JointStateInput (task, model_path, joint_states_topic
// (sim/joint_states), odometry_topic (sim/odometry), sync_tolerance), observation_topic
// (agent/observation), markers_topic (agent/ghost_markers), marker_rate (30 Hz of simulated time,
// the simulator's rule, so that the ghost and sim/markers share their stamps; 0: every
// observation), frame_id (world), color ("0.2 0.6 1.0"), alpha (0.4), offset_y (0 m: drawn over
// the robot; e.g. 1 draws it beside).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "pomdp_rl/Observation.h"
#include "pomdp_rl/robot/ghost.h"
#include "pomdp_rl/ros/graph_exit.h"
#include "pomdp_rl/ros/joint_state_input.h"
#include "pomdp_rl/ros/markers.h"
#include "pomdp_rl/ros/messages.h"
#include "pomdp_rl/ros/topic_setup.h"

namespace pomdp_rl {
namespace ros_graph {

class GhostNodelet : public nodelet::Nodelet {
 private:
  static constexpr std::size_t kKept = 1000;  // true states and observations awaiting their pair

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::string observation_topic, markers_topic, color;
    double alpha = 0.4;
    pnh.param<std::string>("observation_topic", observation_topic, "agent/observation");
    pnh.param<std::string>("markers_topic", markers_topic, "agent/ghost_markers");
    pnh.param("marker_rate", marker_rate_, 30.0);
    pnh.param<std::string>("frame_id", style_.frame_id, "world");
    pnh.param<std::string>("color", color, "0.2 0.6 1.0");
    pnh.param("alpha", alpha, 0.4);
    pnh.param("offset_y", style_.offset[1], 0.0);
    if (!pnh.hasParam("joint_states_topic")) pnh.setParam("joint_states_topic", "sim/joint_states");
    if (!pnh.hasParam("odometry_topic")) pnh.setParam("odometry_topic", "sim/odometry");
    try {
      if (!(marker_rate_ >= 0)) throw std::invalid_argument("marker_rate: must be >= 0 (0: every observation)");
      std::istringstream in(color);
      if (!(in >> style_.rgba[0] >> style_.rgba[1] >> style_.rgba[2]) || !(in >> std::ws).eof())
        throw std::invalid_argument("color: '" + color + "'; allowed: three numbers in [0, 1], \"r g b\"");
      for (int i = 0; i < 3; ++i)
        if (!(style_.rgba[i] >= 0 && style_.rgba[i] <= 1))
          throw std::invalid_argument("color: '" + color + "'; each value must be in [0, 1]");
      if (!(alpha > 0 && alpha <= 1)) throw std::invalid_argument("alpha: " + std::to_string(alpha) + "; allowed: (0, 1]");
      if (!std::isfinite(style_.offset[1])) throw std::invalid_argument("offset_y: must be finite");
      style_.rgba[3] = static_cast<float>(alpha);
      style_.recolour = true;
      style_.floor = false;
      style_.ns = "ghost";
      std::string task;
      pnh.param<std::string>("task", task, "hopper");
      std::string model_path;
      pnh.param<std::string>("model_path", model_path, "");
      ghost_ = std::make_unique<robot::ObservationGhost>(tasks::TaskConfig{task, model_path});
      input_ = std::make_unique<JointStateInput>(
          nh, pnh, task, [this](const Observation::Ptr& truth) { on_truth(truth); },
          [this](const std::string& error) {
            NODELET_ERROR_THROTTLE(1.0, "%s: the true state: %s", getName().c_str(), error.c_str());
          });
    } catch (const std::exception& e) {
      NODELET_ERROR("%s: %s", getName().c_str(), e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    observation_sub_ = set_up_topic([&] {
      return nh.subscribe(observation_topic, 1000, &GhostNodelet::on_observation, this,
                          ros::TransportHints().tcpNoDelay());
    });
    // The markers are offered only once both inputs are connected: a logger that waits for its
    // topics' publishers (ghost:=true) then knows the ghost sees the run from its first step, and
    // draws on the simulator's marker stamps from the first one on.
    connect_timer_ = nh.createWallTimer(ros::WallDuration(0.01), [this, markers_topic](const ros::WallTimerEvent&) {
      if (observation_sub_.getNumPublishers() == 0 || !input_->connected()) return;
      ros::Publisher publisher = set_up_topic(
          [&] { return getNodeHandle().advertise<visualization_msgs::MarkerArray>(markers_topic, 100); });
      std::lock_guard<std::mutex> lock(mutex_);
      markers_pub_ = publisher;
      connect_timer_.stop();
    });
    NODELET_INFO("%s: %s posed from %s (the root from %s) -> %s", getName().c_str(), ghost_->spec().name.c_str(),
                 nh.resolveName(observation_topic).c_str(), input_->topics().c_str(),
                 nh.resolveName(markers_topic).c_str());
  }

  // Called by the JointStateInput with its observer's state read (its qpos is the true state).
  void on_truth(const Observation::Ptr& truth) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time stamp = truth->header.stamp;
    const auto waiting = pending_.find(stamp);
    if (waiting != pending_.end()) {
      draw(*waiting->second, input_->observer().qpos());
      pending_.erase(waiting);
      return;
    }
    truth_[stamp] = input_->observer().qpos();
    if (truth_.size() > kKept) truth_.erase(truth_.begin());
  }

  void on_observation(const Observation::ConstPtr& observation) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time stamp = observation->header.stamp;
    // The simulator's rule for its markers, on the same stamps, so both arrays come together.
    if (marker_rate_ > 0 && !last_drawn_.isZero() && (stamp - last_drawn_).toSec() < 1.0 / marker_rate_ - 1e-9 &&
        stamp >= last_drawn_)
      return;
    last_drawn_ = stamp;
    const auto truth = truth_.find(stamp);
    if (truth != truth_.end()) {
      draw(*observation, truth->second);
      truth_.erase(truth_.begin(), std::next(truth));
      return;
    }
    pending_[stamp] = observation;
    if (pending_.size() > kKept) pending_.erase(pending_.begin());
  }

  void draw(const Observation& observation, const std::vector<double>& true_qpos) {
    try {
      if (observation.entry_names != layout_names_ || observation.entry_kinds != layout_kinds_) {
        layout_ = layout_of(observation.entry_names, observation.entry_kinds);
        layout_names_ = observation.entry_names;
        layout_kinds_ = observation.entry_kinds;
      }
      const mjData& d = ghost_->pose(layout_, observation.observation, true_qpos.data());
      if (markers_pub_) markers_pub_.publish(geom_markers(ghost_->model(), &d, observation.header.stamp, style_));
    } catch (const std::exception& e) {
      layout_names_.clear();
      NODELET_ERROR_THROTTLE(1.0, "%s: observation of stamp %.6f not drawn: %s", getName().c_str(),
                             observation.header.stamp.toSec(), e.what());
    }
  }

  std::unique_ptr<robot::ObservationGhost> ghost_;
  MarkerStyle style_;
  double marker_rate_ = 30;
  std::mutex mutex_;
  ros::Time last_drawn_;  // the stamp of the last observation chosen to be drawn
  std::map<ros::Time, std::vector<double>> truth_;       // true qpos by stamp, awaiting the observation
  std::map<ros::Time, Observation::ConstPtr> pending_;   // chosen observations awaiting the true state
  base::ObservationLayout layout_;
  std::vector<std::string> layout_names_;
  std::vector<std::uint8_t> layout_kinds_;
  ros::Publisher markers_pub_;  // advertised once the inputs are connected
  ros::WallTimer connect_timer_;
  std::unique_ptr<JointStateInput> input_;
  ros::Subscriber observation_sub_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::GhostNodelet, nodelet::Nodelet)
