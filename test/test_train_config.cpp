// Training options: defaults, and bad input rejected with the option's name before anything runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "pomdp_rl/agents/ppo.h"
#include "pomdp_rl/agents/sac.h"
#include "pomdp_rl/agents/td3.h"
#include "pomdp_rl/base/text.h"
#include "pomdp_rl/tasks/tasks.h"
#include "pomdp_rl/training/trainer.h"

namespace agents = pomdp_rl::agents;
namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace training = pomdp_rl::training;

namespace {

// The message of the std::invalid_argument that a TrainConfig of `yaml` throws ("" when none).
std::string config_error_of(const std::string& yaml) {
  try {
    training::make_train_config(YAML::Load(yaml));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(TrainConfig, DefaultsAreThePapers) {
  const auto td3 = training::make_train_config(YAML::Load("{algo: td3}"));
  EXPECT_EQ(td3.settings<agents::Td3Config>().loop.start_steps, 10000);
  EXPECT_EQ(td3.settings<agents::Td3Config>().loop.update_after, 1000);
  EXPECT_EQ(td3.settings<agents::Td3Config>().loop.update_every, 50);
  EXPECT_EQ(td3.settings<agents::Td3Config>().loop.batch_size, 64);
  EXPECT_EQ(td3.settings<agents::Td3Config>().loop.n, 1);
  EXPECT_EQ(td3.eval_every, 4000);
  EXPECT_EQ(td3.eval_episodes, 5);
  EXPECT_EQ(training::make_train_config(YAML::Load("{algo: mtd3}")).settings<agents::Td3Config>().loop.n, 5);
  EXPECT_EQ(training::make_train_config(YAML::Load("{algo: msac}")).settings<agents::SacConfig>().loop.n, 5);
  EXPECT_EQ(training::make_train_config(YAML::Load("{algo: lstm_td3}")).settings<agents::Td3Config>().history, 5);
  EXPECT_EQ(training::make_train_config(YAML::Load("{algo: lstm_td3}")).settings<agents::Td3Config>().width, 128);
  const auto ppo = training::make_train_config(YAML::Load("{algo: ppo}"));
  EXPECT_EQ(ppo.settings<agents::PpoConfig>().steps_per_epoch, 4000);
  EXPECT_DOUBLE_EQ(ppo.settings<agents::PpoConfig>().pi_lr, 3e-4);
  EXPECT_DOUBLE_EQ(ppo.settings<agents::PpoConfig>().lam, 0.97);
}

TEST(TrainConfig, BadInputNamesTheOption) {
  std::vector<std::string> algorithms;
  for (const auto& type : training::algorithm_types()) algorithms.push_back(type.name);
  EXPECT_EQ(config_error_of("{algo: ddpg}"), "algo: unknown algorithm 'ddpg' (allowed: " + base::joined(algorithms) + ")");
  EXPECT_EQ(config_error_of("{algo: mtd3, n: 0}"), "n: must be >= 1, got 0");
  EXPECT_EQ(config_error_of("{algo: ppo_nstep, n: -2}"), "n: must be >= 1, got -2");
  EXPECT_EQ(config_error_of("{algo: lstm_td3, history: 0}"), "history: must be >= 1, got 0");
  EXPECT_EQ(config_error_of("{algo: lstm_td3, width: 0}"), "width: must be >= 1, got 0");
  EXPECT_EQ(config_error_of("{algo: td3, width: 32}").rfind("width: does not apply", 0), 0u);
  EXPECT_EQ(config_error_of("{algo: sac, act_noise: 0.1}").rfind("act_noise: does not apply to algorithm 'sac'", 0), 0u);
  EXPECT_EQ(config_error_of("{algo: ppo, n: 3}").rfind("n: does not apply to algorithm 'ppo'", 0), 0u);
  EXPECT_EQ(config_error_of("{algo: td3, history: 5}").rfind("history: does not apply", 0), 0u);
  EXPECT_EQ(config_error_of("{speed: 11}"), "speed: unknown option");
  EXPECT_EQ(config_error_of("{task: swimmer}"), "task: unknown task 'swimmer' (allowed: " + base::joined(tasks::task_names()) + ")");
  EXPECT_EQ(config_error_of("{hidden: [256, 0]}"), "hidden: every layer needs at least 1 unit, got [256, 0]");
  EXPECT_EQ(config_error_of("{algo: td3, pi_lr: -1}"), "pi_lr: must be > 0, got -1");
  // Numbers as the tools write them: not finite, hex or padded is refused as such, naming the option.
  EXPECT_EQ(config_error_of("{algo: ppo, vf_lr: .nan}"), "vf_lr: must be a finite decimal number (such as 0.1 or 1e-4), got '.nan'");
  EXPECT_EQ(config_error_of("{act_noise: .inf}"), "act_noise: must be a finite decimal number (such as 0.1 or 1e-4), got '.inf'");
  EXPECT_EQ(config_error_of("{steps: 0x10}"), "steps: must be a decimal integer (such as 5), got '0x10'");
  EXPECT_EQ(config_error_of("{steps: ' 5'}"), "steps: must be a decimal integer (such as 5), got ' 5'");
  EXPECT_EQ(config_error_of("{replay_size: -1}"), "replay_size: must be an integer in [0, 2^64 - 1 = 18446744073709551615], got '-1'");
  EXPECT_EQ(config_error_of("{eval_episodes: 99999999999}"), "eval_episodes: 99999999999 is out of range [-2147483648, 2147483647]");
  EXPECT_EQ(config_error_of("{hidden: [1e8]}"), "hidden[0]: must be a decimal integer (such as 5), got '1e8'");
  EXPECT_EQ(config_error_of("{algo: sac, automatic_alpha: yes}"), "automatic_alpha: must be true or false, got yes");
  EXPECT_EQ(config_error_of("{algo: ppo, pi_output: relu}"), "pi_output: unknown output 'relu' (allowed: tanh, linear)");
  EXPECT_EQ(config_error_of("{steps: many}").rfind("steps: must be a decimal integer", 0), 0u);
  EXPECT_EQ(config_error_of("{variant: flk:p=2}").rfind("flk:p must be in [0, 1]", 0), 0u);
  EXPECT_EQ(config_error_of("{reward: avg:0}").rfind("reward: ", 0), 0u);
}

TEST(TrainConfig, ConfigYamlHoldsEveryApplicableOptionAndReadsBack) {
  const auto config = training::make_train_config(YAML::Load("{algo: msac, n: 3, alpha: 0.1, seed: 4}"));
  const YAML::Node yaml = training::to_yaml(config);
  EXPECT_EQ(yaml["n"].as<int>(), 3);
  EXPECT_FALSE(yaml["act_noise"]);
  EXPECT_EQ(YAML::Dump(training::to_yaml(training::make_train_config(yaml))), YAML::Dump(yaml));
}

TEST(Trainer, RefusesToOverwriteOrToResumeAnotherConfig) {
  const std::string out = ::testing::TempDir() + "trainer_guard";
  std::filesystem::remove_all(out);
  const auto config = training::make_train_config(YAML::Load("{task: inverted_pendulum, algo: td3, steps: 10}"));
  { training::Trainer first(config, out); }
  EXPECT_THROW(training::Trainer(config, out), std::invalid_argument);
  const auto other = training::make_train_config(YAML::Load("{task: inverted_pendulum, algo: td3, steps: 10, seed: 1}"));
  try {
    training::Trainer resumed(other, out, true);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("seed: the run in", 0), 0u) << e.what();
  }
}

}  // namespace

namespace {

TEST(Trainer, ANonFiniteLossStopsTheRunWithACheckpointFromBefore) {
  const std::string out = ::testing::TempDir() + "trainer_fault";
  std::filesystem::remove_all(out);
  // A learning rate this large sends the critics to infinity within a few updates.
  const auto config = training::make_train_config(YAML::Load(
      "{task: inverted_pendulum, algo: td3, steps: 5000, start_steps: 100, update_after: 200, update_every: 50,"
      " eval_every: 100, eval_episodes: 1, q_lr: 1.0e+30, pi_lr: 1.0e+30}"));
  training::Trainer trainer(config, out);
  try {
    trainer.run();
    FAIL() << "the run ended normally";
  } catch (const training::TrainingFault& e) {
    EXPECT_NE(std::string(e.what()).find("is not finite at step"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/COMPLETE"));
  const YAML::Node state = YAML::LoadFile(out + "/checkpoint/trainer_state.yaml");
  EXPECT_LT(state["step"].as<long>(), trainer.step());
  EXPECT_GE(state["step"].as<long>(), 100);
}

}  // namespace

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Evaluations draw from streams of their own: how many evaluation episodes a run plays does not
// change a single training episode.
class TrainingEpisodes : public ::testing::TestWithParam<std::string> {};

TEST_P(TrainingEpisodes, DoNotDependOnEvalEpisodes) {
  const std::string algo = GetParam();
  std::string common = "{task: inverted_pendulum, algo: " + algo + ", steps: 2000, eval_every: 400, hidden: [16, 16]";
  common += training::algorithm_type(algo).loop ? ", start_steps: 200, update_after: 200, update_every: 50" : ", steps_per_epoch: 400";
  std::vector<std::string> episodes;
  for (int eval_episodes : {1, 3}) {
    const std::string out = ::testing::TempDir() + "eval_independence_" + algo + std::to_string(eval_episodes);
    std::filesystem::remove_all(out);
    YAML::Node settings = YAML::Load(common + "}");
    settings["eval_episodes"] = eval_episodes;
    training::Trainer trainer(training::make_train_config(settings), out);
    trainer.run();
    episodes.push_back(read_file(out + "/episodes.csv"));
    std::filesystem::remove_all(out);
  }
  EXPECT_GT(std::count(episodes[0].begin(), episodes[0].end(), '\n'), 10);
  EXPECT_EQ(episodes[0], episodes[1]);
}

// One algorithm of each family but LSTM-TD3 (TD3's loop with other networks): its first row.
std::vector<std::string> first_of_each_family() {
  std::vector<std::string> names, families;
  for (const auto& type : training::algorithm_types()) {
    if (type.family == "lstm_td3" || std::count(families.begin(), families.end(), type.family)) continue;
    families.push_back(type.family);
    names.push_back(type.name);
  }
  return names;
}

INSTANTIATE_TEST_SUITE_P(Algorithms, TrainingEpisodes, ::testing::ValuesIn(first_of_each_family()));

}  // namespace
