// The ghost: forward kinematics of a task's model on the position entries of an observation, the
// root's unobserved coordinates from the true state. Posed from the true observation it is the
// robot, geom for geom; posed from a flickered (all-zero) observation every observed coordinate
// is 0; a position entry of another task is refused naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/robot/ghost.h"
#include "pomdp_rl/tasks/tasks.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace degradation = pomdp_rl::degradation;
namespace robot = pomdp_rl::robot;

namespace {

// A task after a reset and some random steps, so that every joint is away from 0.
std::unique_ptr<tasks::MujocoTask> moved(const std::string& name, int steps = 20) {
  auto task = tasks::make_task({name, ""});
  base::RandomStream rng(7);
  task->reset(rng);
  std::vector<double> action(task->spec().action_size());
  for (int s = 0; s < steps; ++s) {
    for (double& a : action) a = rng.uniform(-1, 1);
    if (task->step(action).terminated) break;
  }
  return task;
}

// The observation after the variant's stages, and its layout.
std::pair<std::vector<double>, base::ObservationLayout> degraded(const tasks::MujocoTask& task, const std::string& variant,
                                                                 const std::vector<double>& observation) {
  degradation::DegradationChain chain(degradation::parse_variant(variant), task.spec().observation_layout, 3, "train");
  chain.begin_episode();
  const std::vector<double> out = chain.apply(observation);
  return {out, chain.output_layout()};
}

}  // namespace

TEST(ObservationGhost, FromTheTrueObservationIsTheRobot) {
  for (const std::string& name : tasks::task_names()) {
    auto task = moved(name);
    robot::ObservationGhost ghost({name, ""});
    std::vector<double> observation = task->observation();
    for (const std::string variant : {"mdp", "rv"}) {
      const auto [values, layout] = degraded(*task, variant, observation);
      const mjData& d = ghost.pose(layout, values, task->data()->qpos);
      const mjModel* m = ghost.model();
      for (int i = 0; i < m->nq; ++i) EXPECT_EQ(d.qpos[i], task->data()->qpos[i]) << name << " " << variant << " qpos " << i;
      // The robot's poses at its current qpos (after mj_step, mjData holds those of the start of
      // the last physics step).
      tasks::DataPtr truth(mj_makeData(task->model()));
      mju_copy(truth->qpos, task->data()->qpos, m->nq);
      mj_kinematics(task->model(), truth.get());
      for (int i = 0; i < 3 * m->ngeom; ++i) EXPECT_EQ(d.geom_xpos[i], truth->geom_xpos[i]) << name;
      for (int i = 0; i < 9 * m->ngeom; ++i) EXPECT_EQ(d.geom_xmat[i], truth->geom_xmat[i]) << name;
    }
  }
}

TEST(ObservationGhost, TheUnobservedRootCoordinatesComeFromTheTrueState) {
  robot::ObservationGhost hopper({"hopper", ""});
  EXPECT_EQ(hopper.unobserved(), std::vector<int>({0}));
  robot::ObservationGhost ant({"ant", ""});
  EXPECT_EQ(ant.unobserved(), std::vector<int>({0, 1}));
  robot::ObservationGhost pendulum({"inverted_pendulum", ""});
  EXPECT_TRUE(pendulum.unobserved().empty());
}

