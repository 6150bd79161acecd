// Reward, termination, truncation, reset noise and bad input of each task, on constructed states.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numeric>

#include "pomdp_rl/base/text.h"
#include "pomdp_rl/tasks/tasks.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;

namespace {

std::vector<double> qpos0(const tasks::MujocoTask& task) {
  return std::vector<double>(task.model()->qpos0, task.model()->qpos0 + task.model()->nq);
}

std::vector<double> zeros(int n) { return std::vector<double>(n, 0.0); }

// Steps once from the given state with the given action.
const tasks::StepResult& step_from(tasks::MujocoTask& task, std::vector<double> qpos,
                                  std::vector<double> qvel, const std::vector<double>& action) {
  task.set_state(qpos, qvel);
  return task.step(action);
}

double sum(const std::vector<double>& values) {
  return std::accumulate(values.begin(), values.end(), 0.0);
}

TEST(Hopper, LayoutIsPositionsThenClippedVelocities) {
  auto task = tasks::make_task({"hopper", ""});
  const auto& layout = task->spec().observation_layout;
  ASSERT_EQ(layout.size(), 11u);
  EXPECT_EQ(layout[0].name, "rootz.pos");
  EXPECT_EQ(layout[1].name, "rooty.pos");
  EXPECT_EQ(layout[5].name, "rootx.vel");
  for (int i = 0; i < 11; ++i)
    EXPECT_EQ(layout[i].kind, i < 5 ? base::EntryKind::kPosition : base::EntryKind::kVelocity);
  // A rootx velocity of 50 is observed clipped to 10; the root keeps moving at 50 in the air.
  auto qvel = zeros(6);
  qvel[0] = 50;
  const auto& r = step_from(*task, qpos0(*task), qvel, zeros(3));
  EXPECT_DOUBLE_EQ(r.observation[5], 10.0);
  EXPECT_NEAR(task->data()->qvel[0], 50.0, 1e-9);
}

TEST(Hopper, RewardIsForwardVelocityPlusHealthyMinusControlCost) {
  auto task = tasks::make_task({"hopper", ""});
  auto qvel = zeros(6);
  qvel[0] = 1.5;
  task->set_state(qpos0(*task), qvel);
  const double x_before = task->data()->qpos[0];
  const std::vector<double> action = {0.5, -0.5, 1.0};
  const auto& r = task->step(action);
  const double forward = (task->data()->qpos[0] - x_before) / (0.002 * 4);
  EXPECT_NEAR(r.reward_terms[0], forward, 1e-12);
  EXPECT_DOUBLE_EQ(r.reward_terms[1], 1.0);
  EXPECT_DOUBLE_EQ(r.reward_terms[2], -1e-3 * 1.5);
  EXPECT_NEAR(r.reward, sum(r.reward_terms), 1e-12);
  EXPECT_FALSE(r.terminated);
  // Actions are clipped to [-1, 1] before they act; the cost is taken on the action as sent,
  // as Gymnasium v4 does: 1e-3 * (2^2 + 0^2 + 3^2) = 0.013.
  const auto& clipped = step_from(*task, qpos0(*task), zeros(6), {2.0, 0.0, -3.0});
  EXPECT_DOUBLE_EQ(clipped.reward_terms[2], -0.013);
  EXPECT_DOUBLE_EQ(task->data()->ctrl[0], 1.0);
  EXPECT_DOUBLE_EQ(task->data()->ctrl[2], -1.0);
}

TEST(Hopper, TerminatesOnHeightAngleAndStateRange) {
  auto task = tasks::make_task({"hopper", ""});
  EXPECT_FALSE(step_from(*task, qpos0(*task), zeros(6), zeros(3)).terminated);
  auto low = qpos0(*task);
  low[1] = 0.65;  // z <= 0.7
  const auto& fallen = step_from(*task, low, zeros(6), zeros(3));
  EXPECT_TRUE(fallen.terminated);
  EXPECT_DOUBLE_EQ(fallen.reward_terms[1], 1.0);  // healthy reward paid on the terminating step
  auto tilted = qpos0(*task);
  tilted[2] = 0.25;  // |angle| >= 0.2
  EXPECT_TRUE(step_from(*task, tilted, zeros(6), zeros(3)).terminated);
  tilted[2] = -0.15;
  EXPECT_FALSE(step_from(*task, tilted, zeros(6), zeros(3)).terminated);
  auto fast = zeros(6);
  fast[0] = 150;  // |qvel| >= 100, judged on the unclipped velocity
  EXPECT_TRUE(step_from(*task, qpos0(*task), fast, zeros(3)).terminated);
}

TEST(Walker2d, TerminatesOutsideHeightAndAngleRanges) {
  auto task = tasks::make_task({"walker2d", ""});
  EXPECT_FALSE(step_from(*task, qpos0(*task), zeros(9), zeros(6)).terminated);
  for (const auto& change : std::vector<std::pair<int, double>>{{1, 0.75}, {1, 2.1}, {2, 1.1}, {2, -1.1}}) {
    auto qpos = qpos0(*task);
    qpos[change.first] = change.second;
    EXPECT_TRUE(step_from(*task, qpos, zeros(9), zeros(6)).terminated)
        << "qpos[" << change.first << "] = " << change.second;
  }
  auto qpos = qpos0(*task);
  qpos[2] = 0.9;
  const auto& r = step_from(*task, qpos, zeros(9), std::vector<double>(6, 0.5));
  EXPECT_FALSE(r.terminated);
  EXPECT_DOUBLE_EQ(r.reward_terms[2], -1e-3 * 6 * 0.25);
  EXPECT_EQ(r.observation.size(), 17u);
}

TEST(HalfCheetah, NeverTerminatesAndPaysVelocityMinusControlCost) {
  auto task = tasks::make_task({"half_cheetah", ""});
  auto upside_down = qpos0(*task);
  upside_down[2] = M_PI;
  const std::vector<double> action(6, -1.0);
  task->set_state(upside_down, zeros(9));
  const double x_before = task->data()->qpos[0];
  const auto& r = task->step(action);
  EXPECT_FALSE(r.terminated);
  EXPECT_NEAR(r.reward_terms[0], (task->data()->qpos[0] - x_before) / 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(r.reward_terms[1], -0.1 * 6);
  EXPECT_NEAR(r.reward, sum(r.reward_terms), 1e-12);
  // The cost is on the action as sent: 0.1 * 2^2 = 0.4, though the actuator sees 1.
  const auto& outside = step_from(*task, qpos0(*task), zeros(9), {2.0, 0, 0, 0, 0, 0});
  EXPECT_DOUBLE_EQ(outside.reward_terms[1], -0.4);
  EXPECT_DOUBLE_EQ(task->data()->ctrl[0], 1.0);
}

TEST(Ant, ForwardVelocityUsesTheTorsoBodyAndHeightBoundsTerminate) {
  auto task = tasks::make_task({"ant", ""});
  EXPECT_EQ(task->spec().observation_size(), 27u);
  EXPECT_EQ(task->spec().observation_layout[0].name, "root.z");
  EXPECT_EQ(task->spec().observation_layout[13].name, "root.vx");
  auto qvel = zeros(14);
  qvel[0] = 0.8;
  task->set_state(qpos0(*task), qvel);
  const double x_before = task->data()->xpos[3 * 1];
  const auto& r = task->step(std::vector<double>(8, 0.5));
  EXPECT_NEAR(r.reward_terms[0], (task->data()->xpos[3] - x_before) / 0.05, 1e-12);
  EXPECT_DOUBLE_EQ(r.reward_terms[1], 1.0);
  EXPECT_DOUBLE_EQ(r.reward_terms[2], -0.5 * 8 * 0.25);
  EXPECT_FALSE(r.terminated);
  // The cost is on the action as sent: 0.5 * 8 * 1.5^2 = 9, though the actuators see 1.
  const auto& outside = step_from(*task, qpos0(*task), zeros(14), std::vector<double>(8, -1.5));
  EXPECT_DOUBLE_EQ(outside.reward_terms[2], -9.0);
  EXPECT_DOUBLE_EQ(task->data()->ctrl[7], -1.0);
  auto high = qpos0(*task);
  high[2] = 1.2;  // z > 1.0
  EXPECT_TRUE(step_from(*task, high, zeros(14), zeros(8)).terminated);
}

TEST(InvertedPendulum, PaysOnePerStepAndTerminatesPastPointTwoRadians) {
  auto task = tasks::make_task({"inverted_pendulum", ""});
  EXPECT_DOUBLE_EQ(task->spec().action_low[0], -3.0);
  EXPECT_DOUBLE_EQ(task->spec().action_high[0], 3.0);
  const auto& upright = step_from(*task, {0.0, 0.1}, zeros(2), {0.0});
  EXPECT_DOUBLE_EQ(upright.reward, 1.0);
  EXPECT_FALSE(upright.terminated);
  EXPECT_TRUE(step_from(*task, {0.0, 0.25}, zeros(2), {0.0}).terminated);
  EXPECT_TRUE(step_from(*task, {0.0, -0.25}, zeros(2), {0.0}).terminated);
}

class EveryTask : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryTask, TruncatesAtExactlyOneThousandSteps) {
  auto task = tasks::make_task({GetParam(), ""});
  base::RandomStream rng(1);
  task->reset(rng);
  const std::vector<double> action(task->spec().action_size(), 0.0);
  for (int t = 1; t <= 1000; ++t) {
    const auto& r = task->step(action);
    ASSERT_EQ(r.truncated, t == 1000) << "step " << t;
  }
  EXPECT_EQ(task->episode_step(), 1000);
  task->reset(rng);
  EXPECT_EQ(task->episode_step(), 0);
  EXPECT_FALSE(task->step(action).truncated);
}

TEST_P(EveryTask, ResetDrawsFreshNoiseFromTheStream) {
  auto a = tasks::make_task({GetParam(), ""});
  auto b = tasks::make_task({GetParam(), ""});
  base::RandomStream rng_a(7), rng_b(7);
  const auto first = a->reset(rng_a);
  const auto second = a->reset(rng_a);
  EXPECT_NE(first, second) << "every episode must start from a new state";
  EXPECT_EQ(first, b->reset(rng_b)) << "the same stream gives the same episodes";
  EXPECT_EQ(second, b->reset(rng_b));
}

TEST_P(EveryTask, RejectsWrongLengthAndNonFiniteActionsWithoutStepping) {
  auto task = tasks::make_task({GetParam(), ""});
  base::RandomStream rng(3);
  task->reset(rng);
  const std::size_t n = task->spec().action_size();
  const double time = task->data()->time;
  try {
    task->step(std::vector<double>(n + 1, 0.0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action: " + GetParam() + " takes " + std::to_string(n)),
              std::string::npos) << e.what();
  }
  std::vector<double> bad(n, 0.0);
  bad[n - 1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(task->step(bad), std::invalid_argument);
  bad[n - 1] = std::numeric_limits<double>::infinity();
  try {
    task->step(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action[" + std::to_string(n - 1) + "]: must be finite"),
              std::string::npos) << e.what();
  }
  EXPECT_EQ(task->data()->time, time);
  EXPECT_EQ(task->episode_step(), 0);
}

TEST_P(EveryTask, DivergingSimulationEndsTheEpisodeWithAFlagAndFiniteObservation) {
  std::filesystem::remove("MUJOCO_LOG.TXT");
  ::testing::internal::CaptureStderr();
  auto task = tasks::make_task({GetParam(), ""});
  base::RandomStream rng(5);
  const std::vector<double> before = task->reset(rng);
  const std::vector<double> action(task->spec().action_size(), 0.0);
  for (double bad_value : {std::numeric_limits<double>::quiet_NaN(), 1e30}) {
    auto qvel = zeros(task->model()->nv);
    qvel[task->model()->nv - 1] = bad_value;
    task->set_state(qpos0(*task), qvel);
    const auto& r = task->step(action);
    EXPECT_TRUE(r.unstable) << bad_value;
    EXPECT_TRUE(r.terminated);
    EXPECT_EQ(r.observation, before);  // the last finite observation is passed on
    for (double v : r.observation) EXPECT_TRUE(std::isfinite(v));
    EXPECT_TRUE(std::isfinite(r.reward));
  }
  task->reset(rng);
  EXPECT_FALSE(task->step(action).unstable);
  // MuJoCo's warnings go to stderr (the run's log), not to a file in the working directory.
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
  if (!warnings.empty()) {
    EXPECT_NE(warnings.find("MuJoCo warning: "), std::string::npos) << warnings;
  }
}

INSTANTIATE_TEST_SUITE_P(Tasks, EveryTask, ::testing::ValuesIn(tasks::task_names()));

TEST(ResetNoise, HopperIsUniformWithinFiveThousandths) {
  auto task = tasks::make_task({"hopper", ""});
  base::RandomStream rng(11);
  const int n = 4000;
  double mean = 0, square = 0, max_abs = 0;
  for (int i = 0; i < n; ++i) {
    task->reset(rng);
    const double noise = task->data()->qpos[1] - 1.25;
    mean += noise / n;
    square += noise * noise / n;
    max_abs = std::max(max_abs, std::abs(task->data()->qvel[3]));
  }
  EXPECT_LE(max_abs, 5e-3);
  EXPECT_NEAR(mean, 0.0, 5 * 2.9e-3 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(square), 5e-3 / std::sqrt(3.0), 1.5e-4);  // uniform(-s, s) has sd s/sqrt(3)
}

TEST(ResetNoise, AntVelocitiesAreNormalWithSdPointOne) {
  auto task = tasks::make_task({"ant", ""});
  base::RandomStream rng(12);
  const int n = 4000;
  double square = 0, max_qpos_noise = 0;
  for (int i = 0; i < n; ++i) {
    task->reset(rng);
    square += task->data()->qvel[7] * task->data()->qvel[7] / n;
    max_qpos_noise = std::max(max_qpos_noise, std::abs(task->data()->qpos[8] - task->model()->qpos0[8]));
  }
  EXPECT_NEAR(std::sqrt(square), 0.1, 0.005);
  EXPECT_LE(max_qpos_noise, 0.1);
  EXPECT_GT(max_qpos_noise, 0.09);
}

TEST(TaskFactory, UnknownTaskNamesTheFieldAndTheAllowedValues) {
  try {
    tasks::make_task({"swimmer", ""});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "task: unknown task 'swimmer' (allowed: " + base::joined(tasks::task_names()) + ")");
  }
}

}  // namespace

namespace {

// A task loaded with another's saved state steps on exactly, bit for bit, as that one does:
// what makes a run resumed in the middle of an episode the uninterrupted run.
class SavedState : public ::testing::TestWithParam<std::string> {};

TEST_P(SavedState, StepsOnExactlyAsTheOriginal) {
  auto original = tasks::make_task({GetParam(), ""});
  base::RandomStream rng(5);
  original->reset(rng);
  std::vector<double> action(original->spec().action_size());
  const auto random_action = [&] {
    for (double& a : action) a = rng.uniform(-1.2, 1.2);  // some outside the bounds, as PPO sends
    return action;
  };
  for (int i = 0; i < 15; ++i) random_action(), original->step(action);
  base::StateWriter saved;
  original->save_state(saved);
  std::vector<std::vector<double>> actions(40);
  for (auto& a : actions) a = random_action();

  auto restored = tasks::make_task({GetParam(), ""});
  base::StateReader reader(saved.bytes(), "state");
  restored->load_state(reader);
  reader.expect_end();
  EXPECT_EQ(restored->episode_step(), original->episode_step());
  for (const auto& a : actions) {
    const tasks::StepResult expected = original->step(a);
    const tasks::StepResult& got = restored->step(a);
    ASSERT_EQ(got.observation, expected.observation);
    ASSERT_EQ(got.reward_terms, expected.reward_terms);
    ASSERT_EQ(got.terminated, expected.terminated);
    if (expected.terminated) break;
  }
  // The state of another robot is refused by name.
  auto other = tasks::make_task({GetParam() == "hopper" ? "walker2d" : "hopper", ""});
  base::StateReader wrong(saved.bytes(), "state");
  EXPECT_THROW(other->load_state(wrong), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Tasks, SavedState, ::testing::ValuesIn(tasks::task_names()));

}  // namespace
