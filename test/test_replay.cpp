// Replay windows and histories on hand-built trajectories, with values fixed by the maths.
#include <gtest/gtest.h>

#include <filesystem>

#include "pomdp_rl/core/replay_buffer.h"

namespace core = pomdp_rl::core;

namespace {

// Episode A: rewards 1, 2, 3, terminal at its third step. Episode B: 10, 20, 30, 40, truncated
// at its fourth. Episode C: 100, 200, still running. Observation = 100 * episode + step.
core::ReplayBuffer hand_built(std::size_t capacity = 100) {
  core::ReplayBuffer replay(capacity, 1, 1);
  auto add = [&](int episode, int step, double reward, bool terminated, bool truncated) {
    const double o = 100.0 * episode + step;
    replay.add({{o}, {double(step)}, reward, {o + 1}, terminated, truncated});
  };
  add(0, 0, 1, false, false);
  add(0, 1, 2, false, false);
  add(0, 2, 3, true, false);
  add(1, 0, 10, false, false);
  add(1, 1, 20, false, false);
  add(1, 2, 30, false, false);
  add(1, 3, 40, false, true);
  add(2, 0, 100, false, false);
  add(2, 1, 200, false, false);
  return replay;
}

std::vector<float> values(const torch::Tensor& t) {
  const torch::Tensor c = t.to(torch::kFloat32).contiguous().reshape({-1});
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

TEST(NStepWindow, StopsAtTerminalKeepingItsRewardAndBootstrapsNothing) {
  const auto b = hand_built().windows({0, 1, 2}, 3, 0.5);
  EXPECT_EQ(values(b.reward), (std::vector<float>{1 + 0.5f * 2 + 0.25f * 3, 2 + 0.5f * 3, 3}));
  EXPECT_EQ(values(b.bootstrap_discount), (std::vector<float>{0, 0, 0}));
}

TEST(NStepWindow, FullWindowBootstrapsGammaToTheN) {
  const auto b = hand_built().windows({3}, 3, 0.5);
  EXPECT_EQ(values(b.reward), (std::vector<float>{10 + 0.5f * 20 + 0.25f * 30}));
  EXPECT_EQ(values(b.bootstrap_discount), (std::vector<float>{0.125f}));
  EXPECT_EQ(values(b.bootstrap_observation), (std::vector<float>{103}));  // o_{t+3}
}

TEST(NStepWindow, TruncationStopsTheWindowAndBootstrapsFromTheLastObservation) {
  const auto b = hand_built().windows({5, 6}, 3, 0.5);
  EXPECT_EQ(values(b.reward), (std::vector<float>{30 + 20, 40}));  // never the next episode's 100
  EXPECT_EQ(values(b.bootstrap_discount), (std::vector<float>{0.25f, 0.5f}));
  EXPECT_EQ(values(b.bootstrap_observation), (std::vector<float>{104, 104}));
}

TEST(NStepWindow, StopsAtTheNewestStoredTransition) {
  const auto b = hand_built().windows({7, 8}, 5, 0.5);
  EXPECT_EQ(values(b.reward), (std::vector<float>{100 + 100, 200}));
  EXPECT_EQ(values(b.bootstrap_discount), (std::vector<float>{0.25f, 0.5f}));
  EXPECT_EQ(values(b.bootstrap_observation), (std::vector<float>{202, 202}));
}

TEST(NStepWindow, OneStepIsTheTd3AndSacOneStepTarget) {
  const auto replay = hand_built();
  std::vector<std::size_t> all;
  for (std::size_t i = 0; i < replay.size(); ++i) all.push_back(i);
  const auto b = replay.windows(all, 1, 0.99);
  EXPECT_EQ(values(b.reward), (std::vector<float>{1, 2, 3, 10, 20, 30, 40, 100, 200}));
  // gamma (1 - terminated): only the terminal transition has no bootstrap
  const float g = 0.99f;
  EXPECT_EQ(values(b.bootstrap_discount), (std::vector<float>{g, g, 0, g, g, g, g, g, g}));
  EXPECT_EQ(values(b.bootstrap_observation), values(b.observation + 1));
}

TEST(History, HoldsOnlyStepsOfTheCurrentEpisodeMaskedByLength) {
  const auto b = hand_built().windows({3, 4, 5, 2}, 1, 0.5, /*history=*/2);
  // B0 starts an episode: none of A's steps may appear.
  EXPECT_EQ(values(b.history_length), (std::vector<float>{0, 1, 2, 2}));
  EXPECT_EQ(values(b.history_observation[0]), (std::vector<float>{0, 0}));
  EXPECT_EQ(values(b.history_observation[1]), (std::vector<float>{100, 0}));   // B0, then padding
  EXPECT_EQ(values(b.history_observation[2]), (std::vector<float>{100, 101})); // B0, B1, oldest first
  EXPECT_EQ(values(b.history_action[2]), (std::vector<float>{0, 1}));
  EXPECT_EQ(values(b.history_observation[3]), (std::vector<float>{0, 1}));     // A0, A1
  // The history before the bootstrap observation o_{t+1} ends with step t itself.
  EXPECT_EQ(values(b.bootstrap_history_length), (std::vector<float>{1, 2, 2, 2}));
  EXPECT_EQ(values(b.bootstrap_history_observation[0]), (std::vector<float>{100, 0}));
  EXPECT_EQ(values(b.bootstrap_history_observation[2]), (std::vector<float>{101, 102}));
}

TEST(History, OverwrittenStepsAreNotRead) {
  // Capacity 5: A0..A2 and B0 are overwritten; the oldest stored is B1, whose B0 is gone.
  const auto replay = hand_built(5);
  EXPECT_EQ(replay.size(), 5u);
  const auto b = replay.windows({0}, 1, 0.5, 3);
  EXPECT_EQ(values(b.observation), (std::vector<float>{101}));
  EXPECT_EQ(values(b.history_length), (std::vector<float>{0}));
  EXPECT_EQ(values(replay.windows({1}, 1, 0.5, 3).history_observation[0]), (std::vector<float>{101, 0, 0}));
}

TEST(Replay, SaveAndLoadRoundTrip) {
  const auto replay = hand_built(6);
  const std::string path = ::testing::TempDir() + "replay_roundtrip.bin";
  replay.save(path);
  core::ReplayBuffer loaded(6, 1, 1);
  loaded.load(path);
  const std::vector<std::size_t> all = {0, 1, 2, 3, 4, 5};
  const auto a = replay.windows(all, 3, 0.9, 2), b = loaded.windows(all, 3, 0.9, 2);
  EXPECT_TRUE(torch::equal(a.reward, b.reward));
  EXPECT_TRUE(torch::equal(a.bootstrap_discount, b.bootstrap_discount));
  EXPECT_TRUE(torch::equal(a.history_observation, b.history_observation));
  core::ReplayBuffer other(7, 1, 1);
  EXPECT_THROW(other.load(path), std::invalid_argument);
}

}  // namespace
