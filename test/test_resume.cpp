// Exact resume: a run killed with SIGKILL mid-episode, mid-evaluation or mid-checkpoint and then
// resumed writes the same progress.csv and episodes.csv as the run that was never interrupted,
// but for the wall_ columns; with every observer in the agent's chain too (their episode state). The run trains in a child process whose environments kill it at
// the chosen point; the parent resumes it from its folder as `train --resume` would.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "pomdp_rl/degradation/observers.h"
#include "pomdp_rl/learning/flat_adam.h"
#include "pomdp_rl/learning/named_state.h"
#include "pomdp_rl/training/trainer.h"
#include "pomdp_rl/training/process.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace environment = pomdp_rl::environment;
namespace learning = pomdp_rl::learning;
namespace training = pomdp_rl::training;
namespace fs = std::filesystem;

namespace {

enum class KillPoint { kNever, kMidEpisode, kMidEvaluation, kMidCheckpoint };

// An in-process environment that sends SIGKILL to its own process at the kill point.
class KillingEnvironment : public environment::EnvironmentInterface {
 public:
  KillingEnvironment(std::unique_ptr<environment::EnvironmentInterface> inner, bool evaluation, KillPoint point)
      : inner_(std::move(inner)), evaluation_(evaluation), point_(point) {}
  const tasks::TaskSpec& task_spec() const override { return inner_->task_spec(); }
  const base::ObservationLayout& observation_layout() const override { return inner_->observation_layout(); }
  const std::vector<double>& reset() override {
    ++resets_;
    return inner_->reset();
  }
  const environment::Transition& step(const std::vector<double>& action) override {
    const environment::Transition& t = inner_->step(action);
    ++steps_;
    const bool episode_goes_on = !t.terminated && !t.truncated;
    // After the first checkpoint (step 500), inside an episode.
    if (!evaluation_ && point_ == KillPoint::kMidEpisode && steps_ >= 700 && episode_goes_on) kill(getpid(), SIGKILL);
    // Inside the first episode of the second evaluation (3 episodes each).
    if (evaluation_ && point_ == KillPoint::kMidEvaluation && resets_ == 4 && t.step == 3) kill(getpid(), SIGKILL);
    return t;
  }
  const environment::Transition& last() const override { return inner_->last(); }
  std::string save_state() const override {
    // The second checkpoint: the agent and the training environment are written, this is not.
    if (evaluation_ && point_ == KillPoint::kMidCheckpoint && ++saves_ == 2) kill(getpid(), SIGKILL);
    return inner_->save_state();
  }
  void load_state(const std::string& state) override { inner_->load_state(state); }

 private:
  std::unique_ptr<environment::EnvironmentInterface> inner_;
  bool evaluation_;
  KillPoint point_;
  long steps_ = 0;
  int resets_ = 0;
  mutable int saves_ = 0;
};

training::TrainConfig config_of(const std::string& algo, const std::string& observer) {
  // Hopper under noise and a delay, learning from an accumulated reward: every kind of state an
  // episode carries (contacts and warm start, a stage's buffer, the reward window). Small
  // networks and short loops, by the options that apply to the algorithm.
  const std::vector<std::string> options = training::option_names(algo);
  const auto applies = [&](const std::string& name) {
    return std::find(options.begin(), options.end(), name) != options.end();
  };
  std::string yaml = "{task: hopper, variant: rn+dly:k=2, reward: avg:3, algo: " + algo +
                     ", steps: 1500, eval_every: 500, eval_episodes: 3";
  if (!observer.empty()) yaml += ", observer: '" + observer + "'";
  if (applies("steps_per_epoch")) yaml += ", steps_per_epoch: 300";
  if (applies("start_steps")) yaml += ", start_steps: 200, update_after: 200, update_every: 50, batch_size: 16";
  if (applies("width")) yaml += ", width: 8";
  if (applies("hidden")) yaml += ", hidden: [16, 16]";
  return training::make_train_config(YAML::Load(yaml + "}"));
}

void train(const training::TrainConfig& config, const std::string& out, KillPoint point) {
  training::Trainer trainer(config, out, false, [point](const training::TrainConfig& c, const std::string& role) {
    return std::make_unique<KillingEnvironment>(training::make_in_process_environment(c, role), role == "eval", point);
  });
  trainer.run();
}

// The file without the columns whose names start with wall_.
std::string without_wall_columns(const std::string& path) {
  std::ifstream in(path);
  std::string line, result;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    if (keep.empty())
      for (const auto& f : fields) keep.push_back(f.rfind("wall_", 0) != 0);
    for (std::size_t i = 0; i < fields.size(); ++i)
      if (i < keep.size() && keep[i]) result += fields[i] + ",";
    result += "\n";
  }
  return result;
}

struct Case {
  std::string algo;
  KillPoint point;
  std::string name;
  std::string observer;  // "" for none
};

