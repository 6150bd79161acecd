// bench_policy: microseconds per action of the deployable policy (robot::EigenPolicy, no
// libtorch) for a 256x256 actor on each task's shapes, and the rate it sustains on one core;
// beside it, the joint-state adapter's cost (robot::JointStateObserver: a JointState, and Ant's
// root, to the task's observation) and the two together, what the Policy nodelet does per
// message on a robot. Weights are random (the arithmetic does not depend on them); observations
// are the task's own from random states. Each figure is the median of --repeats. Then the policy
// with each of --observers (docs/observers.md) in front of its network, on an episode of those
// observations: microseconds per action with the observer, and what the observer adds.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "timing.h"
#include "pomdp_rl/degradation/observers.h"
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

robot::PolicyFile random_policy(const tasks::TaskSpec& spec, const std::vector<int>& hidden, base::RandomStream& rng,
                                const std::string& observer = "none") {
  robot::PolicyFile p;
  p.task = spec.name;
  p.algorithm = "td3";
  p.variant = "mdp";
  p.observer = degradation::resolved_observer(observer);
  p.observation_layout = spec.observation_layout;
  p.action_low = spec.action_low;
  p.action_high = spec.action_high;
  int in = static_cast<int>(degradation::DegradationChain(degradation::parse_observer(observer), spec.observation_layout, 0,
                                                          "eval", degradation::observer_table())
                                .output_layout()
                                .size());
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
  std::vector<std::string> observers = {"stack:4", "fd", "ema", "kf", "hold", "hold+fd+stack:3"};
  CLI::App app{"Microseconds per action of the deployable Eigen policy (256x256) on each task's shapes, without and "
               "with observers."};
  app.add_option("--actions", actions, "Actions per measurement")->capture_default_str();
  app.add_option("--repeats", repeats, "Measurements per figure (the median is printed)")->capture_default_str();
  app.add_option("--observers", observers, "Observers to measure in front of the policy (docs/observers.md)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  for (const auto& o : observers) {
    try {
      degradation::parse_observer(o);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "bench_policy: --observers: %s\n", e.what());
      return 2;
    }
  }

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

  // The observers, each on the same observations in order, an episode of 1000 steps at a time.
  std::printf("\n%-18s %-22s %6s %12s %14s\n", "task", "observer", "input", "us/action", "added us");
  for (const std::string& task_name : tasks::task_names()) {
    const tasks::TaskSpec spec = tasks::make_task({task_name, ""})->spec();
    std::vector<std::vector<double>> observations(64);
    for (auto& o : observations)
      for (std::size_t i = 0; i < spec.observation_size(); ++i) o.push_back(rng.uniform(-1, 1));
    const auto time_policy = [&](robot::EigenPolicy& policy) {
      std::vector<double> times;
      double sink = 0;
      for (int r = 0; r < repeats; ++r) {
        const auto start = std::chrono::steady_clock::now();
        for (int i = 0; i < actions; ++i) {
          if (i % 1000 == 0) policy.begin_episode();
          sink += policy.act(observations[i % observations.size()])[0];
        }
        times.push_back(seconds_since(start) / actions * 1e6);
      }
      if (sink == 12345.678) std::printf(" ");
      return median(times);
    };
    robot::EigenPolicy plain(random_policy(spec, {256, 256}, rng));
    const double base_us = time_policy(plain);
    std::printf("%-18s %-22s %6zu %12.2f %14s\n", task_name.c_str(), "none", spec.observation_size(), base_us, "-");
    for (const std::string& observer : observers) {
      robot::EigenPolicy policy(random_policy(spec, {256, 256}, rng, observer));
      const double us = time_policy(policy);
      std::printf("%-18s %-22s %6d %12.2f %14.2f\n", task_name.c_str(), observer.c_str(),
                  policy.file().layers.front().inputs, us, us - base_us);
    }
  }
  return 0;
}
