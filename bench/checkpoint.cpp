// bench_checkpoint: what checkpoints cost over a run, and what they would cost over the paper's
// 2.5M steps.
//  1. The replay alone, with a task's shapes: a checkpoint every 4000 steps (episodes of 1000
//     steps) for --steps steps, written both ways in alternation: the whole replay again each
//     time (what every checkpoint wrote before segments; here in the segment format, which
//     leaves out duplicated next observations), and append-only (the new transitions only, the
//     rest hard-linked from the previous checkpoint). Bytes and seconds of each.
//  2. A real TD3 run of --train-steps steps on the task: the trainer's own totals (bytes
//     written by its checkpoints and seconds spent writing them, against the run's time) and
//     the bytes of one checkpoint that are not replay (networks, optimisers, streams, episode).
// It then projects both to 2.5M steps (625 checkpoints, replay capacity 1e6), at every
// evaluation and with --checkpoint-every 100000.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "pomdp_rl/base/random.h"
#include "pomdp_rl/learning/replay_buffer.h"
#include "pomdp_rl/tasks/tasks.h"
#include "pomdp_rl/training/trainer.h"
#include "pomdp_rl/training/process.h"
#include "timing.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace learning = pomdp_rl::learning;
namespace training = pomdp_rl::training;
namespace fs = std::filesystem;
using pomdp_rl::bench::seconds_since;

namespace {

constexpr double kPaperSteps = 2.5e6, kCapacity = 1e6, kEvery = 4000;

// The bytes of the files in `folder` that were written there, not hard-linked from elsewhere.
double written_bytes(const std::string& folder) {
  double bytes = 0;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && entry.hard_link_count() == 1) bytes += entry.file_size();
  return bytes;
}

struct Totals {
  double bytes = 0, seconds = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string task = "ant";
  long steps = 100000, train_steps = 20000;
  CLI::App app{"What checkpoints cost: the replay written whole or append-only, and a real TD3 run's totals;\n"
               "projected to the paper's 2.5M steps. Results: bench/RESULTS.md."};
  app.add_option("--task", task, "Task whose shapes the replay has")->capture_default_str();
  app.add_option("--steps", steps, "Steps of replay checkpoints to measure (a multiple of 4000)")->capture_default_str();
  app.add_option("--train-steps", train_steps, "Steps of the real TD3 run")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  training::configure_training_process();

  const auto probe = tasks::make_task({task, ""});
  const int obs = static_cast<int>(probe->spec().observation_size()), act = static_cast<int>(probe->spec().action_size());
  const std::string root = fs::temp_directory_path() / ("bench_checkpoint_" + std::to_string(getpid()));
  fs::remove_all(root);
  fs::create_directories(root);

  // 1. The replay alone.
  // Two replays fed the same transitions: each keeps the bookkeeping of its own checkpoints.
  learning::ReplayBuffer whole_replay(static_cast<std::size_t>(kCapacity), obs, act);
  learning::ReplayBuffer append_replay(static_cast<std::size_t>(kCapacity), obs, act);
  base::RandomStream rng(1);
  learning::Experience e{std::vector<double>(obs), std::vector<double>(act), 0.0, std::vector<double>(obs), false, false};
  for (double& x : e.next_observation) x = rng.normal();
  Totals whole, appended;
  std::string previous;
  for (long step = 1; step <= steps; ++step) {
    e.observation = e.next_observation;
    for (double& x : e.next_observation) x = rng.normal();
    for (double& x : e.action) x = rng.uniform(-1, 1);
    e.reward = rng.normal();
    e.truncated = step % 1000 == 0;
    whole_replay.add(e);
    append_replay.add(e);
    if (step % static_cast<long>(kEvery) != 0) continue;
    const std::string full = root + "/whole", next = root + "/append_" + std::to_string(step);
    fs::create_directories(full);
    auto start = std::chrono::steady_clock::now();
    whole_replay.save(full, "");
    whole.seconds += seconds_since(start);
    whole.bytes += written_bytes(full);
    fs::remove_all(full);
    fs::create_directories(next);
    start = std::chrono::steady_clock::now();
    append_replay.save(next, previous);
    appended.seconds += seconds_since(start);
    appended.bytes += written_bytes(next);
    if (!previous.empty()) fs::remove_all(previous);
    previous = next;
  }
  fs::remove_all(previous);
  // Bytes per stored transition, and what the replay.bin of before segments held per transition.
  const double segment_per_transition = appended.bytes / steps;
  const double old_per_transition = 4.0 * (2 * obs + act + 1) + 2 + 8;
  const double checkpoints = steps / kEvery;
  std::printf("task %s (obs %d, act %d), %ld steps, %.0f checkpoints of the replay alone:\n", task.c_str(), obs, act,
              steps, checkpoints);
  std::printf("  %-34s %12s %10s\n", "", "MB written", "seconds");
  std::printf("  %-34s %12.1f %10.2f\n", "whole replay at every checkpoint", whole.bytes / 1e6, whole.seconds);
  std::printf("  %-34s %12.1f %10.2f\n", "append-only segments", appended.bytes / 1e6, appended.seconds);
  std::printf("  bytes per transition: %.1f in a segment, %.1f in the replay.bin written before\n",
              segment_per_transition, old_per_transition);

