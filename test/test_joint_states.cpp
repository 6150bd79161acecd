// Joint states in the core: each stage acts on the joint arrays exactly as the core stage acts on
// their entry vector (same stream, same numbers), by kind; and a task's observation rebuilt from
// its joints' states and its root's odometry equals the task's own, for every task.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "pomdp_rl/degradation/chain.h"
#include "pomdp_rl/degradation/joint_states.h"
#include "pomdp_rl/robot/joint_state_observer.h"
#include "pomdp_rl/tasks/tasks.h"
#include "error_of.h"

namespace base = pomdp_rl::base;
namespace tasks = pomdp_rl::tasks;
namespace degradation = pomdp_rl::degradation;
namespace robot = pomdp_rl::robot;

namespace {

degradation::JointArrays three_joints(double t) {
  degradation::JointArrays j;
  j.name = {"hip", "knee", "ankle"};
  for (int i = 0; i < 3; ++i) {
    j.position.push_back(1.0 + i + std::sin(t + i));
    j.velocity.push_back(10.0 + i + std::cos(t + i));
    j.effort.push_back(20.0 + i);
  }
  return j;
}

std::unique_ptr<degradation::DegradationStage> stage(const std::string& spec, std::uint64_t seed = 5) {
  auto s = degradation::make_stage(degradation::parse_variant(spec).at(0));
  s->seed(seed);
  return s;
}

TEST(JointStateStage, RemoveVelocityEmptiesVelocityAndKeepsTheRest) {
  degradation::JointStateStage rv(stage("rv"), {});
  const degradation::JointArrays in = three_joints(0.3);
  degradation::JointArrays out;
  rv.apply(in, out);
  EXPECT_EQ(out.name, in.name);
  EXPECT_EQ(out.position, in.position);
  EXPECT_TRUE(out.velocity.empty());
  EXPECT_EQ(out.effort, in.effort);
}

// The same numbers as the core stage on the entry vector position, velocity, effort: the
// JointState path is the core stage, not a copy of it.
TEST(JointStateStage, IsTheCoreStageOnTheEntryVector) {
  for (const std::string spec : {"rn:sigma=0.3", "flk:p=0.5", "rsm:p=0.4", "dly:k=2"}) {
    degradation::JointStateStage on_joints(stage(spec), {});
    auto reference = stage(spec);
    base::ObservationLayout layout;
    for (const char* kind : {".pos", ".vel", ".effort"})
      for (const char* joint : {"hip", "knee", "ankle"})
        layout.push_back({std::string(joint) + kind, base::EntryKind::kPosition});
    reference->configure(layout);
    reference->begin_episode();
    for (int t = 0; t < 50; ++t) {
      const degradation::JointArrays in = three_joints(0.1 * t);
      degradation::JointArrays out;
      on_joints.apply(in, out);
      std::vector<double> entries = in.position, expected;
      entries.insert(entries.end(), in.velocity.begin(), in.velocity.end());
      entries.insert(entries.end(), in.effort.begin(), in.effort.end());
      reference->apply(entries, expected);
      std::vector<double> got = out.position;
      got.insert(got.end(), out.velocity.begin(), out.velocity.end());
      got.insert(got.end(), out.effort.begin(), out.effort.end());
      ASSERT_EQ(got, expected) << spec << " at message " << t;
    }
  }
}

TEST(JointStateStage, ActsOnTheSelectedArraysOnly) {
  degradation::JointStateStage noise(stage("rn:sigma=1"), degradation::parse_joint_arrays("velocity"));
  const degradation::JointArrays in = three_joints(0.0);
  degradation::JointArrays out;
  noise.apply(in, out);
  EXPECT_EQ(out.position, in.position);
  EXPECT_EQ(out.effort, in.effort);
  EXPECT_NE(out.velocity, in.velocity);
  EXPECT_EQ(out.velocity.size(), 3u);
  // Absent arrays are neither made up nor required.
  degradation::JointStateStage flicker(stage("flk:p=1"), {});
  degradation::JointArrays positions_only;
  positions_only.name = in.name;
  positions_only.position = in.position;
  flicker.apply(positions_only, out);
  EXPECT_EQ(out.position, std::vector<double>(3, 0.0));
  EXPECT_TRUE(out.velocity.empty());
  EXPECT_TRUE(out.effort.empty());
}

TEST(JointStateStage, RefusesArraysThatDisagreeWithTheNames) {
  degradation::JointStateStage noise(stage("rn"), {});
  degradation::JointArrays in = three_joints(0.0);
  in.velocity.pop_back();
  degradation::JointArrays out;
  EXPECT_EQ(error_of([&] { noise.apply(in, out); }), "joint state: velocity has 2 values but name has 3 joints");
  EXPECT_TRUE(noise.input_layout().empty());  // nothing configured by a bad message
  noise.apply(three_joints(0.0), out);
  degradation::JointArrays renamed = three_joints(0.0);
  renamed.name[1] = "elbow";
  EXPECT_NE(error_of([&] { noise.apply(renamed, out); }).find("the names changed from [hip, knee, ankle] to [hip, elbow, ankle]"),
            std::string::npos);
  degradation::JointArrays no_effort = three_joints(0.0);
  no_effort.effort.clear();
  EXPECT_NE(error_of([&] { noise.apply(no_effort, out); }).find("effort is empty"), std::string::npos);
  EXPECT_EQ(error_of([] { degradation::parse_joint_arrays("position,torque"); }),
            "arrays: unknown array 'torque' (allowed: position, velocity, effort, comma-separated)");
}

// The joint states the simulator publishes (every hinge and slide joint) and Ant's odometry
// (the free joint, twist in the body frame), from a task's state.
degradation::JointArrays joints_of(const tasks::MujocoTask& task, robot::RootState& root) {
  const mjModel* m = task.model();
  const mjData* d = task.data();
  degradation::JointArrays j;
  for (int k = 0; k < m->njnt; ++k) {
    if (m->jnt_type[k] == mjJNT_FREE) {
      const double* q = d->qpos + m->jnt_qposadr[k];
      const double* v = d->qvel + m->jnt_dofadr[k];
      std::copy(q, q + 3, root.position);
      std::copy(q + 3, q + 7, root.orientation);
      double inverse[4];
      mju_negQuat(inverse, q + 3);
      mju_rotVecQuat(root.linear_velocity, v, inverse);
      std::copy(v + 3, v + 6, root.angular_velocity);
      continue;
    }
    j.name.push_back(mj_id2name(m, mjOBJ_JOINT, k));
    j.position.push_back(d->qpos[m->jnt_qposadr[k]]);
    j.velocity.push_back(d->qvel[m->jnt_dofadr[k]]);
  }
  return j;
}

// The mjData blocks an observation appends after qvel (Humanoid's), for the state (qpos, qvel) at
// zero control, computed with MuJoCo alone: what joint states, which carry no control, determine.
std::vector<double> data_blocks_at_rest(const tasks::MujocoTask& task) {
  const mjModel* m = task.model();
  mjData* d = mj_makeData(m);
  std::copy(task.data()->qpos, task.data()->qpos + m->nq, d->qpos);
  std::copy(task.data()->qvel, task.data()->qvel + m->nv, d->qvel);
  mj_forward(m, d);
  mj_rnePostConstraint(m, d);
  std::vector<double> blocks(d->cinert, d->cinert + 10 * m->nbody);
  blocks.insert(blocks.end(), d->cvel, d->cvel + 6 * m->nbody);
  blocks.insert(blocks.end(), d->qfrc_actuator, d->qfrc_actuator + m->nv);
  blocks.insert(blocks.end(), d->cfrc_ext, d->cfrc_ext + 6 * m->nbody);
  mj_deleteData(d);
  return blocks;
}

TEST(JointStateObserver, ReproducesEveryTasksObservation) {
  for (const std::string& name : tasks::task_names()) {
    auto task = tasks::make_task({name, ""});
    robot::JointStateObserver observer({name, ""});
    EXPECT_EQ(observer.needs_root(), task->model()->jnt_type[0] == mjJNT_FREE) << name;
    // The qpos and qvel entries come first; a task may append mjData blocks after them.
    std::size_t joint_part = task->model()->nv;
    for (const auto& entry : task->spec().observation_layout)
      joint_part += entry.kind == base::EntryKind::kPosition;
    base::RandomStream rng(11), reset(12);
    task->reset(reset);
    double largest = 0, largest_in_blocks = 0;
    for (int t = 0; t < 200; ++t) {
      std::vector<double> action(task->spec().action_size());
      for (auto& a : action) a = rng.uniform(-1, 1);
      const tasks::StepResult& r = task->step(action);
      if (r.terminated || r.truncated) task->reset(reset);
      robot::RootState root;
      degradation::JointArrays joints = joints_of(*task, root);
      // Any order of the names will do.
      std::reverse(joints.name.begin(), joints.name.end());
      std::reverse(joints.position.begin(), joints.position.end());
      std::reverse(joints.velocity.begin(), joints.velocity.end());
      const std::vector<double> expected = task->observation();
      const std::vector<double>& got = observer.observe(joints, &root);
      ASSERT_EQ(got.size(), expected.size()) << name;
      for (std::size_t i = 0; i < joint_part; ++i) largest = std::max(largest, std::abs(got[i] - expected[i]));
      if (joint_part == got.size()) continue;
      const std::vector<double> blocks = data_blocks_at_rest(*task);
      ASSERT_EQ(joint_part + blocks.size(), got.size()) << name;
      for (std::size_t i = 0; i < blocks.size(); ++i)
        largest_in_blocks = std::max(largest_in_blocks, std::abs(got[joint_part + i] - blocks[i]) / std::max(1.0, std::abs(blocks[i])));
    }
    // Exact but for a free root's linear velocity, rotated into the body frame and back; the
    // blocks to rounding (the root's velocity, rotated, enters them).
    EXPECT_LE(largest, 1e-12) << name;
    EXPECT_LE(largest_in_blocks, 1e-9) << name;
  }
}

TEST(JointStateObserver, NamesTheMissingAndUnexpectedJoints) {
  robot::JointStateObserver hopper({"hopper", ""});
  degradation::JointArrays j;
  j.name = {"rootx", "rootz", "rooty", "thigh_joint", "leg_joint", "wrist"};
  j.position.assign(6, 0.0);
  j.velocity.assign(6, 0.0);
  const std::string error = error_of([&] { hopper.observe(j, nullptr); });
  EXPECT_NE(error.find("missing foot_joint; unexpected wrist"), std::string::npos) << error;
  j.name.back() = "foot_joint";
  j.velocity.clear();
  EXPECT_NE(error_of([&] { hopper.observe(j, nullptr); }).find("velocity is empty"), std::string::npos);
  robot::JointStateObserver ant({"ant", ""});
  degradation::JointArrays ant_joints;
  ant_joints.name = ant.joint_names();
  ant_joints.position.assign(8, 0.0);
  ant_joints.velocity.assign(8, 0.0);
  EXPECT_NE(error_of([&] { ant.observe(ant_joints, nullptr); }).find("needs the pose and twist of its free joint"),
            std::string::npos);
}

}  // namespace
