// dynamic_reconfigure's protocol for a degradation stage's run-time parameters (the
// ~set_parameters service and the latched ~parameter_descriptions and ~parameter_updates topics,
// which dynparam and rqt_reconfigure use), described from the stage registry rather than from a
// .cfg file: each parameter the registry marks run_time, with the core's range, and a value the
// core refuses is refused, never clamped.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "pomdp_rl/degradation/stages.h"

namespace pomdp_rl {
namespace ros_graph {

class StageReconfigure {
 public:
  // Takes a parameter's name and a requested value; returns the value in force after it.
  using Apply = std::function<double(const std::string&, double)>;

  // `allowed` false: every change is refused (a training run's stages), the parameters still shown.
  StageReconfigure(ros::NodeHandle& pnh, const degradation::StageType& type, const std::map<std::string, double>& values,
                   Apply apply, bool allowed);

 private:
  static void add(dynamic_reconfigure::Config& config, const degradation::StageParameter& p, double value);
  static dynamic_reconfigure::GroupState group_state();
  dynamic_reconfigure::Config config() const;
  bool on_set(ros::ServiceEvent<dynamic_reconfigure::Reconfigure::Request, dynamic_reconfigure::Reconfigure::Response>& event);

  ros::NodeHandle pnh_;
  Apply apply_;
  bool allowed_;
  std::vector<degradation::StageParameter> parameters_;  // the run-time ones
  std::map<std::string, double> values_;
  ros::Publisher descriptions_, updates_;
  ros::ServiceServer service_;
};

}  // namespace ros_graph
}  // namespace pomdp_rl
