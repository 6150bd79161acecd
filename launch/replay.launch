<!-- Replays a run's bag into rviz: roslaunch pomdp_rl replay.launch bag:=runs/x/run.bag
     The true (sim/observation) and degraded (agent/observation) observations play side by side. -->
<launch>
  <arg name="bag" doc="the bag to replay"/>
  <arg name="rate" default="1.0"/>
  <arg name="rviz" default="true"/>
  <!-- The bag is in simulation time; rviz and every node follow the /clock it replays. -->
  <param name="/use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="player" args="--clock --rate $(arg rate) $(arg bag)" required="true" output="screen"/>
  <include file="$(find pomdp_rl)/launch/rviz.launch" if="$(arg rviz)"/>
</launch>
