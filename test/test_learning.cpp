// Real learning: on InvertedPendulum (a random policy scores under 10) each algorithm reaches a
// mean evaluation return of at least 500 within a small budget. The budgets shorten start_steps
// and evaluate more often than the paper; every other setting is the paper's default.
// LSTM-TD3 is the exception: at the paper's width of 128 it first passes 500 after 14k-16k steps
// (seeds 1 and 0), about 260 s on this machine; three minutes would need 84-97% of the update's
// arithmetic bound (bench/RESULTS.md), where it runs at 61-75%. Its test runs the same
// architecture and protocol at width 32.
#include <gtest/gtest.h>

#include <filesystem>

#include "pomdp_rl/core/trainer.h"

namespace core = pomdp_rl::core;

namespace {

struct Budget {
  std::string algo;
  std::string settings;  // YAML
};

class LearnsInvertedPendulum : public ::testing::TestWithParam<Budget> {};

TEST_P(LearnsInvertedPendulum, ReachesFiveHundred) {
  core::configure_training_process();
  const Budget& b = GetParam();
  YAML::Node settings = YAML::Load(b.settings);
  settings["task"] = "inverted_pendulum";
  settings["algo"] = b.algo;
  settings["eval_every"] = 2000;
  const core::TrainConfig config = core::make_train_config(settings);
  const std::string out = ::testing::TempDir() + "learning_" + b.algo;
  std::filesystem::remove_all(out);
  core::Trainer trainer(config, out);
  trainer.run(nullptr, [](const core::EvaluationResult& r) { return r.return_mean >= 500; });
  ASSERT_FALSE(trainer.evaluations().empty());
  double best = 0;
  for (const auto& e : trainer.evaluations()) best = std::max(best, e.return_mean);
  std::printf("%s: best evaluation %.1f after %ld steps\n", b.algo.c_str(), best, trainer.step());
  EXPECT_GE(best, 500.0);
  EXPECT_LT(trainer.evaluations().front().return_mean, 100.0);  // it learned: it did not start there
  std::filesystem::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(
    Algorithms, LearnsInvertedPendulum,
    ::testing::Values(Budget{"td3", "{steps: 40000, start_steps: 1000}"},
                      Budget{"mtd3", "{steps: 40000, start_steps: 1000, n: 3}"},
                      Budget{"sac", "{steps: 30000, start_steps: 1000}"},
                      Budget{"msac", "{steps: 30000, start_steps: 1000, n: 3}"},
                      Budget{"ppo", "{steps: 150000}"},
                      Budget{"lstm_td3", "{steps: 40000, start_steps: 1000, width: 32}"}),
    [](const ::testing::TestParamInfo<Budget>& info) { return info.param.algo; });

}  // namespace
