<?xml version="1.0"?>
<package format="2">
  <name>pomdp_rl</name>
  <version>0.1.0</version>
  <description>
    Deep reinforcement learning on MuJoCo robots whose sensors do not tell the whole truth:
    the Gymnasium v4 locomotion tasks, partial-observability transforms (velocity removal,
    flicker, noise, sensor dropout, delay) and the algorithms of "Multi-Step First".
  </description>
  <maintainer email="maintainers@pomdp-rl.org">pomdp_rl maintainers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>libmujoco-dev</build_depend>
  <build_depend>libqhull-dev</build_depend>
  <build_depend>yaml-cpp</build_depend>
  <depend>tinyxml2</depend>
  <build_depend>libcli11-dev</build_depend>
  <build_depend>eigen</build_depend>
  <depend>libtorch-dev</depend>
  <depend>zlib</depend>
  <exec_depend>libmujoco-dev</exec_depend>
  <exec_depend>yaml-cpp</exec_depend>

  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>dynamic_reconfigure</depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>rviz</exec_depend>
  <!-- the wrappers (experiment, replay) and the launch files -->
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>rostopic</exec_depend>
  <!-- the sweep, report, diagnose and coverage tools -->
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-sklearn</exec_depend>
  <exec_depend>python3-statsmodels</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>robot_state_publisher</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
