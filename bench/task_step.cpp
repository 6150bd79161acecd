// bench_task_step: steps per second of each task, bare and through each degradation stage,
// next to a bare loop of mj_step x frame_skip on the same model, in the same run.
//
// Every loop replays the same trajectories (same initial states, same actions, termination
// ignored, 1000 steps per episode), so the physics work is identical and the ratio measures
// the task's own overhead. Loops are interleaved and each figure is the median of --repeats.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "timing.h"
#include "pomdp_rl/environment/environment.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace environment = pomdp_rl::environment;

namespace {

using pomdp_rl::bench::median;
using pomdp_rl::bench::seconds_since;

constexpr int kEpisodeSteps = 1000;

struct Workload {
  std::vector<std::vector<double>> initial_qpos, initial_qvel;  // per episode
  std::vector<std::vector<double>> actions;                     // (kEpisodeSteps x act_dim)
};

Workload make_workload(const std::string& task_name, int episodes, std::uint64_t seed) {
  auto task = tasks::make_task({task_name, ""});
  base::RandomStream reset = base::RandomStream::derived(seed, "train/task/reset");
  base::RandomStream policy = base::RandomStream::derived(seed, "train/policy");
  Workload w;
  for (int e = 0; e < episodes; ++e) {
    task->reset(reset);
    const mjData* d = task->data();
    w.initial_qpos.emplace_back(d->qpos, d->qpos + task->model()->nq);
    w.initial_qvel.emplace_back(d->qvel, d->qvel + task->model()->nv);
  }
  const tasks::TaskSpec& spec = task->spec();
  for (int t = 0; t < kEpisodeSteps; ++t) {
    std::vector<double> a(spec.action_size());
    for (std::size_t u = 0; u < a.size(); ++u) a[u] = policy.uniform(spec.action_low[u], spec.action_high[u]);
    w.actions.push_back(a);
  }
  return w;
}

// The reference: MuJoCo alone, setting ctrl and calling mj_step frame_skip times.
double time_bare(const std::string& task_name, int frame_skip, const Workload& w) {
  tasks::ModelPtr model = tasks::load_model(tasks::default_model_path(task_name));
  tasks::DataPtr data(mj_makeData(model.get()));
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t e = 0; e < w.initial_qpos.size(); ++e) {
    mj_resetData(model.get(), data.get());
    std::copy(w.initial_qpos[e].begin(), w.initial_qpos[e].end(), data->qpos);
    std::copy(w.initial_qvel[e].begin(), w.initial_qvel[e].end(), data->qvel);
    mj_forward(model.get(), data.get());
    for (const auto& a : w.actions) {
      std::copy(a.begin(), a.end(), data->ctrl);
      for (int k = 0; k < frame_skip; ++k) mj_step(model.get(), data.get());
    }
  }
  return seconds_since(start);
}

double time_task(const std::string& task_name, const Workload& w, std::uint64_t seed) {
  auto task = tasks::make_task({task_name, ""});
  base::RandomStream reset = base::RandomStream::derived(seed, "train/task/reset");
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t e = 0; e < w.initial_qpos.size(); ++e) {
    task->reset(reset);
    for (const auto& a : w.actions) task->step(a);
  }
  return seconds_since(start);
}

double time_environment(const std::string& task_name, const std::string& variant,
                        const Workload& w, std::uint64_t seed) {
  environment::EnvironmentConfig config;
  config.task = {task_name, ""};
  config.variant = variant;
  config.seed = seed;
  environment::Environment env(config);
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t e = 0; e < w.initial_qpos.size(); ++e) {
    env.reset();
    for (const auto& a : w.actions) env.step(a);
  }
  return seconds_since(start);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> tasks = tasks::task_names();
  std::vector<std::string> variants = {"mdp", "rv", "flk", "rn", "rsm", "dly:k=3"};
  int episodes = 2;
  int repeats = 5;
  std::uint64_t seed = 0;
  CLI::App app{"Steps per second of each task, bare and with each transform, next to a bare "
               "mj_step x frame_skip loop on the same model; prints a Markdown table."};
  app.add_option("--tasks", tasks, "Tasks to measure")->capture_default_str();
  app.add_option("--variants", variants, "Degradation specs to measure")->capture_default_str();
  app.add_option("--episodes", episodes, "1000-step episodes per measurement")
      ->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--repeats", repeats, "Measurements per figure (the median is printed)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::printf("| task | bare mj_step loop (steps/s) | task (steps/s) | task / bare time |");
  for (const auto& v : variants) std::printf(" %s (steps/s, time vs bare) |", v.c_str());
  std::printf("\n|---|---|---|---|");
  for (std::size_t i = 0; i < variants.size(); ++i) std::printf("---|");
  std::printf("\n");
  for (const auto& task_name : tasks) {
    const int frame_skip = tasks::make_task({task_name, ""})->spec().frame_skip;
    const Workload w = make_workload(task_name, episodes, seed);
    const double steps = static_cast<double>(episodes) * kEpisodeSteps;
    std::vector<double> bare, task;
    std::vector<std::vector<double>> env(variants.size());
    for (int r = 0; r < repeats; ++r) {  // interleaved, so drifts in machine load hit all alike
      bare.push_back(time_bare(task_name, frame_skip, w));
      task.push_back(time_task(task_name, w, seed));
      for (std::size_t v = 0; v < variants.size(); ++v)
        env[v].push_back(time_environment(task_name, variants[v], w, seed));
    }
    const double bare_time = median(bare);
    std::printf("| %s | %.0f | %.0f | %.3f |", task_name.c_str(), steps / bare_time,
                steps / median(task), median(task) / bare_time);
    for (const auto& times : env)
      std::printf(" %.0f, %.3f |", steps / median(times), median(times) / bare_time);
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
