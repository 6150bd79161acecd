<!--
  InvertedPendulum: a cart on a rail with a hinged pole to keep upright. Written for pomdp_rl;
  physically the same system as the Gymnasium v4 InvertedPendulum (no contacts, RK4 at 0.02 s,
  force range [-3, 3] x gear 100). Generalised coordinates: qpos = [slider, hinge], nv = 2, nu = 1.
-->
<mujoco model="inverted_pendulum">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.02" gravity="0 0 -9.81" integrator="RK4"/>

  <default>
    <joint limited="true" armature="0" damping="1"/>
    <geom contype="0" friction="1 0.1 0.1" rgba="0.7 0.7 0 1"/>
    <motor ctrllimited="true" ctrlrange="-3 3"/>
  </default>

  <worldbody>
    <geom name="rail" type="capsule" pos="0 0 0" quat="0.707 0 0.707 0" size="0.02 1" rgba="0.3 0.3 0.7 1"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" range="-1 1"/>
      <geom name="cart" type="capsule" quat="0.707 0 0.707 0" size="0.1 0.1"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" range="-90 90"/>
        <!-- The pole leans by 1 mm at its tip, as in the benchmark, so that it falls unless balanced. -->
        <geom name="cpole" type="capsule" fromto="0 0 0 0.001 0 0.6" size="0.049" rgba="0 0.7 0.7 1"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="slide" joint="slider" gear="100"/>
  </actuator>
</mujoco>
