// The degradation nodelets: one per stage of the core's transforms (pomdp_rl/VelocityStrip,
// Noise, Flicker, Dropout, Delay) and pomdp_rl/PassThrough for the fully observed variant. Each
// transforms only the observation vector and its layout and passes every other field on.
//
// Like the in-process chain, a stage keeps one instance per role ("train", "eval"), seeded from
// the run seed with the stream name "<role>/degrade/<index>/<stage>", and begins an episode at
// each step-0 observation; so the graph gives the in-process trainer's observations exactly.
//
// Parameters (private): seed, index (its place in the chain), input_topic, output_topic, and
// the stage's own (sigma, p or k). Noise sigma and the probabilities can be changed at run time
// with dynamic_reconfigure; a change applies from the next message on.
//
// With ~message:=joint_states the same stage runs on sensor_msgs/JointState instead (a robot's,
// Gazebo's or the simulator's /joint_states): the core's JointStateStage maps the ~arrays
// (position, velocity, effort: the present ones of those listed) to the entries every stage
// knows, by kind, runs the stage and maps its output back, keeping the header, the names and
// their order. There is one role, seeded "train/degrade/<index>/<stage>", whose episode begins at
// the first message. A message whose arrays disagree with its names, or whose names or present
// arrays differ from the first message's, is dropped with an error naming it.
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <memory>
#include <mutex>

#include "pomdp_rl/NoiseConfig.h"
#include "pomdp_rl/Observation.h"
#include "pomdp_rl/ProbabilityConfig.h"
#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/degradation/joint_states.h"
#include "pomdp_rl/ros/graph_exit.h"
#include "pomdp_rl/ros/messages.h"
#include "pomdp_rl/ros/served_queue.h"
#include "pomdp_rl/ros/single_publisher.h"

namespace pomdp_rl {
namespace ros_graph {

class DegradationNodelet : public nodelet::Nodelet {
 public:
  // `stage` is the core's stage name ("rv", "rn", ...), empty for the pass-through.
  explicit DegradationNodelet(const std::string& stage) : stage_name_(stage) {}
  ~DegradationNodelet() override { inbox_.stop(); }

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    int seed = 0, index = 0, spin_us = 0;
    std::string input, output;
    pnh.param("seed", seed, 0);
    pnh.param("index", index, 0);
    pnh.param("spin_us", spin_us, kDefaultSpinMicroseconds);
    pnh.param<std::string>("input_topic", input, "sim/observation");
    pnh.param<std::string>("output_topic", output, "agent/observation");
    std::string message, arrays;
    pnh.param<std::string>("message", message, "observation");
    pnh.param<std::string>("arrays", arrays, "position,velocity,effort");
    try {
      if (message != "observation" && message != "joint_states")
        throw std::invalid_argument("message: '" + message + "'; allowed: observation, joint_states");
      joint_states_ = message == "joint_states";
      joint_arrays_ = core::parse_joint_arrays(arrays);
      if (seed < 0) throw std::invalid_argument("seed: " + std::to_string(seed) + "; allowed: an integer >= 0");
      if (index < 0) throw std::invalid_argument("index: " + std::to_string(index) + "; allowed: an integer >= 0");
      if (spin_us < 0) throw std::invalid_argument("spin_us: " + std::to_string(spin_us) + "; allowed: an integer >= 0");
      if (!stage_name_.empty()) {
        spec_.name = stage_name_;
        for (const auto& parameter : core::stage_parameters().at(stage_name_)) {
          double value = parameter.second;
          pnh.param(parameter.first, value, value);
          spec_.params[parameter.first] = value;
          pnh.setParam(parameter.first, value);  // the reconfigure server starts from it, not its own default
        }
        core::make_stage(spec_);  // checks the values (p in [0, 1], sigma >= 0, ...), naming the field
      }
    } catch (const std::exception& e) {
      NODELET_ERROR("%s: %s", getName().c_str(), e.what());
      exit_graph(kGraphBadInput);
      return;
    }
    seed_ = static_cast<std::uint64_t>(seed);
    index_ = index;
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle inbox_nh = nh;  // the lockstep input, served by the inbox's own thread
    inbox_nh.setCallbackQueue(inbox_.get());
    input_publisher_ = std::make_unique<SinglePublisher>(input);
    if (joint_states_)
      input_sub_ = inbox_nh.subscribe(input, 1000, &DegradationNodelet::on_joint_state, this,
                                      ros::TransportHints().tcpNoDelay());
    else
      input_sub_ = inbox_nh.subscribe(input, 1000, &DegradationNodelet::on_observation, this,
                                      ros::TransportHints().tcpNoDelay());
    inbox_.start(std::chrono::microseconds(spin_us));
    // The output is offered only once the input is connected: so when the agent sees the last
    // stage's output, the whole chain up to the simulator is connected and nothing is lost.
    connect_timer_ = nh.createWallTimer(ros::WallDuration(0.01), [this, output](const ros::WallTimerEvent&) {
      if (input_sub_.getNumPublishers() == 0) return;
      ros::Publisher publisher = joint_states_ ? getNodeHandle().advertise<sensor_msgs::JointState>(output, 1000)
                                               : getNodeHandle().advertise<Observation>(output, 1000);
      std::lock_guard<std::mutex> lock(mutex_);  // the inbox's thread reads it
      output_pub_ = publisher;
      connect_timer_.stop();
    });
    if (stage_name_ == "rn") {
      noise_server_ = std::make_unique<dynamic_reconfigure::Server<NoiseConfig>>(reconfigure_mutex_, pnh);
      noise_server_->setCallback([this](NoiseConfig& c, uint32_t) { c.sigma = set_parameter("sigma", c.sigma); });
    } else if (stage_name_ == "flk" || stage_name_ == "rsm") {
      probability_server_ = std::make_unique<dynamic_reconfigure::Server<ProbabilityConfig>>(reconfigure_mutex_, pnh);
      probability_server_->setCallback([this](ProbabilityConfig& c, uint32_t) { c.p = set_parameter("p", c.p); });
    }
    NODELET_INFO("%s: stage %d %s on %s, %s -> %s", getName().c_str(), index_,
                 stage_name_.empty() ? "pass-through" : core::make_stage(spec_)->spec().c_str(),
                 joint_states_ ? ("joint states (" + arrays + ")").c_str() : "observations", input.c_str(),
                 output.c_str());
  }

