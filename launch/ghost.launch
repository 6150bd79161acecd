<!-- The ghost: the robot posed from the degraded observation's positions (pomdp_rl/Ghost):
       roslaunch pomdp_rl ghost.launch task:=hopper
     agent/observation + sim/joint_states (+ sim/odometry for Ant) -> agent/ghost_markers, drawn
     translucent over the robot of sim/markers. With manager:=none it runs as its own process. -->
<launch>
  <arg name="task" default="hopper" doc="a registered task (rosrun pomdp_rl train --describe lists them) or a task file (docs/tasks.md)"/>
  <!-- A task file's path as the caller gave it: roslaunch starts its nodes in $ROS_HOME, so a relative
       path is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="task_spec" value="$(eval str(arg('task')) if str(arg('task')).startswith('/') or not str(arg('task')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('task'))[1:] if str(arg('task')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('task'))))"/>
  <arg name="model_path" default="default" doc="your own MJCF of the same robot; default: the package's model"/>
  <arg name="observation" default="agent/observation" doc="the degraded observation"/>
  <arg name="joint_states" default="sim/joint_states" doc="the true state"/>
  <arg name="odometry" default="sim/odometry" doc="the true root (Ant only)"/>
  <arg name="markers" default="agent/ghost_markers" doc="the ghost's visualization_msgs/MarkerArray"/>
  <arg name="marker_rate" default="30" doc="Hz of simulated time, as sim_node's markers (0: every observation)"/>
  <arg name="color" default="0.2 0.6 1.0" doc="the ghost's RGB, each in [0, 1]"/>
  <arg name="alpha" default="0.4" doc="the ghost's opacity in [0, 1]"/>
  <arg name="offset_y" default="0" doc="metres along y: 0 draws the ghost over the robot"/>
  <arg name="manager" default="none" doc="a nodelet manager to load into; none: its own process"/>
  <!-- Paths as the caller gave them: roslaunch starts its nodes in $ROS_HOME, so a relative path
       is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="model_file" value="$(eval str(arg('model_path')) if str(arg('model_path')).startswith('/') or str(arg('model_path')) in ('', 'default') else (env('HOME') + str(arg('model_path'))[1:] if str(arg('model_path')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('model_path'))))"/>


  <arg name="ghost_args" value="load pomdp_rl/Ghost $(arg manager)" if="$(eval manager not in ('', 'none'))"/>
  <arg name="ghost_args" value="standalone pomdp_rl/Ghost" if="$(eval manager in ('', 'none'))"/>
  <node pkg="nodelet" type="nodelet" name="ghost" args="$(arg ghost_args)" clear_params="true" output="screen">
    <param name="task" value="$(arg task_spec)"/>
    <param name="model_path" value="$(eval '' if model_file == 'default' else model_file)"/>
    <param name="observation_topic" value="$(arg observation)"/>
    <param name="joint_states_topic" value="$(arg joint_states)"/>
    <param name="odometry_topic" value="$(arg odometry)"/>
    <param name="markers_topic" value="$(arg markers)"/>
    <param name="marker_rate" value="$(arg marker_rate)" type="double"/>
    <param name="color" value="$(arg color)"/>
    <param name="alpha" value="$(arg alpha)" type="double"/>
    <param name="offset_y" value="$(arg offset_y)" type="double"/>
  </node>
</launch>
