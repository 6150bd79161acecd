<?xml version="1.0"?>
<!-- A planar crawler given as URDF, as a ROS stack describes its robot: a body with a front and a
     back leg, a hip and a knee each. What URDF cannot say (the root joint, the floor, the motors)
     is in urdf_crawler.yaml. -->
<robot name="urdf_crawler">
  <link name="body">
    <inertial><origin xyz="0 0 0"/><mass value="4"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.13" iyz="0" izz="0.13"/></inertial>
    <collision><geometry><box size="0.6 0.12 0.08"/></geometry></collision>
  </link>
  <link name="back_thigh">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.6"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0003"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <link name="back_shin">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.4"/><inertia ixx="0.0014" ixy="0" ixz="0" iyy="0.0014" iyz="0" izz="0.0002"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.025" length="0.2"/></geometry></collision>
  </link>
  <link name="front_thigh">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.6"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0003"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <link name="front_shin">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.4"/><inertia ixx="0.0014" ixy="0" ixz="0" iyy="0.0014" iyz="0" izz="0.0002"/></inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.025" length="0.2"/></geometry></collision>
  </link>
  <joint name="back_hip" type="revolute">
    <parent link="body"/><child link="back_thigh"/><origin xyz="-0.3 0 -0.04"/><axis xyz="0 1 0"/>
    <limit lower="-0.9" upper="0.9" effort="30" velocity="10"/>
  </joint>
  <joint name="back_knee" type="revolute">
    <parent link="back_thigh"/><child link="back_shin"/><origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="0.3" effort="20" velocity="10"/>
  </joint>
  <joint name="front_hip" type="revolute">
    <parent link="body"/><child link="front_thigh"/><origin xyz="0.3 0 -0.04"/><axis xyz="0 1 0"/>
    <limit lower="-0.9" upper="0.9" effort="30" velocity="10"/>
  </joint>
  <joint name="front_knee" type="revolute">
    <parent link="front_thigh"/><child link="front_shin"/><origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <limit lower="-0.3" upper="1.2" effort="20" velocity="10"/>
  </joint>
</robot>