  // Applies a run-time value the core accepts and returns it. A value the core refuses (out of
  // its range, NaN) is refused and logged, and the stage keeps its old value, which is returned
  // (and so shown by dynamic_reconfigure): nothing is clamped.
  double set_parameter(const std::string& name, double value) {
    std::lock_guard<std::mutex> lock(mutex_);
    core::StageSpec candidate = spec_;
    candidate.params[name] = value;
    try {
      core::make_stage(candidate);
    } catch (const std::invalid_argument& e) {
      const double kept = spec_.params.at(name);
      NODELET_ERROR("%s: refused %s = %g (%s); it stays %g", getName().c_str(), name.c_str(), value, e.what(), kept);
      return kept;
    }
    spec_ = candidate;
    std::vector<core::DegradationStage*> stages;
    for (auto& role : roles_)
      if (role.stage) stages.push_back(role.stage.get());
    if (joint_stage_) stages.push_back(&joint_stage_->stage());
    for (core::DegradationStage* stage : stages) {
      if (auto* noise = dynamic_cast<core::GaussianNoise*>(stage)) noise->set_sigma(value);
      if (auto* flicker = dynamic_cast<core::Flicker*>(stage)) flicker->set_p(value);
      if (auto* missing = dynamic_cast<core::SensorMissing*>(stage)) missing->set_p(value);
    }
    return value;
  }

  void on_joint_state(const ros::MessageEvent<sensor_msgs::JointState const>& event) {
    if (!input_publisher_->accept(event.getPublisherName())) return;
    const sensor_msgs::JointState::ConstPtr& in = event.getMessage();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!output_pub_) {
      NODELET_ERROR("%s: joint state before the chain was connected (seq %u) dropped", getName().c_str(),
                    in->header.seq);
      return;
    }
    if (stage_name_.empty()) {
      output_pub_.publish(in);
      return;
    }
    if (!joint_stage_) {
      std::unique_ptr<core::DegradationStage> stage = core::make_stage(spec_);
      stage->seed(core::derive_seed(seed_, role_of(false) + "/degrade/" + std::to_string(index_) + "/" + stage->name()));
      joint_stage_ = std::make_unique<core::JointStateStage>(std::move(stage), joint_arrays_);
    }
    joint_in_.name = in->name;
    joint_in_.position = in->position;
    joint_in_.velocity = in->velocity;
    joint_in_.effort = in->effort;
    sensor_msgs::JointState::Ptr out(new sensor_msgs::JointState);
    out->header = in->header;
    try {
      joint_stage_->apply(joint_in_, joint_out_);
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(1.0, "%s: joint state dropped (seq %u, stamp %.6f): %s", getName().c_str(), in->header.seq,
                             in->header.stamp.toSec(), e.what());
      return;
    }
    out->name.swap(joint_out_.name);
    out->position.swap(joint_out_.position);
    out->velocity.swap(joint_out_.velocity);
    out->effort.swap(joint_out_.effort);
    output_pub_.publish(out);
  }


