// The URDF of every registered task: chaining its joints' poses from the world at random joint
// values gives every body the pose MuJoCo's kinematics give it, to 1e-9 (what the simulator's /tf
// and robot_state_publisher then publish); check_urdf parses the XML of each (test/ros/urdf.test
// holds robot_state_publisher to the same poses on a real roscore); a ball joint is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "pomdp_rl/robot/urdf.h"
#include "pomdp_rl/tasks/mujoco_task.h"
#include "pomdp_rl/tasks/tasks.h"

namespace robot = pomdp_rl::robot;
namespace tasks = pomdp_rl::tasks;

namespace {

robot::Pose compose(const robot::Pose& a, const robot::Pose& b) {
  robot::Pose r;
  double moved[3];
  mju_rotVecQuat(moved, b.pos, a.quat);
  for (int i = 0; i < 3; ++i) r.pos[i] = a.pos[i] + moved[i];
  mju_mulQuat(r.quat, a.quat, b.quat);
  return r;
}

// The world pose of every link, chained from the world through the joints.
std::map<std::string, robot::Pose> link_poses(const robot::UrdfRobot& urdf, const double* qpos) {
  std::map<std::string, robot::Pose> world{{"world", robot::Pose()}};
  const std::vector<robot::Pose> poses = robot::joint_poses(urdf, qpos);
  for (std::size_t i = 0; i < urdf.joints.size(); ++i)
    world[urdf.joints[i].child] = compose(world.at(urdf.joints[i].parent), poses[i]);
  return world;
}

// The rotation angle between two unit quaternions.
double angle_between(const double a[4], const double b[4]) {
  double dot = std::abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
  return 2 * std::acos(std::min(1.0, dot));
}

class UrdfOfTask : public ::testing::TestWithParam<std::string> {};

TEST_P(UrdfOfTask, ChainsToMujocosBodyPoses) {
  const auto task = tasks::make_task({GetParam(), ""});
  const mjModel* m = task->model();
  const robot::UrdfRobot urdf = robot::urdf_of(m, GetParam());
  mjData* d = mj_makeData(m);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  double largest_pos = 0, largest_angle = 0;
  for (int trial = 0; trial < 20; ++trial) {
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + u(random);
    if (m->jnt_type[0] == mjJNT_FREE) mju_normalize4(d->qpos + 3);  // the root's quaternion (Ant, Humanoid)
    mj_kinematics(m, d);
    const auto world = link_poses(urdf, d->qpos);
    for (int b = 1; b < m->nbody; ++b) {
      const robot::Pose& p = world.at(mj_id2name(m, mjOBJ_BODY, b));
      for (int i = 0; i < 3; ++i) largest_pos = std::max(largest_pos, std::abs(p.pos[i] - d->xpos[3 * b + i]));
      largest_angle = std::max(largest_angle, angle_between(p.quat, d->xquat + 4 * b));
    }
  }
  EXPECT_LT(largest_pos, 1e-9) << GetParam();
  EXPECT_LT(largest_angle, 1e-7) << GetParam();
  std::printf("%s: %zu links, %zu joints; largest differences %.2g m, %.2g rad\n", GetParam().c_str(),
              urdf.links.size(), urdf.joints.size(), largest_pos, largest_angle);
  mj_deleteData(d);

  // The masses are the model's; check_urdf parses the XML.
  double mass = 0;
  for (const auto& link : urdf.links) mass += link.mass;
  EXPECT_NEAR(mass, mj_getTotalmass(m), 1e-9);
  const std::string path = ::testing::TempDir() + "/" + GetParam() + ".urdf";
  std::FILE* file = std::fopen(path.c_str(), "w");
  ASSERT_TRUE(file);
  const std::string xml = robot::urdf_xml(urdf);
  std::fwrite(xml.data(), 1, xml.size(), file);
  std::fclose(file);
  EXPECT_EQ(std::system(("check_urdf " + path + " > /dev/null").c_str()), 0) << path;
}

INSTANTIATE_TEST_SUITE_P(EveryTask, UrdfOfTask, ::testing::ValuesIn(tasks::task_names()));

TEST(Urdf, RefusesABallJointNamingIt) {
  const char* xml = R"(<mujoco><worldbody><body name="base"><joint name="shoulder" type="ball"/>
      <geom type="sphere" size="0.1"/></body></worldbody></mujoco>)";
  const std::string path = ::testing::TempDir() + "/ball.xml";
  std::FILE* file = std::fopen(path.c_str(), "w");
  ASSERT_TRUE(file);
  std::fputs(xml, file);
  std::fclose(file);
  char error[500] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  ASSERT_TRUE(m) << error;
  try {
    robot::urdf_of(m, "ball");
    ADD_FAILURE() << "a ball joint was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'shoulder' of body 'base' is a ball joint"), std::string::npos)
        << e.what();
  }
  mj_deleteModel(m);
}

}  // namespace
