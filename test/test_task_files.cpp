// Task files: each registered task is its file in config/tasks and rolls out bit for bit as the
// C++ class it replaced did, and a bad file is refused naming the file, the field and the
// allowed values.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "error_of.h"
#include "pomdp_rl/tasks/file_task.h"
#include "pomdp_rl/tasks/tasks.h"

namespace tasks = pomdp_rl::tasks;
namespace fs = std::filesystem;
using pomdp_rl::base::RandomStream;

namespace {

std::string task_file_of(const std::string& name) { return std::string(POMDP_RL_TASK_DIR) + "/" + name + ".yaml"; }

// A digest of a rollout: 20 episodes of random actions (a fifth beyond the control range) with
// the default reset noise, every observation, reward term, reward and end flag, as bytes.
std::uint64_t rollout_digest(tasks::MujocoTask& task) {
  const auto& spec = task.spec();
  RandomStream reset(7), actions(11);
  std::vector<double> action(spec.action_size());
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  const auto add = [&](const void* bytes, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) hash = (hash ^ static_cast<const unsigned char*>(bytes)[i]) * 1099511628211ull;
  };
  for (int episode = 0; episode < 20; ++episode) {
    const auto& first = task.reset(reset);
    add(first.data(), first.size() * sizeof(double));
    for (bool done = false; !done;) {
      for (std::size_t i = 0; i < action.size(); ++i) {
        const double half = 0.6 * (spec.action_high[i] - spec.action_low[i]);
        const double mid = 0.5 * (spec.action_high[i] + spec.action_low[i]);
        action[i] = actions.uniform(mid - half, mid + half);
      }
      const auto& r = task.step(action);
      add(r.observation.data(), r.observation.size() * sizeof(double));
      add(r.reward_terms.data(), r.reward_terms.size() * sizeof(double));
      add(&r.reward, sizeof(double));
      const char flags[3] = {r.terminated, r.truncated, r.unstable};
      add(flags, 3);
      done = r.terminated || r.truncated;
    }
  }
  return hash;
}

// The digests of the registered tasks as C++ classes wrote them (one per robot, before their
// task files replaced them), for the rollouts above: a task file that says the robot whole
// rolls out as the class did, bit for bit.
const std::map<std::string, std::uint64_t> kDigestsOfTheClasses = {
    {"ant", 0x2700222b3f60cef1ull},      {"half_cheetah", 0x9beaba50abbb4f60ull}, {"hopper", 0x8d61635655cebd9bull},
    {"walker2d", 0xac33fdd6deeea142ull}, {"humanoid", 0x823a0cb15752446aull},
    {"inverted_pendulum", 0xfdce1c0ce6791fa0ull}};

class RegisteredTask : public ::testing::TestWithParam<std::string> {};

TEST_P(RegisteredTask, RollsOutAsItsClassDid) {
  ASSERT_EQ(kDigestsOfTheClasses.count(GetParam()), 1u) << "a new registered task has no digest here";
  const auto task = tasks::make_task({GetParam(), ""});
  EXPECT_EQ(rollout_digest(*task), kDigestsOfTheClasses.at(GetParam()));
}

// Its file given by path, as a user's own task is, is the same task.
TEST_P(RegisteredTask, ItsFileByPathIsTheSameTask) {
  const auto registered = tasks::make_task({GetParam(), ""});
  const auto from_file = tasks::make_task({task_file_of(GetParam()), ""});
  EXPECT_EQ(registered->spec().name, from_file->spec().name);
  EXPECT_EQ(registered->spec().observation_layout.size(), from_file->spec().observation_layout.size());
  EXPECT_EQ(rollout_digest(*from_file), kDigestsOfTheClasses.at(GetParam()));
}

