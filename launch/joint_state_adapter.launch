<!-- A robot's (or another simulator's) joint states as a task's Observation, in place of sim_node:
       roslaunch pomdp_rl joint_state_adapter.launch task:=hopper joint_states:=/joint_states
     Ant also needs its root's nav_msgs/Odometry (odometry:=...). -->
<launch>
  <arg name="task" default="hopper" doc="a registered task (rosrun pomdp_rl train --describe lists them) or a task file (docs/tasks.md)"/>
  <!-- A task file's path as the caller gave it: roslaunch starts its nodes in $ROS_HOME, so a relative
       path is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="task_spec" value="$(eval str(arg('task')) if str(arg('task')).startswith('/') or not str(arg('task')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('task'))[1:] if str(arg('task')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('task'))))"/>
  <arg name="model_path" default="default" doc="your own MJCF of the same robot; default: the package's model"/>
  <arg name="joint_states" default="/joint_states" doc="the robot's sensor_msgs/JointState"/>
  <arg name="odometry" default="/odometry" doc="the root's pose and twist (Ant only)"/>
  <arg name="sync_tolerance" default="0.005" doc="seconds between the stamps of a joint state and its odometry"/>
  <arg name="output" default="sim/observation" doc="the task's observation (pomdp_rl/Observation)"/>
  <!-- Paths as the caller gave them: roslaunch starts its nodes in $ROS_HOME, so a relative path
       is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="model_file" value="$(eval str(arg('model_path')) if str(arg('model_path')).startswith('/') or str(arg('model_path')) in ('', 'default') else (env('HOME') + str(arg('model_path'))[1:] if str(arg('model_path')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('model_path'))))"/>


  <node pkg="pomdp_rl" type="joint_state_adapter" name="joint_state_adapter" clear_params="true" output="screen">
    <param name="task" value="$(arg task_spec)"/>
    <param name="model_path" value="$(eval '' if model_file == 'default' else model_file)"/>
    <param name="joint_states_topic" value="$(arg joint_states)"/>
    <param name="odometry_topic" value="$(arg odometry)"/>
    <param name="sync_tolerance" value="$(arg sync_tolerance)" type="double"/>
    <param name="output_topic" value="$(arg output)"/>
  </node>
</launch>