class ExactResume : public ::testing::TestWithParam<Case> {};

TEST_P(ExactResume, WritesTheUninterruptedRunsFiles) {
  training::configure_training_process();
  const Case& c = GetParam();
  const training::TrainConfig config = config_of(c.algo, c.observer);
  const std::string root = ::testing::TempDir() + "exact_resume_" + c.name;
  fs::remove_all(root);
  const std::string whole = root + "/whole", killed = root + "/killed";
  train(config, whole, KillPoint::kNever);

  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    train(config, killed, c.point);
    _exit(0);  // not killed: the test below fails on the exit status
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the run was not killed, status " << status;
  ASSERT_FALSE(fs::exists(killed + "/COMPLETE"));

  training::Trainer resumed(config, killed, true);
  resumed.run();
  ASSERT_TRUE(fs::exists(killed + "/COMPLETE"));
  for (const std::string file : {"progress.csv", "episodes.csv"})
    EXPECT_EQ(without_wall_columns(whole + "/" + file), without_wall_columns(killed + "/" + file)) << file;
  const std::string episodes = without_wall_columns(whole + "/episodes.csv");
  EXPECT_GT(std::count(episodes.begin(), episodes.end(), '\n'), 20);  // many episodes, some cut by the kill
  fs::remove_all(root);
}

// One algorithm of each family of the registry (the others are the same code with other presets).
std::vector<std::string> one_per_family() {
  std::vector<std::string> algos, families;
  for (const auto& type : training::algorithm_types())
    if (std::find(families.begin(), families.end(), type.family) == families.end()) {
      families.push_back(type.family);
      algos.push_back(type.name);
    }
  return algos;
}

std::vector<Case> cases() {
  std::vector<Case> all;
  for (const std::string& algo : one_per_family())
    for (const auto& [point, name] : {std::pair{KillPoint::kMidEpisode, "mid_episode"},
                                      std::pair{KillPoint::kMidEvaluation, "mid_evaluation"},
                                      std::pair{KillPoint::kMidCheckpoint, "mid_checkpoint"}})
      all.push_back({algo, point, algo + "_" + name, ""});
  // Every observer, each with an episode in progress at the kill, before the agent's networks.
  std::string every_observer;
  for (const auto& type : pomdp_rl::degradation::observer_types())
    every_observer += (every_observer.empty() ? "" : "+") + type.name;
  for (const std::string algo : {"td3", "ppo"})
    all.push_back({algo, KillPoint::kMidEpisode, algo + "_mid_episode_every_observer", every_observer});
  return all;
}

INSTANTIATE_TEST_SUITE_P(Agents, ExactResume, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

}  // namespace

// Checkpoint pieces are read by name: a file of the positional format is refused, naming the
// file and the piece it lacks; a piece written by name reads back exactly.
TEST(NamedCheckpointPieces, ReadBackByNameAndRefuseThePositionalFormat) {
  const std::string dir = ::testing::TempDir() + "named_pieces";
  std::filesystem::create_directories(dir);
  torch::Tensor w = torch::arange(6, torch::kFloat32).reshape({2, 3}).requires_grad_();
  learning::FlatAdam adam({w}, 1e-3);
  w.mutable_grad().fill_(1.0);  // the gradient lives in the optimiser's flat buffer: written in place
  adam.step();
  adam.save(dir + "/adam.pt");
  // A copy loaded from the file takes the same next step as the original.
  torch::Tensor v = w.detach().clone().requires_grad_();
  learning::FlatAdam again({v}, 1e-3);
  again.load(dir + "/adam.pt");
  for (auto* p : {&w, &v}) p->mutable_grad().fill_(-0.5);
  const torch::Tensor before = w.detach().clone();
  adam.step();
  again.step();
  EXPECT_FALSE(torch::equal(w, before));
  EXPECT_TRUE(torch::equal(w, v));
  learning::FlatAdam fresh({before.clone().requires_grad_()}, 1e-3);  // no state: another step
  EXPECT_THROW(fresh.load(dir + "/nonexistent.pt"), std::invalid_argument);
  torch::save(std::vector<torch::Tensor>{torch::zeros({6}), torch::zeros({6}), torch::tensor({1L})}, dir + "/old.pt");
  try {
    again.load(dir + "/old.pt");
    FAIL() << "a positional optimiser state was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "checkpoint: " + dir + "/old.pt has no 'exp_avg' (a checkpoint of another format)");
  }
  learning::save_named_values({{"explore_stream", "1 2 3"}, {"gradient_steps", "7"}}, dir + "/state.yaml");
  EXPECT_EQ(learning::load_named_values(dir + "/state.yaml", {"gradient_steps"}).at("gradient_steps"), "7");
  std::ofstream(dir + "/old.txt") << "1 2 3\n4 5 6\n7\n";
  EXPECT_THROW(learning::load_named_values(dir + "/old.txt", {"explore_stream"}), std::invalid_argument);
}
