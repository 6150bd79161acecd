// pomdp_rl/DegradationStage: one stage of the core's registry (~stage: rv, flk, rn, ...; mdp for
// the fully observed variant's pass-through). It transforms only the observation vector and its
// layout and passes every other field on.
//
// Like the in-process chain, a stage keeps one instance per role ("train", "eval"), seeded from
// the run seed with the stream name "<role>/degrade/<index>/<stage>", and begins an episode at
// each step-0 observation; so the graph gives the in-process trainer's observations exactly.
//
// Parameters (private): stage, seed, index (its place in the chain), input_topic, output_topic,
// and the stage's own, as the registry names them (sigma, p, k, ...). The parameters that the
// registry marks run_time can be changed with dynamic_reconfigure; a change applies from the next
// message on. The reconfigure server is the registry's: it offers those parameters with the
// core's ranges, and a value the core refuses is refused, never clamped. With ~reconfigure false
// (experiment.launch's training runs) every change is refused, naming the caller.
//
// With ~message:=joint_states the same stage runs on sensor_msgs/JointState instead (a robot's,
// Gazebo's or the simulator's /joint_states): the core's JointStateStage maps the ~arrays
// (position, velocity, effort: the present ones of those listed) to the entries every stage
// knows, by kind, runs the stage and maps its output back, keeping the header, the names and
// their order. There is one role, seeded base::degradation_stream("train", index, stage), whose
// episode begins at the first message. A message whose arrays disagree with its names, or whose names or present
// arrays differ from the first message's, is dropped with an error naming it.
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>

#include <memory>
#include <mutex>

#include <algorithm>
#include <functional>
#include <limits>

#include "pomdp_rl/Observation.h"
#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/degradation/joint_states.h"
#include "pomdp_rl/ros/graph_exit.h"
#include "pomdp_rl/ros/messages.h"
#include "pomdp_rl/ros/served_queue.h"
#include "pomdp_rl/ros/single_publisher.h"
#include "pomdp_rl/ros/stage_reconfigure.h"
#include "pomdp_rl/ros/topic_setup.h"

