// Replay windows and histories on hand-built trajectories, with values fixed by the maths.
#include <gtest/gtest.h>

#include <filesystem>

#include "pomdp_rl/learning/replay_buffer.h"

namespace learning = pomdp_rl::learning;

namespace {

// Episode A: rewards 1, 2, 3, terminal at its third step. Episode B: 10, 20, 30, 40, truncated
// at its fourth. Episode C: 100, 200, still running. Observation = 100 * episode + step.
learning::ReplayBuffer hand_built(std::size_t capacity = 100) {
  learning::ReplayBuffer replay(capacity, 1, 1);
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

void expect_same_windows(const learning::ReplayBuffer& a, const learning::ReplayBuffer& b) {
  ASSERT_EQ(a.size(), b.size());
  std::vector<std::size_t> all(a.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const auto x = a.windows(all, 3, 0.9, 2), y = b.windows(all, 3, 0.9, 2);
  for (const auto& [p, q] : {std::pair{x.observation, y.observation}, {x.action, y.action}, {x.reward, y.reward},
                             {x.bootstrap_observation, y.bootstrap_observation},
                             {x.bootstrap_discount, y.bootstrap_discount}, {x.history_observation, y.history_observation},
                             {x.history_length, y.history_length},
                             {x.bootstrap_history_observation, y.bootstrap_history_observation}})
    EXPECT_TRUE(torch::equal(p, q));
}

TEST(Replay, CheckpointsAreAppendOnlySegmentsThatLoadBackExactly) {
  namespace fs = std::filesystem;
  const std::string root = ::testing::TempDir() + "replay_segments";
  fs::remove_all(root);
  for (const char* d : {"/a", "/b", "/c"}) fs::create_directories(root + d);
  // Capacity 6: the 9 transitions of hand_built and 4 more wrap the ring around.
  auto replay = hand_built(6);
  replay.save(root + "/a", "");
  learning::ReplayBuffer from_a(6, 1, 1);
  from_a.load(root + "/a");
  expect_same_windows(replay, from_a);

  replay.add({{201}, {1}, 300, {202}, false, false});
  replay.add({{202}, {2}, 400, {203}, false, true});
  replay.save(root + "/b", root + "/a");
  // b links a's segment (it still holds stored transitions) and writes only the two new ones.
  std::size_t linked = 0, segments = 0;
  for (const auto& entry : fs::directory_iterator(root + "/b")) {
    if (entry.path().extension() != ".seg") continue;
    ++segments;
    linked += entry.hard_link_count() == 2;
  }
  EXPECT_EQ(segments, 2u);
  EXPECT_EQ(linked, 1u);
  learning::ReplayBuffer from_b(6, 1, 1);
  from_b.load(root + "/b");
  expect_same_windows(replay, from_b);

  // Six more: a's segment holds nothing stored any more and is left out; c loads alone.
  for (int step = 0; step < 6; ++step) replay.add({{300.0 + step}, {0}, 1, {301.0 + step}, false, false});
  replay.save(root + "/c", root + "/b");
  fs::remove_all(root + "/a");
  fs::remove_all(root + "/b");
  learning::ReplayBuffer from_c(6, 1, 1);
  from_c.load(root + "/c");
  expect_same_windows(replay, from_c);
  // c holds one segment, transitions 11-16; a segment stores a next observation only where it
  // is not the next transition's observation, here only for its last transition: 8 bytes of
  // magic, 4 x 8 of header, 6 x (obs 4 + act 4 + reward 4 + 2 flags + step 8 + 1 flag) + 4.
  std::vector<fs::path> c_segments;
  for (const auto& entry : fs::directory_iterator(root + "/c"))
    if (entry.path().extension() == ".seg") c_segments.push_back(entry.path());
  ASSERT_EQ(c_segments.size(), 1u);
  EXPECT_EQ(c_segments[0].filename(), "replay_000000000011_000000000017.seg");
  EXPECT_EQ(fs::file_size(c_segments[0]), 8u + 32u + 6u * 23u + 4u);

  learning::ReplayBuffer other(7, 1, 1);
  EXPECT_THROW(other.load(root + "/c"), std::invalid_argument);
  for (const auto& entry : fs::directory_iterator(root + "/c"))
    if (entry.path().extension() == ".seg") fs::remove(entry.path());
  try {
    from_c.load(root + "/c");
    FAIL() << "a replay with its segment removed loaded";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("replay_"), std::string::npos) << e.what();
  }
}

}  // namespace