TEST(RegisteredTasks, EpisodesEndByTheHealthyRanges) {
  // The digests cover terminations: every task but HalfCheetah (which never falls) ends some of
  // the 20 episodes of random actions before the step limit.
  for (const auto& name : tasks::task_names()) {
    const auto task = tasks::make_task({name, ""});
    RandomStream reset(7), actions(11);
    std::vector<double> action(task->spec().action_size());
    int terminations = 0;
    for (int episode = 0; episode < 20; ++episode) {
      task->reset(reset);
      for (bool done = false; !done;) {
        for (auto& a : action) a = actions.uniform(-1.0, 1.0);
        const auto& r = task->step(action);
        terminations += r.terminated;
        done = r.terminated || r.truncated;
      }
    }
    if (name == "half_cheetah") {
      EXPECT_EQ(terminations, 0) << name;
    } else {
      EXPECT_GT(terminations, 0) << name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, RegisteredTask, ::testing::ValuesIn(tasks::task_names()),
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

// The terms no registered task has: a clipped contact cost (Ant-v4's with use_contact_forces),
// and a healthy reward that an unhealthy state withholds without ending the episode.
TEST_F(BadTaskFile, ContactCostAndHealthyWithoutTermination) {
  std::ifstream in(task_file_of("ant"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto replace = [&](const std::string& a, const std::string& b) {
    ASSERT_NE(text.find(a), std::string::npos) << a;
    text.replace(text.find(a), a.size(), b);
  };
  replace("model: ../../models/ant.xml", "model: " + std::string(POMDP_RL_MODEL_DIR) + "/ant.xml");
  replace("  - {term: ctrl_cost, control_cost: 0.5}",
          "  - {term: ctrl_cost, control_cost: 0.5}\n  - {term: contact_cost, contact_cost: 5.0e-4, clip: [-1, 1]}");
  replace("terminate_when_unhealthy: true", "terminate_when_unhealthy: false");
  const std::string path = (folder_ / "ant_contacts.yaml").string();
  std::ofstream(path) << text;
  const auto task = tasks::make_task({path, ""});
  ASSERT_EQ(task->spec().reward_terms, (std::vector<std::string>{"forward", "healthy", "ctrl_cost", "contact_cost"}));
  RandomStream reset(3), actions(5);
  task->reset(reset);
  std::vector<double> action(8);
  bool touched = false;
  for (int step = 0; step < 300; ++step) {
    for (auto& a : action) a = actions.uniform(-1.0, 1.0);
    const auto& r = task->step(action);
    // -5e-4 x the sum of squares of every body's contact forces (cfrc_ext), each clipped to [-1, 1]
    double sum = 0.0;
    for (int i = 0; i < 6 * task->model()->nbody; ++i) {
      const double f = std::min(1.0, std::max(-1.0, task->data()->cfrc_ext[i]));
      sum += f * f;
    }
    EXPECT_DOUBLE_EQ(r.reward_terms[3], -5.0e-4 * sum);
    touched = touched || sum > 0.0;
    const double z = task->data()->qpos[2];
    const bool healthy = z >= 0.2 && z <= 1.0;
    EXPECT_EQ(r.reward_terms[1], healthy ? 1.0 : 0.0) << "step " << step;
    EXPECT_FALSE(r.terminated) << "step " << step;
    if (r.truncated) break;
  }
  EXPECT_TRUE(touched) << "no contact in 300 steps: the term was not exercised";
  // Lifted above its healthy range, the ant is unhealthy: no healthy reward, and it goes on.
  std::vector<double> qpos(task->model()->qpos0, task->model()->qpos0 + task->model()->nq);
  qpos[2] = 3.0;
  task->set_state(qpos, std::vector<double>(task->model()->nv, 0.0));
  const auto& lifted = task->step(std::vector<double>(8, 0.0));
  EXPECT_EQ(lifted.reward_terms[1], 0.0);
  EXPECT_FALSE(lifted.terminated);
}

TEST_F(BadTaskFile, TheCopyItselfLoads) {
  EXPECT_EQ(error_with("", ""), "");
}

TEST_F(BadTaskFile, UnknownKeyNamesTheAllowedOnes) {
  const std::string path = (folder_ / "robot.yaml").string();
  EXPECT_EQ(error_with("frame_skip: 4", "frame_skips: 4"),
            "task: " + path + ": frame_skips: unknown key (allowed: name, title, description, model, urdf, frame_skip, "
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
            "task: " + path + ": frame_skip: must be an integer in [1, 1000], got 0");
  // Bounds that keep a task finite and quick: a step of a billion physics steps, reset noise of 1e300.
  EXPECT_EQ(error_with("frame_skip: 4", "frame_skip: 1000000000"),
            "task: " + path + ": frame_skip: must be an integer in [1, 1000], got 1000000000");
  EXPECT_EQ(error_with("qvel: {uniform: 5.0e-3}", "qvel: {uniform: 1e300}"),
            "task: " + path + ": reset_noise.qvel.uniform: must be in [0, 10] (qpos in rad or m, qvel per second), got 1e+300");
  EXPECT_NE(error_with("name: hopper", "name: " + std::string(5000, 'p')).find(
                "name: must be 1 to 64 lower-case letters, digits and _"), std::string::npos);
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
