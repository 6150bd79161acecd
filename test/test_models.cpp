// Each model against the figures read off the benchmark models (test/data/tasks_reference.json,
// a copy of the shared reference): sizes, masses, gears, qpos0, and the state and v4 reward
// sum after the fixed open-loop rollouts of 10 and 50 steps.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <regex>
#include <set>

#include "pomdp_rl/tasks/tasks.h"

namespace tasks = pomdp_rl::tasks;

namespace {

YAML::Node reference() {
  static const YAML::Node root = YAML::LoadFile(std::string(POMDP_RL_TEST_DATA) + "/tasks_reference.json");
  return root;
}

std::vector<double> as_vector(const YAML::Node& node) { return node.as<std::vector<double>>(); }

class ModelReference : public ::testing::TestWithParam<int> {
 protected:
  YAML::Node entry() const { return reference()["tasks"][GetParam()]; }
};

TEST_P(ModelReference, SizesMassesGearsAndQpos0) {
  const YAML::Node ref = entry();
  auto task = tasks::make_task({ref["task"].as<std::string>(), ""});
  const mjModel* m = task->model();
  EXPECT_EQ(m->nq, ref["nq"].as<int>());
  EXPECT_EQ(m->nv, ref["nv"].as<int>());
  EXPECT_EQ(m->nu, ref["nu"].as<int>());
  ASSERT_EQ(m->nbody, ref["nbody"].as<int>());
  EXPECT_DOUBLE_EQ(m->opt.timestep, ref["timestep"].as<double>());
  EXPECT_EQ(task->spec().frame_skip, ref["frame_skip"].as<int>());
  const auto masses = as_vector(ref["body_mass"]);
  double total = 0;
  for (int b = 0; b < m->nbody; ++b) {
    EXPECT_NEAR(m->body_mass[b], masses[b], 1e-6 * std::abs(masses[b])) << "body " << b;
    total += m->body_mass[b];
  }
  EXPECT_NEAR(total, ref["total_mass"].as<double>(), 1e-6 * ref["total_mass"].as<double>());
  const auto gears = as_vector(ref["gear"]);
  for (int u = 0; u < m->nu; ++u) EXPECT_DOUBLE_EQ(m->actuator_gear[6 * u], gears[u]);
  const auto qpos0 = as_vector(ref["qpos0"]);
  for (int i = 0; i < m->nq; ++i) EXPECT_DOUBLE_EQ(m->qpos0[i], qpos0[i]) << "qpos0[" << i << "]";
}

// The rule: from qpos0 and zero qvel (after one mj_forward), ctrl[u] = 0.5 sin(0.1 t + u) held
// for frame_skip physics steps, t = 0..steps-1; the v4 reward of every step is summed.
TEST_P(ModelReference, OpenLoopRolloutMatches) {
  const YAML::Node ref = entry();
  auto task = tasks::make_task({ref["task"].as<std::string>(), ""});
  const mjModel* m = task->model();
  const int steps = ref["rollout"]["steps"].as<int>();
  const double tolerance = steps <= 10 ? 1e-4 : 1e-2;
  task->set_state(std::vector<double>(m->qpos0, m->qpos0 + m->nq), std::vector<double>(m->nv, 0.0));
  std::vector<double> action(m->nu);
  double reward_sum = 0;
  std::vector<double> observation;
  for (int t = 0; t < steps; ++t) {
    for (int u = 0; u < m->nu; ++u) action[u] = 0.5 * std::sin(0.1 * t + u);
    const auto& result = task->step(action);
    reward_sum += result.reward;
    observation = result.observation;
  }
  EXPECT_NEAR(reward_sum, ref["rollout"]["reward_sum_v4"].as<double>(), tolerance);
  const auto qpos = as_vector(ref["rollout"]["qpos"]);
  const auto qvel = as_vector(ref["rollout"]["qvel"]);
  for (int i = 0; i < m->nq; ++i) EXPECT_NEAR(task->data()->qpos[i], qpos[i], tolerance) << "qpos[" << i << "]";
  for (int i = 0; i < m->nv; ++i) EXPECT_NEAR(task->data()->qvel[i], qvel[i], tolerance) << "qvel[" << i << "]";
  // Where the reference gives the whole observation (Humanoid's holds more than qpos and qvel:
  // cinert, cvel, actuator and contact forces), each entry to the tolerance times its size.
  if (ref["rollout"]["observation"]) {
    const auto expected = as_vector(ref["rollout"]["observation"]);
    ASSERT_EQ(observation.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
      EXPECT_NEAR(observation[i], expected[i], tolerance * std::max(1.0, std::abs(expected[i])))
          << task->spec().observation_layout[i].name;
  }
}

// Every entry of the reference file, however many it has.
INSTANTIATE_TEST_SUITE_P(AllReferenceEntries, ModelReference,
                         ::testing::Range(0, static_cast<int>(reference()["tasks"].size())),
                         [](const ::testing::TestParamInfo<int>& info) {
                           const YAML::Node e = reference()["tasks"][info.param];
                           return e["task"].as<std::string>() + "_" +
                                  std::to_string(e["rollout"]["steps"].as<int>()) + "_steps";
                         });

TEST(ModelReferenceFile, CoversEveryTask) {
  std::set<std::string> covered;
  for (const auto& e : reference()["tasks"]) covered.insert(e["task"].as<std::string>());
  for (const auto& name : tasks::task_names()) EXPECT_TRUE(covered.count(name)) << name;
  EXPECT_EQ(covered.size(), tasks::task_names().size());  // and no entry of an unregistered task
}

std::string write_temp(const std::string& text, const std::string& name) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(UserModel, OwnMjcfOfTheSameRobotIsUsed) {
  // A user's hopper with a heavier torso: it loads, and the physics follows the file.
  std::string text = read_file(tasks::default_model_path("hopper"));
  text = std::regex_replace(text, std::regex("name=\"torso_geom\""), "name=\"torso_geom\" density=\"2000\"");
  const std::string path = write_temp(text, "heavy_hopper.xml");
  auto task = tasks::make_task({"hopper", path});
  EXPECT_NEAR(task->model()->body_mass[1], 2 * 3.66519143, 1e-6);
  EXPECT_EQ(task->spec().observation_size(), 11u);
}

TEST(UserModel, AnotherRobotIsRejectedNamingTheField) {
  try {
    tasks::make_task({"hopper", tasks::default_model_path("walker2d")});
    FAIL() << "a walker2d model was accepted as a hopper";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("model_path"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is not a hopper"), std::string::npos) << e.what();
  }
  EXPECT_THROW(tasks::make_task({"ant", tasks::default_model_path("half_cheetah")}), std::invalid_argument);
  EXPECT_THROW(tasks::make_task({"half_cheetah", tasks::default_model_path("walker2d")}), std::invalid_argument);
}

TEST(UserModel, MissingOrBrokenFileIsRejected) {
  try {
    tasks::make_task({"hopper", "/nonexistent/hopper.xml"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("model_path: cannot load"), std::string::npos) << e.what();
  }
  const std::string broken = write_temp("<mujoco><worldbody><body>", "broken.xml");
  EXPECT_THROW(tasks::make_task({"hopper", broken}), std::invalid_argument);
}

TEST(UserModel, ActuatorWithoutCtrlrangeIsRejected) {
  std::string text = read_file(tasks::default_model_path("inverted_pendulum"));
  text = std::regex_replace(text, std::regex("ctrllimited=\"true\" ctrlrange=\"-3 3\""), "ctrllimited=\"false\"");
  const std::string path = write_temp(text, "unlimited_pendulum.xml");
  try {
    tasks::make_task({"inverted_pendulum", path});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ctrlrange"), std::string::npos) << e.what();
  }
}

}  // namespace
