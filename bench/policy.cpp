// bench_policy: microseconds per action of the deployable policy (robot::EigenPolicy, no
// libtorch) for a 256x256 actor on each task's shapes, and the rate it sustains on one core;
// beside it, the joint-state adapter's cost (robot::JointStateObserver: a JointState, and Ant's
// root, to the task's observation) and the two together, what the Policy nodelet does per
// message on a robot. Weights are random (the arithmetic does not depend on them); observations
// are the task's own from random states. Each figure is the median of --repeats.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "timing.h"
#include "pomdp_rl/robot/eigen_policy.h"
#include "pomdp_rl/robot/joint_state_observer.h"
#include "pomdp_rl/tasks/tasks.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace degradation = pomdp_rl::degradation;
namespace robot = pomdp_rl::robot;
using pomdp_rl::bench::median;
using pomdp_rl::bench::seconds_since;

namespace {

robot::PolicyFile random_policy(const tasks::TaskSpec& spec, const std::vector<int>& hidden, base::RandomStream& rng) {
  robot::PolicyFile p;
  p.task = spec.name;
  p.algorithm = "td3";
  p.variant = "mdp";
  p.observation_layout = spec.observation_layout;
  p.action_low = spec.action_low;
  p.action_high = spec.action_high;
  int in = static_cast<int>(spec.observation_size());
  std::vector<int> sizes = hidden;
  sizes.push_back(static_cast<int>(spec.action_size()));
  for (std::size_t l = 0; l < sizes.size(); ++l) {
    robot::PolicyLayer layer;
    layer.inputs = in;
    layer.outputs = sizes[l];
    layer.activation = l + 1 < sizes.size() ? robot::LayerActivation::kRelu : robot::LayerActivation::kNone;
    const double bound = 1.0 / std::sqrt(in);  // torch's Linear initialisation range
    for (int i = 0; i < in * sizes[l]; ++i) layer.weight.push_back(static_cast<float>(rng.uniform(-bound, bound)));
    for (int i = 0; i < sizes[l]; ++i) layer.bias.push_back(static_cast<float>(rng.uniform(-bound, bound)));
    p.layers.push_back(layer);
    in = sizes[l];
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  int actions = 20000, repeats = 5;
  CLI::App app{"Microseconds per action of the deployable Eigen policy (256x256) on each task's shapes."};
  app.add_option("--actions", actions, "Actions per measurement")->capture_default_str();
  app.add_option("--repeats", repeats, "Measurements per figure (the median is printed)")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  base::RandomStream rng(7);
  std::printf("%-18s %4s %4s %12s %14s %14s %16s\n", "task", "obs", "act", "us/action", "actions/s", "adapter us",
              "adapter+policy us");
  for (const std::string& task_name : tasks::task_names()) {
    robot::JointStateObserver observer({task_name, ""});
    const tasks::TaskSpec& spec = observer.spec();
    robot::EigenPolicy policy(random_policy(spec, {256, 256}, rng));
    // Joint states of random (finite, moderate) states, and Ant's root.
    const std::size_t n = observer.joint_names().size();
    std::vector<degradation::JointArrays> joints(64);
    std::vector<robot::RootState> roots(64);
    std::vector<std::vector<double>> observations;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      joints[k].name = observer.joint_names();
      for (std::size_t j = 0; j < n; ++j) {
        joints[k].position.push_back(rng.uniform(-0.5, 0.5));
        joints[k].velocity.push_back(rng.uniform(-2, 2));
      }
      roots[k].position[2] = 0.6;
      observations.push_back(observer.observe(joints[k], observer.needs_root() ? &roots[k] : nullptr));
    }
    std::vector<double> policy_times, adapter_times, both_times;
    double sink = 0;
    for (int r = 0; r < repeats; ++r) {
      auto start = std::chrono::steady_clock::now();
      for (int i = 0; i < actions; ++i) sink += policy.act(observations[i % observations.size()])[0];
      policy_times.push_back(seconds_since(start) / actions * 1e6);
      start = std::chrono::steady_clock::now();
      for (int i = 0; i < actions; ++i) {
        const std::size_t k = i % joints.size();
        sink += observer.observe(joints[k], observer.needs_root() ? &roots[k] : nullptr)[0];
      }
      adapter_times.push_back(seconds_since(start) / actions * 1e6);
      start = std::chrono::steady_clock::now();
      for (int i = 0; i < actions; ++i) {
        const std::size_t k = i % joints.size();
        sink += policy.act(observer.observe(joints[k], observer.needs_root() ? &roots[k] : nullptr))[0];
      }
      both_times.push_back(seconds_since(start) / actions * 1e6);
    }
    const double us = median(policy_times);
    std::printf("%-18s %4zu %4zu %12.2f %14.0f %14.2f %16.2f\n", task_name.c_str(), spec.observation_size(),
                spec.action_size(), us, 1e6 / us, median(adapter_times), median(both_times));
    if (sink == 12345.678) std::printf(" ");  // keeps the loops from being optimised away
  }
  return 0;
}
