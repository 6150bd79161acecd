// The deployable policy: for each exportable algorithm, a quickly trained run's exported actor,
// read back and run on Eigen, gives libtorch's deterministic actions (the agent's own act()) to
// 1e-6 on 1000 observations of the run's task and variant (with the run's observer, the policy
// given what the agent was given and running the observer itself); and a policy file of another
// format version, a truncated or corrupt one, an observation of another layout and an observer
// that the file does not carry are refused by name.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "pomdp_rl/base/text.h"
#include "pomdp_rl/degradation/stages.h"
#include "pomdp_rl/environment/observed_environment.h"
#include "pomdp_rl/robot/eigen_policy.h"
#include "pomdp_rl/tasks/tasks.h"
#include "pomdp_rl/training/policy_export.h"
#include "pomdp_rl/training/trained_run.h"
#include "pomdp_rl/training/trainer.h"
#include "pomdp_rl/training/process.h"
#include "error_of.h"

namespace base = pomdp_rl::base;
namespace environment = pomdp_rl::environment;
namespace robot = pomdp_rl::robot;
namespace learning = pomdp_rl::learning;
namespace training = pomdp_rl::training;
namespace fs = std::filesystem;

namespace {

std::string temp_folder() {
  char name[] = "/tmp/pomdp_rl_policy_XXXXXX";
  return mkdtemp(name);
}

// A short run that updates its networks (or a PPO epoch), checkpointed at its end.
std::string quick_run(const std::string& folder, const std::string& settings_yaml) {
  const training::TrainConfig config = training::make_train_config(YAML::Load(settings_yaml));
  training::Trainer trainer(config, folder);
  trainer.run();
  return folder;
}

struct Case {
  std::string name, settings;
};

class ExportedPolicy : public ::testing::TestWithParam<Case> {};

TEST_P(ExportedPolicy, GivesLibtorchsDeterministicActions) {
  training::configure_training_process();
  const std::string root = temp_folder();
  const std::string run = quick_run(root + "/run", GetParam().settings);
  const std::string path = root + "/policy.bin";
  robot::write_policy_file(training::export_policy(run), path);
  robot::EigenPolicy policy = robot::EigenPolicy::load(path);

  const training::TrainedRun trained = training::verify_trained_run(run);
  const training::TrainConfig& config = trained.config;
  const auto env = training::agent_environment(config, "eval");  // what the agent's networks read
  const auto agent = training::load_trained_agent(trained, training::agent_shape(*env));
  // What the robot gives the policy: the observation before the observer.
  const auto* observed = dynamic_cast<const environment::ObservedEnvironment*>(env.get());
  const environment::EnvironmentInterface& given = observed ? observed->inner() : *env;
  EXPECT_EQ(policy.file().task, config.task);
  EXPECT_EQ(policy.file().algorithm, config.algo);
  EXPECT_EQ(policy.file().observer, config.observer);
  policy.check_layout(given.observation_layout());  // the layout after the variant's stages

  double largest = 0;
  int observations = 0;
  learning::EpisodeHistory no_history;
  while (observations < 1000) {
    std::vector<double> o = env->reset();
    policy.begin_episode();
    for (;;) {
      const std::vector<double> expected = agent->act(o, no_history, true);
      const std::vector<double>& got = policy.act(given.last().observation);
      ASSERT_EQ(got.size(), expected.size());
      for (std::size_t i = 0; i < got.size(); ++i) largest = std::max(largest, std::abs(got[i] - expected[i]));
      if (++observations == 1000) break;
      const environment::Transition& t = env->step(expected);
      if (t.terminated || t.truncated) break;
      o = t.observation;
    }
  }
  EXPECT_LE(largest, 1e-6) << GetParam().name;
  std::printf("%s: largest difference %.3g over 1000 observations\n", GetParam().name.c_str(), largest);
  fs::remove_all(root);
}

const char* const kOffPolicy = "start_steps: 200, update_after: 200, update_every: 50, steps: 600, eval_every: 600, "
                               "eval_episodes: 1";
const char* const kPpo = "steps_per_epoch: 300, pi_iters: 5, vf_iters: 5, steps: 600, eval_every: 600, eval_episodes: 1";

// One case per exportable row of the registry, each on another task (Humanoid included) and
// every other one through a stage, and PPO's linear mean besides: a new row is covered as added.
std::vector<Case> export_cases() {
  const auto& task_names = pomdp_rl::tasks::task_names();
  const auto& stages = pomdp_rl::degradation::stage_types();
  std::vector<Case> cases;
  for (const auto& type : training::algorithm_types()) {
    if (!type.export_actor) continue;
    const std::size_t i = cases.size();
    const std::string variant = i % 2 ? stages[i % stages.size()].name : "mdp";
    const std::string settings = "{task: " + task_names[i % task_names.size()] + ", variant: " + variant +
                                 ", algo: " + type.name + ", " + (type.loop ? kOffPolicy : kPpo);
    cases.push_back({type.name, settings + "}"});
    if (type.name == "ppo") cases.push_back({"ppo_linear", settings + ", pi_output: linear}"});
  }
  // With observers: each family's actor behind a chain of them, on the noise it is for.
  cases.push_back({"td3_observer", std::string("{task: hopper, variant: rv, observer: 'fd:dt=0.008+stack:2', algo: td3, ") +
                                       kOffPolicy + "}"});
  cases.push_back({"sac_observer", std::string("{task: walker2d, variant: rsm, observer: 'hold+ema:0.5', algo: sac, ") +
                                       kOffPolicy + "}"});
  cases.push_back({"ppo_observer", std::string("{task: hopper, variant: rn, observer: kf, algo: ppo, ") + kPpo + "}"});
  return cases;
}

INSTANTIATE_TEST_SUITE_P(EveryExportableAlgorithm, ExportedPolicy, ::testing::ValuesIn(export_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) { return info.param.name; });

// The registry decides what can be exported: the list of exportable algorithms that export's
// refusal gives is exactly the rows with an export.
TEST(ExportedPolicy, RefusalListsEveryExportableRowOfTheRegistry) {
  std::vector<std::string> exportable;
  for (const auto& type : training::algorithm_types())
    if (type.export_actor) exportable.push_back(type.name);
  EXPECT_EQ(training::exportable_algorithms(), base::joined(exportable));
  EXPECT_FALSE(exportable.empty());
}

// A small valid policy, written to a file, for the refusals.
robot::PolicyFile small_policy() {
  robot::PolicyFile p;
  p.task = "hopper";
  p.algorithm = "td3";
  p.variant = "mdp";
  p.observation_layout = {{"a.pos", base::EntryKind::kPosition}, {"a.vel", base::EntryKind::kVelocity}};
  p.action_low = {-1};
  p.action_high = {1};
  robot::PolicyLayer hidden{2, 3, robot::LayerActivation::kRelu, {1, 2, 3, 4, 5, 6}, {0.1f, 0.2f, 0.3f}};
  robot::PolicyLayer out{3, 1, robot::LayerActivation::kNone, {0.5f, -0.5f, 0.25f}, {0.0f}};
  p.layers = {hidden, out};
  return p;
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void write_bytes(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

TEST(PolicyFile, ComputesTheDocumentedFunction) {
  const std::string root = temp_folder();
  robot::write_policy_file(small_policy(), root + "/p.bin");
  robot::EigenPolicy policy = robot::EigenPolicy::load(root + "/p.bin");
  // h = relu(W1 o + b1) with o = (1, -1): (1-2+0.1, 3-4+0.2, 5-6+0.3) -> all negative -> 0; a = tanh(0) = 0.
  EXPECT_EQ(policy.act({1, -1})[0], 0.0);
  // o = (1, 0): h = (1.1, 3.2, 5.3), z = 0.55 - 1.6 + 1.325 = 0.275.
  EXPECT_NEAR(policy.act({1, 0})[0], std::tanh(0.55 - 1.6 + 1.325), 1e-6);
  fs::remove_all(root);
}

TEST(PolicyFile, RefusesOtherVersionsTruncatedAndCorruptFiles) {
  const std::string root = temp_folder(), path = root + "/p.bin";
  robot::write_policy_file(small_policy(), path);
  const std::string good = read_bytes(path);

  std::string other_version = good;
  other_version.replace(0, std::string("pomdp_rl_policy 2").size(), "pomdp_rl_policy 7");
  write_bytes(path, other_version);
  EXPECT_NE(error_of([&] { robot::read_policy_file(path); }).find("format version 7; this build reads versions 1 and 2"),
            std::string::npos);

  // Version 1 (before observers) has no observer line: read as observer none.
  std::string version_1 = good;
  version_1.replace(0, std::string("pomdp_rl_policy 2").size(), "pomdp_rl_policy 1");
  version_1.erase(version_1.find("observer none\n"), std::string("observer none\n").size());
  write_bytes(path, version_1);
  EXPECT_EQ(robot::read_policy_file(path).observer, "none");

  write_bytes(path, good.substr(0, good.size() - 5));
  EXPECT_NE(error_of([&] { robot::read_policy_file(path); }).find("truncated"), std::string::npos);
  write_bytes(path, good.substr(0, good.find("layers")));
  EXPECT_NE(error_of([&] { robot::read_policy_file(path); }).find("ends before its 'layers' line: truncated"),
            std::string::npos);

  std::string corrupt = good;
  corrupt[corrupt.size() - 3] ^= 0x10;  // one bit of a weight
  write_bytes(path, corrupt);
  EXPECT_NE(error_of([&] { robot::read_policy_file(path); }).find("checksum"), std::string::npos);

  write_bytes(path, "PK\x03\x04 a zip archive");
  EXPECT_NE(error_of([&] { robot::read_policy_file(path); }).find("not a pomdp_rl policy file"), std::string::npos);
  EXPECT_NE(error_of([&] { robot::read_policy_file(root + "/none.bin"); }).find("cannot open"), std::string::npos);
  fs::remove_all(root);
}

TEST(PolicyFile, RefusesAnObservationOfAnotherLayout) {
  robot::EigenPolicy policy(small_policy());
  const std::string error = error_of([&] {
    policy.check_layout({{"a.pos", base::EntryKind::kPosition}, {"b.vel", base::EntryKind::kVelocity}});
  });
  EXPECT_NE(error.find("entry 1 is b.vel (velocity) where a.vel (velocity) was expected"), std::string::npos) << error;
  EXPECT_NE(error_of([&] { policy.act({1.0}); }).find("1 entries; the policy reads 2"), std::string::npos);
  EXPECT_NE(error_of([&] { policy.act({1.0, NAN}); }).find("observation[1] (a.vel) is not finite"), std::string::npos);
}

// With an observer the first layer reads the observer's output: stack:2 of two entries gives four,
// zeros before the episode's first observation, and begin_episode() forgets the last episode.
TEST(PolicyFile, RunsItsObserverOnTheObservations) {
  robot::PolicyFile p = small_policy();
  p.observer = "stack:k=2";
  EXPECT_NE(error_of([&] { robot::EigenPolicy{p}; }).find("layer 0 takes 2 inputs where the observer gives 4"),
            std::string::npos);
  p.layers = {{4, 1, robot::LayerActivation::kNone, {1, 10, 100, 1000}, {0.0f}}};
  p.output = robot::PolicyOutput::kLinear;
  p.action_low = {-1e9};
  p.action_high = {1e9};
  const std::string root = temp_folder();
  robot::write_policy_file(p, root + "/p.bin");
  robot::EigenPolicy policy = robot::EigenPolicy::load(root + "/p.bin");
  EXPECT_EQ(policy.file().observer, "stack:k=2");
  EXPECT_EQ(policy.act({1, 2})[0], 2100.0);   // (0, 0, 1, 2)
  EXPECT_EQ(policy.act({3, 4})[0], 4321.0);   // (1, 2, 3, 4)
  policy.begin_episode();
  EXPECT_EQ(policy.act({5, 6})[0], 6500.0);   // (0, 0, 5, 6)
  fs::remove_all(root);
}

TEST(PolicyExport, RefusesLstmTd3AndAFolderWithoutARun) {
  training::configure_training_process();
  const std::string root = temp_folder();
  EXPECT_NE(error_of([&] { training::export_policy(root); }).find("config.yaml"), std::string::npos)
      << error_of([&] { training::export_policy(root); });
  // No update: the run only needs a checkpoint.
  const std::string run = quick_run(root + "/lstm", "{task: hopper, algo: lstm_td3, start_steps: 100, "
                                                    "update_after: 1000, steps: 200, eval_every: 200, eval_episodes: 1}");
  EXPECT_NE(error_of([&] { training::export_policy(run); }).find("algorithm lstm_td3 cannot be exported"), std::string::npos);
  fs::remove_all(root);
}

}  // namespace
