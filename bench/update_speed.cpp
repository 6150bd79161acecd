// bench_update_speed: gradient updates per second of each off-policy agent and PPO epoch time,
// on Hopper's shapes (obs 11, act 3; 2 x 256 networks, batch 64), single-threaded; and the
// arithmetic bound: the update's floating-point operations over the single-core sgemm rate
// measured here on the same shapes.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "pomdp_rl/core/train_config.h"

namespace core = pomdp_rl::core;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void fill(core::Agent& agent, int obs_dim, int act_dim, int steps) {
  core::RandomStream rng(1);
  std::vector<double> obs(obs_dim), next(obs_dim), act(act_dim);
  for (int t = 0; t < steps; ++t) {
    for (auto& x : next) x = rng.normal();
    for (auto& a : act) a = rng.uniform(-1, 1);
    agent.observe({obs, act, rng.normal(), next, t % 200 == 199, false});
    obs = next;
  }
}

// Single-core sgemm GFLOP/s on (m x k) x (k x n).
double sgemm_gflops(int m, int k, int n) {
  const torch::Tensor a = torch::randn({m, k}), b = torch::randn({k, n});
  torch::Tensor c = torch::mm(a, b);
  const int reps = 2000;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < reps; ++i) c = torch::mm(a, b);
  return 2.0 * m * k * n * reps / seconds_since(start) / 1e9;
}

// Multiply-adds of a forward pass through an MLP with these layer sizes, for `batch` rows.
double mlp_flops(const std::vector<int>& sizes, int batch) {
  double flops = 0;
  for (std::size_t i = 0; i + 1 < sizes.size(); ++i) flops += 2.0 * batch * sizes[i] * sizes[i + 1];
  return flops;
}

// Runs the plain PyTorch script and reads its "steps_per_second" line; -1 when it fails.
double pytorch_steps_per_second(const std::string& script, int steps) {
  const std::string command = "/usr/bin/python3 " + script + " --steps " + std::to_string(steps) + " 2>&1";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return -1;
  char line[512];
  double value = -1;
  while (std::fgets(line, sizeof(line), pipe.get()))
    if (std::sscanf(line, "steps_per_second %lf", &value) == 1) break;
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  int updates = 20;  // update() calls of update_every = 50 gradient steps each
  std::string pytorch_script = POMDP_RL_BENCH_DIR "/td3_update_pytorch.py";
  std::vector<std::string> agents = {"td3", "mtd3", "sac", "msac", "lstm_td3", "ppo", "ppo_nstep"};
  CLI::App app{"Gradient updates per second of TD3, MTD3(5), SAC, MSAC(5), LSTM-TD3 and PPO epoch time "
               "on Hopper shapes, next to the arithmetic bound from the measured sgemm rate."};
  app.add_option("--updates", updates, "update() calls (50 gradient steps each) per agent")->capture_default_str();
  app.add_option("--agents", agents, "Agents to measure")->capture_default_str();
  app.add_option("--pytorch-script", pytorch_script, "The plain PyTorch TD3 script to compare with (empty: skip)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  core::configure_training_process();
  const int obs_dim = 11, act_dim = 3, batch = 64;
  const core::AgentShape shape{obs_dim, act_dim, std::vector<double>(act_dim, -1.0), std::vector<double>(act_dim, 1.0)};

  const double gflops = sgemm_gflops(64, 256, 256);
  std::printf("single-core sgemm 64x256x256 (torch::mm, OpenBLAS): %.1f GFLOP/s\n\n", gflops);
  // TD3 gradient step: critic forward+backward for 2 critics (x3 of a forward), target actor and
  // 2 target critics forward; every 2nd step the actor forward+backward through Q1 (x3 each).
  const auto td3_step_flops = [](double actor, double critic) {
    return 2 * 3 * critic + (actor + 2 * critic) + 0.5 * 3 * (actor + critic);
  };
  const double critic = mlp_flops({obs_dim + act_dim, 256, 256, 1}, batch);
  const double actor = mlp_flops({obs_dim, 256, 256, act_dim}, batch);
  const double td3_flops = td3_step_flops(actor, critic);
  const double sac_flops = 2 * 3 * critic + (actor + 2 * critic) + 3 * (actor + 2 * critic);
  // LSTM-TD3 (width W, full histories of H steps): the memory branch's input layer and the LSTM's
  // input and hidden products (none at the first step, whose state is zero), then the current
  // and combined branches; the same TD3 step around them.
  const auto lstm_td3_flops = [&](int W, int H) {
    const double memory = mlp_flops({obs_dim + act_dim, W}, batch * H) + mlp_flops({W, 4 * W}, batch * H) +
                          mlp_flops({W, 4 * W}, batch * (H - 1));
    return td3_step_flops(memory + mlp_flops({obs_dim, W, W}, batch) + mlp_flops({2 * W, W, act_dim}, batch),
                          memory + mlp_flops({obs_dim + act_dim, W, W}, batch) + mlp_flops({2 * W, W, 1}, batch));
  };

  std::printf("| agent | gradient steps/s | ms per step | FLOP per step | bound (steps/s) | share of bound |\n");
  std::printf("|---|---|---|---|---|---|\n");
  double td3_per_second = 0;
  const auto wanted = [&](const std::string& algo) {
    return std::find(agents.begin(), agents.end(), algo) != agents.end();
  };
  for (const char* algo : {"td3", "mtd3", "sac", "msac", "lstm_td3"}) {
    if (!wanted(algo)) continue;
    YAML::Node settings;
    settings["algo"] = algo;
    settings["update_after"] = 0;
    const core::TrainConfig config = core::make_train_config(settings);
    auto agent = core::make_agent(config, shape);
    fill(*agent, obs_dim, act_dim, 20000);
    agent->update();  // warm-up
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < updates; ++i) agent->update();
    const double per_second = updates * 50 / seconds_since(start);
    const std::string name = algo;
    if (name == "td3") td3_per_second = per_second;
    const bool sac = name == "sac" || name == "msac";
    const double flops = sac                  ? sac_flops
                         : name == "lstm_td3" ? lstm_td3_flops(config.td3.width, config.td3.history)
                                              : td3_flops;
    const double bound = gflops * 1e9 / flops;
    std::printf("| %s | %.0f | %.3f | %.1f M | %.0f | %.0f%% |\n", algo, per_second, 1000 / per_second,
                flops / 1e6, bound, 100 * per_second / bound);
    std::fflush(stdout);
  }
  for (const char* algo : {"ppo", "ppo_nstep"}) {
    if (!wanted(algo)) continue;
    YAML::Node settings;
    settings["algo"] = algo;
    auto agent = core::make_agent(core::make_train_config(settings), shape);
    double total = 0;
    const int epochs = 3;
    for (int e = 0; e < epochs; ++e) {
      fill(*agent, obs_dim, act_dim, 4000);
      const auto start = std::chrono::steady_clock::now();
      agent->update();
      total += seconds_since(start);
    }
    std::printf("| %s | epoch (4000 steps, up to 80 + 80 iterations) | %.0f ms per epoch | | | |\n", algo,
                1000 * total / epochs);
  }
  if (!pytorch_script.empty()) {
    const double pytorch = pytorch_steps_per_second(pytorch_script, updates * 50);
    std::printf("\nTD3 gradient step, same shapes, measured in this run: pomdp_rl %.0f steps/s, plain PyTorch "
                "(CleanRL style, %s) %.0f steps/s: %.2fx\n",
                td3_per_second, pytorch_script.c_str(), pytorch, td3_per_second / pytorch);
  }
  return 0;
}