TEST(ObservationGhost, AFlickeredObservationPosesEveryObservedCoordinateAtZero) {
  for (const std::string& name : tasks::task_names()) {
    auto task = moved(name);
    robot::ObservationGhost ghost({name, ""});
    const auto [values, layout] = degraded(*task, "flk:p=1", task->observation());
    for (double v : values) ASSERT_EQ(v, 0.0);
    const mjData& d = ghost.pose(layout, values, task->data()->qpos);
    for (int i = 0; i < ghost.model()->nq; ++i) {
      const bool unobserved = std::find(ghost.unobserved().begin(), ghost.unobserved().end(), i) != ghost.unobserved().end();
      EXPECT_EQ(ghost.qpos()[i], unobserved ? task->data()->qpos[i] : 0.0) << name << " qpos " << i;
    }
    if (ghost.model()->jnt_type[0] == mjJNT_FREE) {  // a zero root quaternion, normalised by MuJoCo: the identity
      for (int i = 3; i < 7; ++i) EXPECT_EQ(d.qpos[i], i == 3 ? 1.0 : 0.0) << name;
    }
    for (int i = 0; i < 3 * ghost.model()->ngeom; ++i) EXPECT_TRUE(std::isfinite(d.geom_xpos[i])) << name;
  }
  // Hopper's rootz has ref 1.25: at qpos 0 the torso (whose geom is centred on the body) lies on
  // the floor at the true x, upright.
  auto hopper = moved("hopper");
  robot::ObservationGhost ghost({"hopper", ""});
  const auto [values, layout] = degraded(*hopper, "flk:p=1", hopper->observation());
  const mjData& d = ghost.pose(layout, values, hopper->data()->qpos);
  const int torso = mj_name2id(ghost.model(), mjOBJ_GEOM, "torso_geom");
  EXPECT_NEAR(d.geom_xpos[3 * torso], hopper->data()->qpos[0], 1e-12);
  EXPECT_NEAR(d.geom_xpos[3 * torso + 1], 0.0, 1e-12);
  EXPECT_NEAR(d.geom_xpos[3 * torso + 2], 0.0, 1e-12);
}

TEST(ObservationGhost, NoiseOnRootzAndRootyMovesTheTorsoByExactlyThat) {
  auto hopper = moved("hopper");
  robot::ObservationGhost ghost({"hopper", ""});
  const base::ObservationLayout& layout = hopper->spec().observation_layout;
  std::vector<double> observation = hopper->observation();
  ASSERT_EQ(layout[0].name, "rootz.pos");
  ASSERT_EQ(layout[1].name, "rooty.pos");
  const int torso = mj_name2id(ghost.model(), mjOBJ_GEOM, "torso_geom");
  const int body = mj_name2id(ghost.model(), mjOBJ_BODY, "torso");
  const mjData& exact = ghost.pose(layout, observation, hopper->data()->qpos);  // the robot (above)
  const std::vector<double> truth(exact.geom_xpos + 3 * torso, exact.geom_xpos + 3 * torso + 3);
  const std::vector<double> true_quat(exact.xquat + 4 * body, exact.xquat + 4 * body + 4);
  observation[0] += 0.1;
  observation[1] += 0.05;
  const mjData& d = ghost.pose(layout, observation, hopper->data()->qpos);
  EXPECT_NEAR(d.geom_xpos[3 * torso] - truth[0], 0.0, 1e-12);  // the torso turns about its centre
  EXPECT_NEAR(d.geom_xpos[3 * torso + 2] - truth[2], 0.1, 1e-12);
  // The pitch (about y) of the ghost's torso relative to the true one: q_ghost * conj(q_true).
  double inverse[4], relative[4];
  mju_negQuat(inverse, true_quat.data());
  mju_mulQuat(relative, d.xquat + 4 * body, inverse);
  EXPECT_NEAR(2 * std::atan2(relative[2], relative[0]), 0.05, 1e-12);
}

TEST(ObservationGhost, RefusesAnotherTasksLayoutAndUnequalLengths) {
  auto walker = moved("walker2d", 1);
  robot::ObservationGhost ghost({"hopper", ""});
  try {
    ghost.pose(walker->spec().observation_layout, walker->observation(), walker->data()->qpos);
    FAIL() << "a walker2d observation was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'thigh_left_joint.pos' is no coordinate of hopper"), std::string::npos) << e.what();
  }
  auto hopper = moved("hopper", 1);
  std::vector<double> short_observation(3, 0.0);
  EXPECT_THROW(ghost.pose(hopper->spec().observation_layout, short_observation, hopper->data()->qpos),
               std::invalid_argument);
}
