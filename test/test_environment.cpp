// The environment: a task through its degradation chain and reward shaping, as an agent sees it.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>

#include "pomdp_rl/environment/environment.h"

namespace base = pomdp_rl::base;
namespace environment = pomdp_rl::environment;

namespace {

environment::EnvironmentConfig config(const std::string& task, const std::string& variant,
                               const std::string& reward = "original", std::uint64_t seed = 0) {
  environment::EnvironmentConfig c;
  c.task = {task, ""};
  c.variant = variant;
  c.reward = reward;
  c.seed = seed;
  return c;
}

TEST(Environment, TheResetObservationIsTransformedToo) {
  environment::Environment flicker(config("hopper", "flk:p=1"));
  EXPECT_EQ(flicker.reset(), std::vector<double>(11, 0.0));
  EXPECT_NE(flicker.last().true_observation, std::vector<double>(11, 0.0));
  environment::Environment rv(config("hopper", "rv"));
  EXPECT_EQ(rv.reset().size(), 5u);
  EXPECT_EQ(rv.observation_layout().size(), 5u);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(rv.last().observation[i], rv.last().true_observation[i]);
}

TEST(Environment, ReportsTheOriginalRewardBesideTheAccumulatedOne) {
  environment::Environment env(config("hopper", "mdp", "sum:3"));
  env.reset();
  const std::vector<double> action = {0.1, 0.2, 0.3};
  std::vector<double> originals;
  for (int t = 0; t < 5; ++t) {
    const auto& tr = env.step(action);
    originals.push_back(tr.original_reward);
    double expected = 0;
    for (int k = std::max(0, t - 2); k <= t; ++k) expected += originals[k];
    EXPECT_NEAR(tr.reward, expected, 1e-12) << t;
    EXPECT_EQ(tr.step, t + 1);
  }
  env.reset();
  const auto& first = env.step(action);
  EXPECT_DOUBLE_EQ(first.reward, first.original_reward);  // cleared at the episode start
  EXPECT_EQ(first.episode, 1);
}

TEST(Environment, SameSeedGivesIdenticalEpisodesAndRolesAreSeparate) {
  environment::Environment a(config("walker2d", "rn+rsm", "original", 3));
  environment::Environment b(config("walker2d", "rn+rsm", "original", 3));
  environment::EnvironmentConfig eval_config = config("walker2d", "rn+rsm", "original", 3);
  eval_config.role = "eval";
  environment::Environment eval(eval_config);
  const std::vector<double> action(6, 0.3);
  for (int episode = 0; episode < 3; ++episode) {
    ASSERT_EQ(a.reset(), b.reset());
    EXPECT_NE(a.last().true_observation, eval.reset());
    for (int t = 0; t < 50; ++t) {
      const auto& ta = a.step(action);
      const auto& tb = b.step(action);
      ASSERT_EQ(ta.observation, tb.observation);
      ASSERT_EQ(ta.reward, tb.reward);
    }
  }
}

TEST(Environment, BadConfigurationFailsBeforeAnythingRuns) {
  EXPECT_THROW(environment::Environment(config("hoper", "mdp")), std::invalid_argument);
  EXPECT_THROW(environment::Environment(config("hopper", "flk:p=3")), std::invalid_argument);
  EXPECT_THROW(environment::Environment(config("hopper", "mdp", "avg:0")), std::invalid_argument);
}

}  // namespace

// The stream names docs/training.md lists are the ones the code makes.
TEST(StreamNames, TheDocsListEveryStreamTheCodeNames) {
  std::ifstream in(std::string(POMDP_RL_TEST_DATA) + "/../../docs/training.md");
  ASSERT_TRUE(in) << "docs/training.md";
  std::string line, section;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) inside = line == "## Seeds";
    else if (inside && line.rfind("- `", 0) == 0) section += line + "\n";
  }
  std::set<std::string> documented;
  const std::regex item("- `([^`]+)`");
  for (std::sregex_iterator m(section.begin(), section.end(), item), end; m != end; ++m)
    documented.insert((*m)[1]);
  const std::vector<std::string> names = base::stream_names();
  EXPECT_EQ(documented, std::set<std::string>(names.begin(), names.end()));
  EXPECT_EQ(base::degradation_stream("eval", 2, "rn"), "eval/degrade/2/rn");
}
