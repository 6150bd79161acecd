// bench_update_speed: gradient updates per second of each off-policy agent and PPO epoch time,
// on Hopper's shapes (obs 11, act 3; 2 x 256 networks, batch 64), single-threaded; and the
// arithmetic bound: the update's floating-point operations over the single-core sgemm rate
// measured here on the same shapes.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "timing.h"
#include "pomdp_rl/agents/td3.h"
#include "pomdp_rl/training/train_config.h"
#include "pomdp_rl/training/process.h"

namespace base = pomdp_rl::base;
namespace agents = pomdp_rl::agents;
namespace training = pomdp_rl::training;

namespace {

using pomdp_rl::bench::median;
using pomdp_rl::bench::seconds_since;

void fill(agents::Agent& agent, int obs_dim, int act_dim, int steps) {
  base::RandomStream rng(1);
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

// Gradient steps per second of TD3 or SAC if a step did nothing but its matrix products, at their
// real shapes and transposes (x W^T forward; dy W and dy^T x backward; no weight gradients for the
// frozen critics in the actor update, no input gradient for data), back to back into
// preallocated outputs: the ceiling that OpenBLAS sets for any implementation of the step.
double products_alone_steps_per_second(const std::string& family, int obs_dim, int act_dim, int hidden, int batch) {
  struct Product {
    torch::Tensor a, b, out;
  };
  std::vector<Product> products;
  const auto forward = [&](int in, int out) {
    products.push_back({torch::randn({batch, in}), torch::randn({out, in}).t(), torch::empty({batch, out})});
  };
  const auto input_grad = [&](int in, int out) {
    products.push_back({torch::randn({batch, out}), torch::randn({out, in}), torch::empty({batch, in})});
  };
  const auto weight_grad = [&](int in, int out) {
    products.push_back({torch::randn({batch, out}).t(), torch::randn({batch, in}), torch::empty({out, in})});
  };
  const int o = obs_dim, a = act_dim, n = hidden;
  const bool sac = family == "sac";
  // SAC's actor: a trunk and two heads (mean, log_std); TD3's: one output layer.
  const auto actor = [&] {
    forward(o, n), forward(n, n), forward(n, a);
    if (sac) forward(n, a);
  };
  const auto critic = [&] { forward(o + a, n), forward(n, n), forward(n, 1); };
  const auto critic_action_grad = [&] { input_grad(n, 1), input_grad(n, n), input_grad(o + a, n); };
  actor(), critic(), critic();  // the target
  for (int q = 0; q < 2; ++q) {  // both critics, forward and backward
    critic();
    input_grad(n, 1), weight_grad(n, 1), input_grad(n, n), weight_grad(n, n), weight_grad(o + a, n);
  }
  const std::size_t every_step = products.size();
  // The actor update through Q1 (TD3, every second step) or both critics (SAC, every step).
  actor(), critic(), critic_action_grad();
  if (sac) critic(), critic_action_grad(), input_grad(n, a), weight_grad(n, a);
  input_grad(n, a), weight_grad(n, a), input_grad(n, n), weight_grad(n, n), weight_grad(o, n);
  const auto run = [&](int steps) {
    for (int k = 0; k < steps; ++k)
      for (std::size_t i = 0; i < (sac || k % 2 == 0 ? products.size() : every_step); ++i)
        torch::mm_out(products[i].out, products[i].a, products[i].b);
  };
  run(200);  // warm-up
  const int steps = 2000;
  const auto start = std::chrono::steady_clock::now();
  run(steps);
  return steps / seconds_since(start);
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

// Gradient steps per second of a fresh off-policy agent on a filled replay buffer.
double gradient_steps_per_second(const training::TrainConfig& config, const agents::AgentShape& shape, int updates) {
  auto agent = training::make_agent(config, shape);
  fill(*agent, shape.obs_dim, shape.act_dim, 20000);
  agent->update();  // warm-up
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < updates; ++i) agent->update();
  const int steps_per_update = training::off_policy_loop(config)->update_every;
  return updates * steps_per_update / seconds_since(start);
}

training::TrainConfig bench_config(const std::string& algo) {
  YAML::Node settings;
  settings["algo"] = algo;
  settings["update_after"] = 0;
  return training::make_train_config(settings);
}

}  // namespace

int main(int argc, char** argv) {
  int updates = 20;  // update() calls of update_every = 50 gradient steps each
  int rounds = 3;
  std::string pytorch_script = POMDP_RL_BENCH_DIR "/td3_update_pytorch.py";
  std::vector<std::string> agents = {"td3", "mtd3", "sac", "msac", "lstm_td3", "ppo", "ppo_nstep"};
  CLI::App app{"Gradient updates per second of TD3, MTD3(5), SAC, MSAC(5), LSTM-TD3 and PPO epoch time "
               "on Hopper shapes, next to the arithmetic bound from the measured sgemm rate."};
  app.add_option("--updates", updates, "update() calls (50 gradient steps each) per agent")->capture_default_str();
  app.add_option("--agents", agents, "Agents to measure")->capture_default_str();
  app.add_option("--rounds", rounds, "Interleaved rounds of the TD3 comparison with PyTorch")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--pytorch-script", pytorch_script, "The plain PyTorch TD3 script to compare with (empty: skip)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // The default script is the source tree's: without it (an install space) say so at once, never
  // a ratio of -1 at the end.
  if (!pytorch_script.empty() && !std::ifstream(pytorch_script)) {
    std::fprintf(stderr, "error: --pytorch-script: %s cannot be read (the source tree's bench/); give its path, or "
                 "--pytorch-script '' to measure without PyTorch\n", pytorch_script.c_str());
    return 2;
  }
  training::configure_training_process();
  const int obs_dim = 11, act_dim = 3, batch = 64;
  const agents::AgentShape shape{obs_dim, act_dim, std::vector<double>(act_dim, -1.0), std::vector<double>(act_dim, 1.0)};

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
  const auto wanted = [&](const std::string& algo) {
    return std::find(agents.begin(), agents.end(), algo) != agents.end();
  };
  for (const char* algo : {"td3", "mtd3", "sac", "msac", "lstm_td3"}) {
    if (!wanted(algo)) continue;
    const training::TrainConfig config = bench_config(algo);
    const double per_second = gradient_steps_per_second(config, shape, updates);
    const std::string name = algo;
    const bool sac = name == "sac" || name == "msac";
    const double flops = sac                  ? sac_flops
                         : name == "lstm_td3" ? lstm_td3_flops(config.settings<agents::Td3Config>().width, config.settings<agents::Td3Config>().history)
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
    auto agent = training::make_agent(training::make_train_config(settings), shape);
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
  // Interleaved rounds, since this machine's speed drifts by several percent between runs: each
  // agent next to the products alone of its own step, and TD3 next to plain PyTorch.
  std::vector<std::string> compared;
  for (const char* algo : {"td3", "mtd3", "sac", "msac"})
    if (wanted(algo)) compared.push_back(algo);
  if (compared.empty()) return 0;
  const bool with_pytorch = !pytorch_script.empty() && wanted("td3");
  std::printf("\n%d interleaved rounds: gradient steps/s of each agent and of the matrix products of its step "
              "alone at their shapes (the ceiling OpenBLAS sets for any implementation)%s\n\n",
              rounds, with_pytorch ? ", and TD3's step in plain PyTorch (CleanRL style)" : "");
  std::map<std::string, std::vector<double>> ours, ceilings;
  std::vector<double> pytorch;
  for (int r = 0; r < rounds; ++r) {
    for (const auto& algo : compared) {
      const std::string family = algo == "sac" || algo == "msac" ? "sac" : "td3";
      ours[algo].push_back(gradient_steps_per_second(bench_config(algo), shape, updates));
      ceilings[algo].push_back(products_alone_steps_per_second(family, obs_dim, act_dim, 256, batch));
      std::printf("round %d %s: %.0f steps/s, products alone %.0f (%.0f%%)\n", r + 1, algo.c_str(), ours[algo].back(),
                  ceilings[algo].back(), 100 * ours[algo].back() / ceilings[algo].back());
      std::fflush(stdout);
    }
    if (with_pytorch) {
      pytorch.push_back(pytorch_steps_per_second(pytorch_script, updates * 50));
      if (pytorch.back() < 0) {
        std::fprintf(stderr, "error: %s gave no steps_per_second line (python3-torch installed?)\n",
                     pytorch_script.c_str());
        return 1;
      }
      std::printf("round %d pytorch td3: %.0f steps/s\n", r + 1, pytorch.back());
      std::fflush(stdout);
    }
  }
  const auto best = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
  std::vector<double> shares_of_td3;
  std::printf("\n| agent | steps/s median | best | products alone median | best | share median | best | "
              "vs PyTorch median |\n|---|---|---|---|---|---|---|---|\n");
  for (const auto& algo : compared) {
    std::vector<double> shares;
    for (std::size_t r = 0; r < ours[algo].size(); ++r) shares.push_back(ours[algo][r] / ceilings[algo][r]);
    const std::string versus = algo == "td3" && with_pytorch
                                   ? std::to_string(median(ours[algo]) / median(pytorch)).substr(0, 4) + "x"
                                   : "";
    std::printf("| %s | %.0f | %.0f | %.0f | %.0f | %.0f%% | %.0f%% | %s |\n", algo.c_str(), median(ours[algo]),
                best(ours[algo]), median(ceilings[algo]), best(ceilings[algo]), 100 * median(shares),
                100 * best(shares), versus.c_str());
  }
  if (with_pytorch) std::printf("| pytorch td3 | %.0f | %.0f | | | | | |\n", median(pytorch), best(pytorch));
  return 0;
}
