#include "pomdp_rl/ros/stage_reconfigure.h"

#include <dynamic_reconfigure/ConfigDescription.h>

#include <algorithm>
#include <limits>

#include "pomdp_rl/ros/topic_setup.h"

namespace pomdp_rl {
namespace ros_graph {

StageReconfigure::StageReconfigure(ros::NodeHandle& pnh, const degradation::StageType& type,
                                   const std::map<std::string, double>& values, Apply apply, bool allowed)
    : pnh_(pnh), apply_(std::move(apply)), allowed_(allowed) {
  dynamic_reconfigure::Group group;
  group.name = "Default";
  group.id = group.parent = 0;
  dynamic_reconfigure::ConfigDescription description;
  for (const auto& p : type.parameters) {
    if (!p.run_time) continue;
    parameters_.push_back(p);
    values_[p.name] = values.at(p.name);
    dynamic_reconfigure::ParamDescription d;
    d.name = p.name;
    d.type = p.integer ? "int" : "double";
    d.description = p.description;
    group.parameters.push_back(d);
    add(description.min, p, p.min);
    add(description.max, p, p.max);
    add(description.dflt, p, p.default_value);
  }
  if (parameters_.empty()) return;
  description.groups.push_back(group);
  description.dflt.groups.push_back(group_state());
  descriptions_ = set_up_topic(
      [&] { return pnh_.advertise<dynamic_reconfigure::ConfigDescription>("parameter_descriptions", 1, true); });
  updates_ = set_up_topic([&] { return pnh_.advertise<dynamic_reconfigure::Config>("parameter_updates", 1, true); });
  descriptions_.publish(description);
  updates_.publish(config());
  service_ = pnh_.advertiseService("set_parameters", &StageReconfigure::on_set, this);
}

void StageReconfigure::add(dynamic_reconfigure::Config& config, const degradation::StageParameter& p, double value) {
  if (p.integer) {
    dynamic_reconfigure::IntParameter i;
    i.name = p.name;
    const double bound = std::numeric_limits<int>::max();
    i.value = static_cast<int>(std::max(-bound, std::min(bound, value)));  // an infinite end as INT_MAX
    config.ints.push_back(i);
  } else {
    dynamic_reconfigure::DoubleParameter d;
    d.name = p.name;
    d.value = value;
    config.doubles.push_back(d);
  }
}

dynamic_reconfigure::GroupState StageReconfigure::group_state() {
  dynamic_reconfigure::GroupState state;
  state.name = "Default";
  state.state = true;
  state.id = state.parent = 0;
  return state;
}

dynamic_reconfigure::Config StageReconfigure::config() const {
  dynamic_reconfigure::Config c;
  for (const auto& p : parameters_) add(c, p, values_.at(p.name));
  c.groups.push_back(group_state());
  return c;
}

bool StageReconfigure::on_set(ros::ServiceEvent<dynamic_reconfigure::Reconfigure::Request, dynamic_reconfigure::Reconfigure::Response>& event) {
  const dynamic_reconfigure::Reconfigure::Request& request = event.getRequest();
  dynamic_reconfigure::Reconfigure::Response& response = event.getResponse();
  if (!allowed_) {
    // A training run's stages are its config.yaml's: a change would make its results another
    // variant's without a trace in the folder.
    ROS_ERROR("%s: set_parameters refused from %s: the stages of a training run keep its config's values "
              "(reconfigure is false)", pnh_.getNamespace().c_str(), event.getCallerName().c_str());
    return false;
  }
  std::map<std::string, double> asked;
  for (const auto& d : request.config.doubles) asked[d.name] = d.value;
  for (const auto& i : request.config.ints) asked[i.name] = i.value;
  for (const auto& p : parameters_) {
    const auto found = asked.find(p.name);
    if (found == asked.end() || found->second == values_[p.name]) continue;
    values_[p.name] = apply_(p.name, found->second);
    if (p.integer) pnh_.setParam(p.name, static_cast<int>(values_[p.name]));
    else pnh_.setParam(p.name, values_[p.name]);
  }
  response.config = config();
  updates_.publish(response.config);
  return true;
}

}  // namespace ros_graph
}  // namespace pomdp_rl
