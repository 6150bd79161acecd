<!-- Replays a run's bag into rviz: rosrun pomdp_rl replay runs/x/run.bag (which ends as the bag
     ends, with one /clock and /use_sim_time as it was), or roslaunch pomdp_rl replay.launch bag:=runs/x/run.bag
     The true (sim/observation) and degraded (agent/observation) observations play side by side, and
     the robot (sim/markers) with its ghost (agent/ghost_markers, from a run with ghost:=true; or
     recomputed here from the bag with ghost:=true task:=...). -->
<launch>
  <arg name="bag" doc="the bag to replay"/>
  <arg name="rate" default="1.0" doc="playback speed (1: the run's simulated time)"/>
  <arg name="rviz" default="true" doc="open rviz on the replay"/>
  <arg name="clock" default="true" doc="publish /clock from the bag's times; false for a bag that holds /clock (rosrun pomdp_rl replay chooses)"/>
  <arg name="ghost" default="false" doc="recompute the ghost (agent/ghost_markers) from the bag's agent/observation and sim/joint_states, for a bag recorded without it"/>
  <arg name="task" default="hopper" doc="the run's task: the robot_description of rviz's RobotModel (and the ghost's with ghost:=true)"/>
  <!-- A task file's path as the caller gave it: roslaunch starts its nodes in $ROS_HOME, so a relative
       path is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="task_spec" value="$(eval str(arg('task')) if str(arg('task')).startswith('/') or not str(arg('task')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('task'))[1:] if str(arg('task')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('task'))))"/>
  <!-- Paths as the caller gave them: roslaunch starts its nodes in $ROS_HOME, so a relative path
       is resolved (below, where it is used) against the folder roslaunch was started in ($PWD), ~
       against $HOME. -->

  <param name="robot_description" command="rosrun pomdp_rl urdf --task $(arg task_spec)"/>
  <!-- The bag is in simulation time; rviz and every node follow the /clock it replays. -->
  <param name="/use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="player" args="$(eval '--clock --rate ' + str(arg('rate')) + ' ' + (str(arg('bag')) if str(arg('bag')).startswith('/') or str(arg('bag')) in ('',) else (env('HOME') + str(arg('bag'))[1:] if str(arg('bag')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('bag')))))" required="true" output="screen" if="$(arg clock)"/>
  <node pkg="rosbag" type="play" name="player" args="$(eval '--rate ' + str(arg('rate')) + ' ' + (str(arg('bag')) if str(arg('bag')).startswith('/') or str(arg('bag')) in ('',) else (env('HOME') + str(arg('bag'))[1:] if str(arg('bag')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('bag')))))" required="true" output="screen" unless="$(arg clock)"/>
  <include file="$(find pomdp_rl)/launch/ghost.launch" if="$(arg ghost)">
    <arg name="task" value="$(arg task_spec)"/>
  </include>
  <include file="$(find pomdp_rl)/launch/rviz.launch" if="$(arg rviz)"/>
</launch>
