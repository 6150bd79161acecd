// The simulator node's rules (Simulator, simulator.h) without a roscore: lockstep answers, the
// one clock, self-driven episodes and real time's held action, on Hopper.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pomdp_rl/ros/simulator.h"

namespace environment = pomdp_rl::environment;
using pomdp_rl::ros_graph::Simulator;

namespace {

environment::EnvironmentConfig hopper() {
  environment::EnvironmentConfig config;
  config.task.name = "hopper";
  config.seed = 5;
  return config;
}

// What the simulator told its listener.
struct Heard {
  struct Published {
    bool evaluation;
    int episode, step;
    double sim_time;
    std::vector<double> observation;
  };
  std::vector<Published> published;
  std::vector<double> returns;  // of each ended episode
  std::vector<std::pair<int, double>> finished;
  double rewards = 0;  // original rewards published since the last episode's start

  Simulator::Events events() {
    Simulator::Events e;
    e.published = [this](const environment::Environment& env, bool evaluation, double sim_time) {
      const environment::Transition& t = env.last();
      if (t.step == 0) rewards = 0;
      rewards += t.original_reward;
      published.push_back({evaluation, t.episode, t.step, sim_time, t.true_observation});
    };
    e.episode_ended = [this](const environment::Environment&, bool, double episode_return) {
      returns.push_back(episode_return);
      EXPECT_DOUBLE_EQ(episode_return, rewards);
    };
    e.finished = [this](int episodes, double mean) { finished.emplace_back(episodes, mean); };
    return e;
  }
};

const std::vector<double> kStill = {0.0, 0.0, 0.0};

TEST(Simulator, LockstepAnswersOnlyTheObservationThatAwaitsOne) {
  Heard heard;
  Simulator sim(hopper(), true, 0, false, heard.events());
  EXPECT_EQ(sim.act(false, 0, 0, kStill),
            "no train observation awaits an action (episode 0, step 0); call sim/reset to start an episode");
  EXPECT_EQ(sim.command(kStill), "command: no episode has started yet; call sim/reset to start one");
  EXPECT_TRUE(heard.published.empty());

  sim.reset(false);
  ASSERT_EQ(heard.published.size(), 1u);
  EXPECT_TRUE(sim.awaiting_action());
  EXPECT_EQ(sim.act(false, 0, 3, kStill),
            "train action for episode 0 step 3 answers no observation: the one awaiting an answer is episode 0 step 0");
  EXPECT_EQ(sim.act(true, 0, 0, kStill),
            "no eval observation awaits an action (episode 0, step 0); call sim/reset to start an episode");
  EXPECT_EQ(heard.published.size(), 1u);  // nothing advanced
  EXPECT_EQ(sim.act(false, 0, 0, kStill), "");
  EXPECT_EQ(sim.command(kStill), "");  // a command answers the observation published last
  ASSERT_EQ(heard.published.size(), 3u);
  EXPECT_EQ(heard.published.back().step, 2);

  // Still torques: Hopper falls and the episode ends; then nothing awaits an answer.
  for (int step = 2; heard.returns.empty(); ++step) ASSERT_EQ(sim.act(false, 0, step, kStill), "") << step;
  EXPECT_FALSE(sim.awaiting_action());
  EXPECT_EQ(sim.command(kStill),
            "command: no observation awaits an answer (the train episode 0 has ended; call sim/reset to start one)");
  EXPECT_TRUE(heard.finished.empty());  // reset() starts each episode: no end of its own
}

TEST(Simulator, EveryTickAdvancesTheOneClockByDt) {
  Heard heard;
  Simulator sim(hopper(), true, 0, false, heard.events());
  const double dt = sim.spec().dt;
  sim.reset(false);
  sim.act(false, 0, 0, kStill);
  sim.reset(true);  // an evaluation episode while the training one waits
  sim.act(true, 0, 0, kStill);
  sim.act(false, 0, 1, kStill);
  ASSERT_EQ(heard.published.size(), 5u);
  for (std::size_t i = 0; i < heard.published.size(); ++i)
    EXPECT_NEAR(heard.published[i].sim_time, (i + 1) * dt, 1e-12) << i;
  EXPECT_EQ(sim.last_role(), false);
  EXPECT_EQ(heard.published[3].evaluation, true);
  EXPECT_EQ(heard.published[4].step, 2);  // the training episode went on where it was
}

TEST(Simulator, SelfDrivenEpisodesFollowEachOtherAndEnd) {
  Heard heard;
  Simulator sim(hopper(), true, 2, true, heard.events());
  sim.start_driven();
  ASSERT_EQ(heard.published.size(), 1u);
  EXPECT_TRUE(heard.published[0].evaluation);
  for (int i = 0; heard.finished.empty(); ++i) {
    ASSERT_LT(i, 5000);
    ASSERT_EQ(sim.command(kStill), "");
  }
  ASSERT_EQ(heard.returns.size(), 2u);
  ASSERT_EQ(heard.finished.size(), 1u);
  EXPECT_EQ(heard.finished[0].first, 2);
  EXPECT_DOUBLE_EQ(heard.finished[0].second, (heard.returns[0] + heard.returns[1]) / 2);
  int starts = 0;
  for (const auto& p : heard.published) starts += p.step == 0 && p.evaluation;
  EXPECT_EQ(starts, 2);  // the second episode started by itself, and no third
}

TEST(Simulator, RealTimeHoldsTheLatestActionOnTheInstanceTheAgentIsOn) {
  Heard heard;
  Simulator sim(hopper(), false, 0, false, heard.events());
  const std::vector<double> push = {0.5, -0.25, 1.0};
  sim.reset(true);
  EXPECT_EQ(sim.act(true, 7, 7, push), "");  // real time: no (episode, step) to answer
  sim.tick();
  sim.tick();
  // The same two steps on an environment of the same config and role.
  environment::EnvironmentConfig config = hopper();
  config.role = "eval";
  environment::Environment reference(config);
  reference.reset();
  reference.step(push);
  reference.step(push);
  ASSERT_EQ(heard.published.size(), 3u);
  EXPECT_EQ(heard.published.back().observation, reference.last().true_observation);

  EXPECT_EQ(sim.command(kStill), "");
  EXPECT_EQ(sim.act(false, 0, 0, kStill), "");  // the agent is back on training, never reset yet
  sim.tick();
  EXPECT_FALSE(heard.published.back().evaluation);
  EXPECT_EQ(heard.published.back().step, 0);  // its first tick starts its episode
}

TEST(Simulator, RefusesTorquesOfTheWrongLengthOrNotFinite) {
  Heard heard;
  Simulator sim(hopper(), true, 0, false, heard.events());
  EXPECT_EQ(sim.refused_torques({0.0, 0.0}, "torques"),
            "torques has 2 values; hopper takes 3 (one per actuator, in the model's order)");
  EXPECT_EQ(sim.refused_torques({0.0, std::numeric_limits<double>::quiet_NaN(), 0.0}, "command data"),
            "command data[1] is not finite");
  EXPECT_EQ(sim.refused_torques(kStill, "torques"), "");
}

}  // namespace