  // 2. A real TD3 run.
  YAML::Node settings;
  settings["task"] = task;
  settings["algo"] = "td3";
  settings["steps"] = train_steps;
  settings["start_steps"] = std::min<long>(10000, train_steps / 2);
  const training::TrainConfig config = training::make_train_config(settings);
  const std::string run = root + "/run";
  const auto start = std::chrono::steady_clock::now();
  training::Trainer trainer(config, run);
  trainer.run();
  const double run_seconds = seconds_since(start);
  const auto& totals = trainer.checkpoint_totals();
  double state_bytes = 0;  // one checkpoint's bytes that are not replay
  for (const auto& entry : fs::directory_iterator(run + "/checkpoint"))
    if (entry.path().extension() != ".seg") state_bytes += entry.file_size();
  std::printf("TD3 on %s, %ld steps (%.0f steps/s): %ld checkpoints wrote %.1f MB in %.2f s, %.2f%% of the run; "
              "%.2f MB of each is networks, optimisers and state\n",
              task.c_str(), train_steps, train_steps / run_seconds, totals.count, totals.bytes / 1e6, totals.seconds,
              100 * totals.seconds / run_seconds, state_bytes / 1e6);
  fs::remove_all(root);

  // Projections to the paper's 2.5M steps.
  const double n = kPaperSteps / kEvery;
  double before_replay = 0;
  for (double k = 1; k <= n; ++k) before_replay += std::min(k * kEvery, kCapacity) * old_per_transition;
  const double final_replay = kCapacity * old_per_transition;
  const double after_replay = kPaperSteps * segment_per_transition;
  const double write_rate = appended.bytes / std::max(appended.seconds, 1e-9);  // bytes per second
  const double run_time = kPaperSteps / (train_steps / run_seconds);
  const auto row = [&](const char* what, double bytes) {
    std::printf("  %-46s %10.2f GB %6.2fx %9.0f s %6.2f%%\n", what, bytes / 1e9, bytes / final_replay,
                bytes / write_rate, 100 * bytes / write_rate / run_time);
  };
  std::printf("projected to 2.5M steps of TD3 on %s (final replay.bin %.0f MB; seconds at the measured %.0f MB/s, "
              "share of a %.1f h run):\n", task.c_str(), final_replay / 1e6, write_rate / 1e6, run_time / 3600);
  std::printf("  %-46s %13s %7s %11s %7s\n", "", "written", "x final", "writing", "of run");
  row("before: whole replay.bin at every evaluation", before_replay + n * state_bytes);
  row("after: segments at every evaluation", after_replay + n * state_bytes);
  row("after: segments, --checkpoint-every 100000", after_replay + kPaperSteps / 100000 * state_bytes);
  return 0;
}
