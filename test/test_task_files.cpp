// Task files: each registered task's file in config/tasks gives the registered task's rollouts
// bit for bit, and a bad file is refused naming the file, the field and the allowed values.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "error_of.h"
#include "pomdp_rl/tasks/file_task.h"
#include "pomdp_rl/tasks/tasks.h"

namespace tasks = pomdp_rl::tasks;
namespace fs = std::filesystem;
using pomdp_rl::base::RandomStream;

namespace {

std::string task_file_of(const std::string& name) { return std::string(POMDP_RL_TASK_DIR) + "/" + name + ".yaml"; }

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

class TaskFileOfEveryTask : public ::testing::TestWithParam<std::string> {};

TEST_P(TaskFileOfEveryTask, SaysTheSameSpec) {
  const auto registered = tasks::make_task({GetParam(), ""});
  const auto from_file = tasks::make_task({task_file_of(GetParam()), ""});
  const auto& a = registered->spec();
  const auto& b = from_file->spec();
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.observation_layout.size(), b.observation_layout.size());
  for (std::size_t i = 0; i < a.observation_layout.size(); ++i) {
    EXPECT_EQ(a.observation_layout[i].name, b.observation_layout[i].name) << i;
    EXPECT_EQ(a.observation_layout[i].kind, b.observation_layout[i].kind) << i;
  }
  EXPECT_EQ(a.action_low, b.action_low);
  EXPECT_EQ(a.action_high, b.action_high);
  EXPECT_EQ(a.reward_terms, b.reward_terms);
  EXPECT_EQ(a.frame_skip, b.frame_skip);
  EXPECT_EQ(a.timestep, b.timestep);
  EXPECT_EQ(a.max_episode_steps, b.max_episode_steps);
}

// 20 episodes of random actions (a fifth beyond the control range, so that clipping and the
// control cost on the action as sent are exercised) with the default reset noise: the same
// observations, reward terms, rewards and ends, bit for bit.
TEST_P(TaskFileOfEveryTask, RollsOutBitForBitAsTheRegisteredTask) {
  const auto registered = tasks::make_task({GetParam(), ""});
  const auto from_file = tasks::make_task({task_file_of(GetParam()), ""});
  const auto& spec = registered->spec();
  RandomStream reset_a(7), reset_b(7), actions(11);
  std::vector<double> action(spec.action_size());
  long steps = 0, terminations = 0;
  for (int episode = 0; episode < 20; ++episode) {
    ASSERT_TRUE(same_bits(registered->reset(reset_a), from_file->reset(reset_b))) << "episode " << episode;
    for (bool done = false; !done;) {
      for (std::size_t i = 0; i < action.size(); ++i) {
        const double half = 0.6 * (spec.action_high[i] - spec.action_low[i]);
        const double mid = 0.5 * (spec.action_high[i] + spec.action_low[i]);
        action[i] = actions.uniform(mid - half, mid + half);
      }
      const auto& a = registered->step(action);
      const auto& b = from_file->step(action);
      ++steps;
      ASSERT_TRUE(same_bits(a.observation, b.observation)) << "episode " << episode << " step " << a.observation.size();
      ASSERT_TRUE(same_bits(a.reward_terms, b.reward_terms)) << "episode " << episode;
      ASSERT_TRUE(same_bits(a.reward, b.reward)) << "episode " << episode;
      ASSERT_EQ(a.terminated, b.terminated);
      ASSERT_EQ(a.truncated, b.truncated);
      ASSERT_EQ(a.unstable, b.unstable);
      terminations += a.terminated;
      done = a.terminated || a.truncated;
    }
  }
  EXPECT_GT(steps, 20);
  // Every task but HalfCheetah (which never falls) ends episodes by its healthy ranges here.
  if (GetParam() != "half_cheetah") {
    EXPECT_GT(terminations, 0);
  }
}

// What the task file of every registered task is: a test of the registry, so a new task needs
// its file (or a reason in this list why it has none).
TEST(TaskFiles, EveryRegisteredTaskHasOne) {
  for (const auto& name : tasks::task_names()) EXPECT_TRUE(fs::exists(task_file_of(name))) << name;
}

INSTANTIATE_TEST_SUITE_P(Registered, TaskFileOfEveryTask, ::testing::ValuesIn(tasks::task_names()),
                         [](const auto& info) { return info.param; });

