// The thinned training record: what it holds is what the run saw (rows at every `every`-th step,
// rewards that add up to episodes.csv's returns, the agent's observation beside the true one),
// a killed and resumed run writes the same record, and a record that cannot fit is refused
// before anything is written.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "pomdp_rl/base/state_io.h"
#include "pomdp_rl/training/trainer.h"
#include "pomdp_rl/training/process.h"

namespace base = pomdp_rl::base;
namespace environment = pomdp_rl::environment;
namespace training = pomdp_rl::training;
namespace fs = std::filesystem;

namespace {

// Every float of a (multi-member) gzip file.
std::vector<float> read_record(const std::string& path) {
  gzFile file = gzopen(path.c_str(), "rb");
  EXPECT_NE(file, nullptr) << path;
  std::vector<float> values;
  float buffer[1024];
  for (int got; (got = gzread(file, buffer, sizeof(buffer))) > 0;)
    values.insert(values.end(), buffer, buffer + got / sizeof(float));
  gzclose(file);
  return values;
}

training::TrainConfig config_of(long record_every, long steps = 1500) {
  return training::make_train_config(YAML::Load(
      "{task: hopper, variant: rn, algo: td3, steps: " + std::to_string(steps) +
      ", eval_every: 500, eval_episodes: 2, start_steps: 200, update_after: 200, update_every: 50, batch_size: 16,"
      " hidden: [16, 16], record_every: " + std::to_string(record_every) + "}"));
}

std::map<long, double> episode_returns(const std::string& episodes_csv) {  // end_step -> return
  std::ifstream in(episodes_csv);
  std::string line;
  std::getline(in, line);
  std::map<long, double> returns;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string end_step, episode, length, ret;
    std::getline(row, end_step, ',');
    std::getline(row, episode, ',');
    std::getline(row, length, ',');
    std::getline(row, ret, ',');
    returns[std::stol(end_step)] = std::stod(ret);
  }
  return returns;
}

TEST(TrainingRecord, HoldsEveryStepTheRunSaw) {
  training::configure_training_process();
  const std::string out = ::testing::TempDir() + "record_every_step";
  fs::remove_all(out);
  training::Trainer trainer(config_of(1), out);
  trainer.run();
  const YAML::Node header = YAML::LoadFile(out + "/record.yaml");
  const auto columns = header["columns"].as<std::vector<std::string>>();
  // step, episode_step, 11 true entries, 11 seen entries, 3 actions, reward
  ASSERT_EQ(columns.size(), 2u + 11 + 11 + 3 + 1);
  EXPECT_EQ(columns[2], "true/rootz.pos");
  EXPECT_EQ(columns[13], "seen/rootz.pos");
  EXPECT_EQ(columns.back(), "reward");
  EXPECT_EQ(header["row_bytes"].as<int>(), 4 * static_cast<int>(columns.size()));
  const std::vector<float> values = read_record(out + "/record.f32.gz");
  const std::size_t width = columns.size();
  ASSERT_EQ(values.size(), 1500 * width);
  // Rows add up to episodes.csv: each episode's rewards sum to its return, in float32.
  const std::map<long, double> returns = episode_returns(out + "/episodes.csv");
  ASSERT_GT(returns.size(), 10u);
  double episode_sum = 0, noise_sum = 0, noise_squares = 0;
  long noise_count = 0, checked = 0;
  for (std::size_t row = 0; row < 1500; ++row) {
    const float* r = &values[row * width];
    ASSERT_EQ(r[0], static_cast<float>(row));
    if (r[1] == 0) episode_sum = 0;
    episode_sum += r[width - 1];
    if (returns.count(row + 1)) {
      EXPECT_NEAR(episode_sum, returns.at(row + 1), 1e-3 * (1 + std::abs(returns.at(row + 1)))) << "row " << row;
      ++checked;
    }
    for (int e = 0; e < 11; ++e) {  // rn: seen = true + N(0, 0.1^2)
      const double noise = r[13 + e] - r[2 + e];
      noise_sum += noise;
      noise_squares += noise * noise;
      ++noise_count;
    }
    for (int a = 0; a < 3; ++a) EXPECT_LE(std::abs(r[24 + a]), 1.0f);
  }
  EXPECT_EQ(checked, static_cast<long>(returns.size()));
  const double mean = noise_sum / noise_count, std = std::sqrt(noise_squares / noise_count - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.005);
  EXPECT_NEAR(std, 0.1, 0.005);
  fs::remove_all(out);
}

TEST(TrainingRecord, ThinnedRowsAndTheSameRecordAfterAKill) {
  training::configure_training_process();
  const std::string root = ::testing::TempDir() + "record_resume";
  fs::remove_all(root);
  const training::TrainConfig config = config_of(7);
  training::Trainer whole(config, root + "/whole");
  whole.run();
  const std::vector<float> record = read_record(root + "/whole/record.f32.gz");
  const std::size_t width = 28, rows = (1500 + 6) / 7;
  ASSERT_EQ(record.size(), rows * width);
  for (std::size_t row = 0; row < rows; ++row) ASSERT_EQ(record[row * width], static_cast<float>(7 * row));

  // Killed after the second checkpoint, mid-episode: the rows appended then are written again.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    training::Trainer killed(config, root + "/killed", false, [](const training::TrainConfig& c, const std::string& role) {
      struct Killing : environment::Environment {
        using environment::Environment::Environment;
        bool training = false;
        long steps = 0;
        const environment::Transition& step(const std::vector<double>& a) override {
          if (training && ++steps == 1234) kill(getpid(), SIGKILL);
          return environment::Environment::step(a);
        }
      };
      environment::EnvironmentConfig e;
      e.task = {c.task, c.model_path};
      e.variant = c.variant;
      e.seed = c.seed;
      e.role = role;
      auto env = std::make_unique<Killing>(e);
      env->training = role == "train";
      return env;
    });
    killed.run();
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status)) << "not killed";
  EXPECT_LT(read_record(root + "/killed/record.f32.gz").size(), record.size());
  training::Trainer resumed(config, root + "/killed", true);
  resumed.run();
  EXPECT_EQ(base::load_text(root + "/whole/record.f32.gz"), base::load_text(root + "/killed/record.f32.gz"));
  EXPECT_EQ(base::load_text(root + "/whole/record.yaml"), base::load_text(root + "/killed/record.yaml"));
  // The resumed run knows the evaluations before the kill too.
  ASSERT_EQ(resumed.evaluations().size(), whole.evaluations().size());
  for (std::size_t i = 0; i < whole.evaluations().size(); ++i)
    EXPECT_NEAR(resumed.evaluations()[i].return_mean, whole.evaluations()[i].return_mean, 1e-3);
  fs::remove_all(root);
}

TEST(TrainingRecord, ARecordThatCannotFitIsRefusedBeforeAnythingIsWritten) {
  const std::string out = ::testing::TempDir() + "record_too_big";
  fs::remove_all(out);
  try {
    training::Trainer trainer(config_of(1, 1'000'000'000'000L), out);
    FAIL() << "a record of 10^12 rows was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("record_every: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("MB free"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_THROW(config_of(-1), std::invalid_argument);
}

}  // namespace