namespace pomdp_rl {
namespace ros_graph {

class DegradationNodelet : public nodelet::Nodelet {
 public:
  ~DegradationNodelet() override {
    stop_if_unloaded_from_outside(getName());
    inbox_.stop();
  }

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    int seed = 0, index = 0, spin_us = 0;
    std::string input, output;
    pnh.param<std::string>("stage", stage_name_, "");
    pnh.param("seed", seed, 0);
    pnh.param("index", index, 0);
    pnh.param("spin_us", spin_us, kDefaultSpinMicroseconds);
    pnh.param<std::string>("input_topic", input, "sim/observation");
    pnh.param<std::string>("output_topic", output, "agent/observation");
    std::string message, arrays;
    pnh.param<std::string>("message", message, "observation");
    pnh.param<std::string>("arrays", arrays, "position,velocity,effort");
    bool reconfigure = true;
    pnh.param("reconfigure", reconfigure, true);
    try {
      if (message != "observation" && message != "joint_states")
        throw std::invalid_argument("message: '" + message + "'; allowed: observation, joint_states");
      joint_states_ = message == "joint_states";
      joint_arrays_ = degradation::parse_joint_arrays(arrays);
      if (seed < 0) throw std::invalid_argument("seed: " + std::to_string(seed) + "; allowed: an integer >= 0");
      if (index < 0) throw std::invalid_argument("index: " + std::to_string(index) + "; allowed: an integer >= 0");
      if (spin_us < 0) throw std::invalid_argument("spin_us: " + std::to_string(spin_us) + "; allowed: an integer >= 0");
      if (stage_name_.empty())
        throw std::invalid_argument("stage: required (allowed: " + degradation::allowed_stage_names() + ")");
      if (stage_name_ == "mdp") {
        stage_name_.clear();  // the pass-through
      } else {
        spec_.name = stage_name_;
        const auto& types = degradation::stage_types();
        if (std::none_of(types.begin(), types.end(), [&](const degradation::StageType& t) { return t.name == stage_name_; }))
          throw std::invalid_argument("stage: unknown stage '" + stage_name_ + "' (allowed: " +
                                      degradation::allowed_stage_names() + ")");
        for (const auto& parameter : degradation::stage_type(stage_name_).parameters) {
          double value = parameter.default_value;
          if (pnh.getParam(parameter.name, value)) spec_.params[parameter.name] = value;
        }
        spec_ = degradation::check_stage_spec(spec_);  // checks the values (p in [0, 1], sigma >= 0, ...), naming the field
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
    input_sub_ = set_up_topic([&] {
      return joint_states_ ? inbox_nh.subscribe(input, 1000, &DegradationNodelet::on_joint_state, this,
                                                ros::TransportHints().tcpNoDelay())
                           : inbox_nh.subscribe(input, 1000, &DegradationNodelet::on_observation, this,
                                                ros::TransportHints().tcpNoDelay());
    });
    inbox_.start(std::chrono::microseconds(spin_us));
    // The output is offered only once the input is connected: so when the agent sees the last
    // stage's output, the whole chain up to the simulator is connected and nothing is lost.
    connect_timer_ = nh.createWallTimer(ros::WallDuration(0.01), [this, output](const ros::WallTimerEvent&) {
      if (input_sub_.getNumPublishers() == 0) return;
      ros::Publisher publisher = set_up_topic([&] {
        return joint_states_ ? getNodeHandle().advertise<sensor_msgs::JointState>(output, 1000)
                             : getNodeHandle().advertise<Observation>(output, 1000);
      });
      std::lock_guard<std::mutex> lock(mutex_);  // the inbox's thread reads it
      output_pub_ = publisher;
      connect_timer_.stop();
    });
    if (!stage_name_.empty()) {
      for (const auto& p : degradation::stage_type(stage_name_).parameters) {  // what runs, defaults included
        if (p.integer) pnh.setParam(p.name, static_cast<int>(spec_.params.at(p.name)));
        else pnh.setParam(p.name, spec_.params.at(p.name));
      }
      reconfigure_ = std::make_unique<StageReconfigure>(
          pnh, degradation::stage_type(stage_name_), spec_.params,
          [this](const std::string& name, double value) { return set_parameter(name, value); }, reconfigure);
    }
    NODELET_INFO("%s: stage %d %s on %s, %s -> %s", getName().c_str(), index_,
                 stage_name_.empty() ? "pass-through" : degradation::make_stage(spec_)->spec().c_str(),
                 joint_states_ ? ("joint states (" + arrays + ")").c_str() : "observations", input.c_str(),
                 output.c_str());
  }

  // Applies a run-time value the core accepts and returns it. A value the core refuses (out of
  // its range, NaN) is refused and logged, and the stage keeps its old value, which is returned
  // (and so shown by dynamic_reconfigure): nothing is clamped.
  double set_parameter(const std::string& name, double value) {
    std::lock_guard<std::mutex> lock(mutex_);
    degradation::StageSpec candidate = spec_;
    candidate.params[name] = value;
    try {
      candidate = degradation::check_stage_spec(candidate);
    } catch (const std::invalid_argument& e) {
      const double kept = spec_.params.at(name);
      NODELET_ERROR("%s: refused %s = %g (%s); it stays %g", getName().c_str(), name.c_str(), value, e.what(), kept);
      return kept;
    }
    spec_ = candidate;
    std::vector<degradation::DegradationStage*> stages;
    for (auto& role : roles_)
      if (role.stage) stages.push_back(role.stage.get());
    if (joint_stage_) stages.push_back(&joint_stage_->stage());
    for (degradation::DegradationStage* stage : stages) stage->set_parameter(name, value);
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
      std::unique_ptr<degradation::DegradationStage> stage = degradation::make_stage(spec_);
      stage->seed(base::derive_seed(seed_, base::degradation_stream(role_of(false), index_, stage->name())));
      joint_stage_ = std::make_unique<degradation::JointStateStage>(std::move(stage), joint_arrays_);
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
        role.stage = degradation::make_stage(spec_);
        role.input_layout = layout_of(in->entry_names, in->entry_kinds);
        role.output_layout = role.stage->configure(role.input_layout);
        role.stage->seed(base::derive_seed(seed_, base::degradation_stream(role_of(in->evaluation), index_,
                                                                           role.stage->name())));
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
    copy_all_but_the_vector(*in, *out);
    role.stage->apply(in->observation, out->observation);
    out->entry_names = role.output_names;
    out->entry_kinds = role.output_kinds;
    output_pub_.publish(out);
  }

  struct Role {
    std::unique_ptr<degradation::DegradationStage> stage;  // made at the role's first message
    base::ObservationLayout input_layout, output_layout;
    std::vector<std::string> output_names;
    std::vector<std::uint8_t> output_kinds;
  };

  std::string stage_name_;
  degradation::StageSpec spec_;
  bool joint_states_ = false;  // ~message: joint_states
  degradation::JointArraySelection joint_arrays_;
  std::unique_ptr<degradation::JointStateStage> joint_stage_;  // made at the first joint state
  degradation::JointArrays joint_in_, joint_out_;              // scratch
  std::uint64_t seed_ = 0;
  int index_ = 0;
  Role roles_[2];  // [0] train, [1] eval
  std::mutex mutex_;
  std::unique_ptr<StageReconfigure> reconfigure_;
  ros::Publisher output_pub_;
  ServedQueue inbox_;  // before the subscription on it, which must go first
  std::unique_ptr<SinglePublisher> input_publisher_;  // used by the inbox's thread only
  ros::Subscriber input_sub_;
  ros::WallTimer connect_timer_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl

PLUGINLIB_EXPORT_CLASS(pomdp_rl::ros_graph::DegradationNodelet, nodelet::Nodelet)
