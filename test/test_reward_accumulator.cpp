// Accumulated reward r_avg(n), r_sum(n): values fixed by the definition, cleared at each episode.
#include <gtest/gtest.h>

#include "pomdp_rl/environment/reward_accumulator.h"

namespace environment = pomdp_rl::environment;

namespace {

std::vector<double> push_all(environment::RewardAccumulator& acc, const std::vector<double>& rewards) {
  std::vector<double> out;
  for (double r : rewards) out.push_back(acc.push(r));
  return out;
}

TEST(RewardAccumulator, SumAndAverageOverTheLastNRewards) {
  environment::RewardAccumulator sum(environment::parse_reward_shaping("sum:3"));
  environment::RewardAccumulator avg(environment::parse_reward_shaping("avg:3"));
  sum.begin_episode();
  avg.begin_episode();
  const std::vector<double> rewards = {1, 2, 3, 4, 5, 6, 7};
  EXPECT_EQ(push_all(sum, rewards), (std::vector<double>{1, 3, 6, 9, 12, 15, 18}));
  EXPECT_EQ(push_all(avg, rewards), (std::vector<double>{1, 1.5, 2, 3, 4, 5, 6}));
}

TEST(RewardAccumulator, WindowIsClearedAtEveryEpisodeStart) {
  environment::RewardAccumulator sum(environment::parse_reward_shaping("sum:5"));
  sum.begin_episode();
  push_all(sum, {10, 10, 10});
  sum.begin_episode();
  EXPECT_EQ(sum.push(1.0), 1.0);  // nothing of the previous episode leaks in
  environment::RewardAccumulator avg(environment::parse_reward_shaping("avg:5"));
  avg.begin_episode();
  push_all(avg, {10, 10, 10});
  avg.begin_episode();
  EXPECT_EQ(avg.push(2.0), 2.0);  // divided by min(n, t) = 1
}

TEST(RewardAccumulator, OriginalAndWindowOfOnePassTheRewardThrough) {
  environment::RewardAccumulator original(environment::parse_reward_shaping("original"));
  environment::RewardAccumulator one(environment::parse_reward_shaping("sum:1"));
  for (double r : {0.5, -2.0, 3.25}) {
    EXPECT_EQ(original.push(r), r);
    EXPECT_EQ(one.push(r), r);
  }
}

TEST(RewardAccumulator, LongEpisodesDoNotDrift) {
  environment::RewardAccumulator sum(environment::parse_reward_shaping("sum:5"));
  sum.begin_episode();
  double last = 0;
  for (int t = 0; t < 100000; ++t) last = sum.push(0.1 * (t % 7));
  // the last five rewards are t = 99995..99999, i.e. t % 7 = 0, 1, 2, 3, 4 (99995 % 7 == 0)
  EXPECT_NEAR(last, 0.1 * (0 + 1 + 2 + 3 + 4), 1e-12);
}

TEST(RewardShaping, BadTextNamesTheFieldAndTheAllowedValues) {
  for (const char* bad : {"avg:0", "sum:-2", "sum:x", "max:5", "avg", "sum:3.5", "avg(5)", "avg5", "sum:+3", "avg: 4"}) {
    try {
      environment::parse_reward_shaping(bad);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("reward: ", 0), 0u) << e.what();
      EXPECT_NE(std::string(e.what()).find("allowed: original, avg:N, sum:N"), std::string::npos);
    }
  }
  EXPECT_EQ(environment::to_string(environment::parse_reward_shaping("avg:5")), "avg:5");
}

}  // namespace
