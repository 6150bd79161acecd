<!-- The simulator alone: roslaunch pomdp_rl sim.launch task:=walker2d
     Publishes sim/observation, sim/joint_states, sim/odometry (Ant), /tf, sim/markers and /clock; answers sim/reset
     and sim/describe; steps on agent/action. With manager:="" it runs as its own process. -->
<launch>
  <arg name="task" default="hopper"/>
  <arg name="model_path" default="" doc="your own MJCF of the same robot"/>
  <arg name="seed" default="0"/>
  <arg name="reward" default="original"/>
  <arg name="lockstep" default="true"/>
  <arg name="action_timeout" default="60" doc="seconds to wait for an answer in lockstep (0: forever)"/>
  <arg name="spin_us" default="100" doc="microseconds it polls for the next action before it sleeps"/>
  <arg name="manager" default="" doc="a nodelet manager to load into; empty: its own process"/>

  <arg name="sim_args" value="load pomdp_rl/Sim $(arg manager)" if="$(eval manager != '')"/>
  <arg name="sim_args" value="standalone pomdp_rl/Sim" if="$(eval manager == '')"/>
  <node pkg="nodelet" type="nodelet" name="sim" args="$(arg sim_args)" required="true" clear_params="true" output="screen">
    <param name="task" value="$(arg task)"/>
    <param name="model_path" value="$(arg model_path)"/>
    <param name="seed" value="$(arg seed)" type="int"/>
    <param name="reward" value="$(arg reward)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="action_timeout" value="$(arg action_timeout)" type="double"/>
    <param name="spin_us" value="$(arg spin_us)" type="int"/>
  </node>
</launch>
