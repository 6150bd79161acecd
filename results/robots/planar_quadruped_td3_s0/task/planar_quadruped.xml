<!--
  A planar quadruped, written for pomdp_rl as an example of a robot of one's own: a torso with a
  pair of back legs and a pair of front legs (thigh and shin each; the legs of a pair share
  their hip, as Walker2d's do), in the x-z plane. 16 kg, spring-damper joints, Euler at 0.01 s.
  Generalised coordinates: qpos = [rootx, rootz, rooty, then hip and knee of back_left,
  back_right, front_left, front_right], nv = 11, nu = 8.
-->
<mujoco model="planar_quadruped">
  <compiler angle="radian" inertiafromgeom="true" settotalmass="16"/>
  <option timestep="0.01" gravity="0 0 -9.81"/>

  <default>
    <joint limited="true" armature="0.1" damping="3" stiffness="60" solimplimit="0 0.8 0.03" solreflimit="0.02 1"/>
    <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.1 0.1" solimp="0 0.8 0.01" solref="0.02 1"
          rgba="0.6 0.7 0.8 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1"/>
  </default>

  <worldbody>
    <light directional="true" pos="0 0 1.3" dir="0 0 -1" diffuse="1 1 1" specular="0.1 0.1 0.1"/>
    <geom name="floor" type="plane" size="40 40 40" conaffinity="1" rgba="0.8 0.9 0.8 1"/>

    <body name="torso" pos="0 0 0.52">
      <joint name="rootx" type="slide" axis="1 0 0" limited="false" armature="0" damping="0" stiffness="0"/>
      <joint name="rootz" type="slide" axis="0 0 1" limited="false" armature="0" damping="0" stiffness="0"/>
      <joint name="rooty" type="hinge" axis="0 1 0" limited="false" armature="0" damping="0" stiffness="0"/>
      <geom name="torso" type="capsule" fromto="-0.4 0 0 0.4 0 0" size="0.06"/>

      <body name="back_left_thigh" pos="-0.4 0 0">
        <joint name="back_left_hip" type="hinge" axis="0 1 0" range="-0.8 0.8"/>
        <geom name="back_left_thigh" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.04"/>
        <body name="back_left_shin" pos="0 0 -0.22">
          <joint name="back_left_knee" type="hinge" axis="0 1 0" range="-1.2 0.2"/>
          <geom name="back_left_shin" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.035"/>
        </body>
      </body>
      <body name="back_right_thigh" pos="-0.4 0 0">
        <joint name="back_right_hip" type="hinge" axis="0 1 0" range="-0.8 0.8"/>
        <geom name="back_right_thigh" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.04" rgba="0.5 0.6 0.7 1"/>
        <body name="back_right_shin" pos="0 0 -0.22">
          <joint name="back_right_knee" type="hinge" axis="0 1 0" range="-1.2 0.2"/>
          <geom name="back_right_shin" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.035" rgba="0.5 0.6 0.7 1"/>
        </body>
      </body>
      <body name="front_left_thigh" pos="0.4 0 0">
        <joint name="front_left_hip" type="hinge" axis="0 1 0" range="-0.8 0.8"/>
        <geom name="front_left_thigh" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.04"/>
        <body name="front_left_shin" pos="0 0 -0.22">
          <joint name="front_left_knee" type="hinge" axis="0 1 0" range="-0.2 1.2"/>
          <geom name="front_left_shin" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.035"/>
        </body>
      </body>
      <body name="front_right_thigh" pos="0.4 0 0">
        <joint name="front_right_hip" type="hinge" axis="0 1 0" range="-0.8 0.8"/>
        <geom name="front_right_thigh" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.04" rgba="0.5 0.6 0.7 1"/>
        <body name="front_right_shin" pos="0 0 -0.22">
          <joint name="front_right_knee" type="hinge" axis="0 1 0" range="-0.2 1.2"/>
          <geom name="front_right_shin" type="capsule" fromto="0 0 0 0 0 -0.22" size="0.035" rgba="0.5 0.6 0.7 1"/>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="back_left_hip" joint="back_left_hip" gear="60"/>
    <motor name="back_left_knee" joint="back_left_knee" gear="40"/>
    <motor name="back_right_hip" joint="back_right_hip" gear="60"/>
    <motor name="back_right_knee" joint="back_right_knee" gear="40"/>
    <motor name="front_left_hip" joint="front_left_hip" gear="60"/>
    <motor name="front_left_knee" joint="front_left_knee" gear="40"/>
    <motor name="front_right_hip" joint="front_right_hip" gear="60"/>
    <motor name="front_right_knee" joint="front_right_knee" gear="40"/>
  </actuator>
</mujoco>