  void on_observation(const ros::MessageEvent<Observation const>& event) {
    if (!input_publisher_->accept(event.getPublisherName())) return;
    const Observation::ConstPtr& in = event.getMessage();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!output_pub_) {
      NODELET_ERROR("%s: observation before the chain was connected (episode %u, step %u) dropped", getName().c_str(),
                    in->episode, in->step);
      return;
    }
    if (stage_name_.empty()) {  // the fully observed variant: forwarded as it came
      output_pub_.publish(in);
      return;
    }
    Role& role = roles_[in->evaluation];
    try {
      if (!role.stage) {
        role.stage = core::make_stage(spec_);
        role.input_layout = layout_of(in->entry_names, in->entry_kinds);
        role.output_layout = role.stage->configure(role.input_layout);
        role.stage->seed(core::derive_seed(seed_, role_of(in->evaluation) + "/degrade/" + std::to_string(index_) +
                                                      "/" + role.stage->name()));
        Observation layout;
        set_layout(role.output_layout, layout);
        role.output_names = layout.entry_names;
        role.output_kinds = layout.entry_kinds;
      } else if (in->step == 0) {  // a new episode: the layout must still be the same task's
        const std::string mismatch = layout_mismatch(role.input_layout, layout_of(in->entry_names, in->entry_kinds));
        if (!mismatch.empty()) throw std::invalid_argument("observation layout changed: " + mismatch);
      }
      if (in->observation.size() != role.input_layout.size())
        throw std::invalid_argument("observation has " + std::to_string(in->observation.size()) + " entries; its layout " +
                                    std::to_string(role.input_layout.size()));
    } catch (const std::exception& e) {
      NODELET_ERROR("%s: message dropped (episode %u, step %u): %s", getName().c_str(), in->episode, in->step, e.what());
      return;
    }
    if (in->step == 0) role.stage->begin_episode();
    Observation::Ptr out(new Observation);
    out->header = in->header;
    out->episode = in->episode;
    out->step = in->step;
    out->evaluation = in->evaluation;
    role.stage->apply(in->observation, out->observation);
    out->entry_names = role.output_names;
    out->entry_kinds = role.output_kinds;
    out->reward = in->reward;
    out->original_reward = in->original_reward;
    out->terminated = in->terminated;
    out->truncated = in->truncated;
    out->unstable = in->unstable;
    output_pub_.publish(out);
  }

  struct Role {
    std::unique_ptr<core::DegradationStage> stage;  // made at the role's first message
    core::ObservationLayout input_layout, output_layout;
    std::vector<std::string> output_names;
    std::vector<std::uint8_t> output_kinds;
  };

  std::string stage_name_;
  core::StageSpec spec_;
  bool joint_states_ = false;  // ~message: joint_states
  core::JointArraySelection joint_arrays_;
  std::unique_ptr<core::JointStateStage> joint_stage_;  // made at the first joint state
  core::JointArrays joint_in_, joint_out_;              // scratch
  std::uint64_t seed_ = 0;
  int index_ = 0;
  Role roles_[2];  // [0] train, [1] eval
  std::mutex mutex_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<NoiseConfig>> noise_server_;
  std::unique_ptr<dynamic_reconfigure::Server<ProbabilityConfig>> probability_server_;
  ros::Publisher output_pub_;
  ServedQueue inbox_;  // before the subscription on it, which must go first
  std::unique_ptr<SinglePublisher> input_publisher_;  // used by the inbox's thread only
  ros::Subscriber input_sub_;
  ros::WallTimer connect_timer_;
};

class PassThroughNodelet : public DegradationNodelet {
 public:
  PassThroughNodelet() : DegradationNodelet("") {}
};
class VelocityStripNodelet : public DegradationNodelet {
 public:
  VelocityStripNodelet() : DegradationNodelet("rv") {}
};
class NoiseNodelet : public DegradationNodelet {
 public:
  NoiseNodelet() : DegradationNodelet("rn") {}
};
class FlickerNodelet : public DegradationNodelet {
 public:
  FlickerNodelet() : DegradationNodelet("flk") {}
};
class DropoutNodelet : public DegradationNodelet {
 public:
  DropoutNodelet() : DegradationNodelet("rsm") {}
};
class DelayNodelet : public DegradationNodelet {
 public:
  DelayNodelet() : DegradationNodelet("dly") {}
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::PassThroughNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::VelocityStripNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::NoiseNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::FlickerNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::DropoutNodelet, nodelet::Nodelet)
PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::DelayNodelet, nodelet::Nodelet)