// A copy of hopper.yaml in a scratch folder with `edit` applied (old text -> new text), its model
// given by absolute path.
class BadTaskFile : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("pomdp_rl_task_files_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  std::string with(const std::string& old_text, const std::string& new_text) {
    std::ifstream in(task_file_of("hopper"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string model = "model: ../../models/hopper.xml";
    text.replace(text.find(model), model.size(), "model: " + std::string(POMDP_RL_MODEL_DIR) + "/hopper.xml");
    if (!old_text.empty()) {
      const auto at = text.find(old_text);
      EXPECT_NE(at, std::string::npos) << old_text;
      if (at != std::string::npos) text.replace(at, old_text.size(), new_text);
    }
    const std::string path = (folder_ / "robot.yaml").string();
    std::ofstream(path) << text;
    return path;
  }

  std::string error_with(const std::string& old_text, const std::string& new_text) {
    const std::string path = with(old_text, new_text);
    return error_of([&] { tasks::make_task({path, ""}); });
  }

  fs::path folder_;
};

TEST_F(BadTaskFile, TheCopyItselfLoads) {
  EXPECT_EQ(error_with("", ""), "");
}

TEST_F(BadTaskFile, UnknownKeyNamesTheAllowedOnes) {
  const std::string path = (folder_ / "robot.yaml").string();
  EXPECT_EQ(error_with("frame_skip: 4", "frame_skips: 4"),
            "task: " + path + ": frame_skips: unknown key (allowed: name, title, description, model, frame_skip, "
            "max_episode_steps, observation, forward, reward, healthy, reset_noise)");
  EXPECT_EQ(error_with("velocity_clip: 10", "velocity_clamp: 10"),
            "task: " + path + ": observation.velocity_clamp: unknown key (allowed: qpos, qvel, velocity_clip, data)");
}

TEST_F(BadTaskFile, JointOrBodyTheModelLacks) {
  const std::string path = (folder_ / "robot.yaml").string();
  EXPECT_EQ(error_with("forward: {qpos: rootx}", "forward: {qpos: root_x}"),
            "task: " + path + ": forward.qpos: the model has no hinge or slide joint and no qpos entry 'root_x' "
            "(allowed: rootx.pos, rootz.pos, rooty.pos, thigh_joint.pos, leg_joint.pos, foot_joint.pos, or an index 0-5)");
  EXPECT_EQ(error_with("forward: {qpos: rootx}", "forward: {body: torsoo, axis: x}"),
            "task: " + path + ": forward.body: the model has no body 'torsoo' (allowed: world, torso, thigh, leg, foot)");
}

TEST_F(BadTaskFile, IndexOutOfRange) {
  const std::string path = (folder_ / "robot.yaml").string();
  EXPECT_EQ(error_with("qpos: {from: 1}", "qpos: [1, 6]"),
            "task: " + path + ": observation.qpos: index 6 is out of range (qpos has 6 entries, 0-5)");
  EXPECT_EQ(error_with("{state: {from: 2}", "{state: {from: 12}"),
            "task: " + path + ": healthy.ranges[0].state: range [12, 12) is out of range (the model has 12 entries)");
}

TEST_F(BadTaskFile, NonFiniteOrBadNumbers) {
  const std::string path = (folder_ / "robot.yaml").string();
  EXPECT_EQ(error_with("forward_velocity: 1.0", "forward_velocity: .nan"),
            "task: " + path + ": reward[0].forward_velocity: must be a finite decimal number (such as 0.1 or 1e-4), got '.nan'");
  EXPECT_EQ(error_with("frame_skip: 4", "frame_skip: 0"),
            "task: " + path + ": frame_skip: must be an integer >= 1, got 0");
  EXPECT_EQ(error_with("above: 0.7}", "above: 0.7, below: 0.5}"),
            "task: " + path + ": healthy.ranges[1]: needs above < below");
  EXPECT_EQ(error_with("qvel: {uniform: 5.0e-3}", "qvel: {gaussian: 5.0e-3}"),
            "task: " + path + ": reset_noise.qvel.gaussian: unknown key (allowed: uniform, normal)");
}

TEST_F(BadTaskFile, ChoicesNameTheAllowedValues) {
  const std::string path = (folder_ / "robot.yaml").string();
  EXPECT_EQ(error_with("velocity_clip: 10", "velocity_clip: 10\n  data: [cfrc]"),
            "task: " + path + ": observation.data[0]: unknown value 'cfrc' (allowed: cinert, cvel, qfrc_actuator, cfrc_ext)");
  EXPECT_EQ(error_with("- {term: ctrl_cost, control_cost: 1.0e-3}", "- {term: ctrl_cost, effort_cost: 1.0e-3}"),
            "task: " + path + ": reward[2].effort_cost: unknown key (allowed: term, forward_velocity, healthy, "
            "control_cost, contact_cost, clip)");
}

TEST_F(BadTaskFile, ModelThatDoesNotLoad) {
  const std::string path = (folder_ / "robot.yaml").string();
  const std::string error = error_with("/hopper.xml", "/no_such_robot.xml");
  EXPECT_EQ(error.rfind("task: " + path + ": model: cannot load MJCF file '" + POMDP_RL_MODEL_DIR + "/no_such_robot.xml'", 0), 0u)
      << error;
}

TEST_F(BadTaskFile, FileThatIsNotThere) {
  const std::string path = (folder_ / "absent.yaml").string();
  const std::string error = error_of([&] { tasks::make_task({path, ""}); });
  EXPECT_EQ(error, "task: " + path + " not found");
}

}  // namespace
