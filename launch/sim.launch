<!-- The simulator alone: roslaunch pomdp_rl sim.launch task:=walker2d
     Publishes sim/observation, sim/joint_states, sim/odometry (Ant), /tf, sim/markers and /clock; answers sim/reset
     and sim/describe; steps on agent/action. With manager:=none it runs as its own process. -->
<launch>
  <arg name="task" default="hopper" doc="a registered task (rosrun pomdp_rl train --describe lists them) or a task file (docs/tasks.md)"/>
  <!-- A task file's path as the caller gave it: roslaunch starts its nodes in $ROS_HOME, so a relative
       path is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="task_spec" value="$(eval str(arg('task')) if str(arg('task')).startswith('/') or not str(arg('task')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('task'))[1:] if str(arg('task')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('task'))))"/>
  <arg name="model_path" default="default" doc="your own MJCF of the same robot; default: the package's model"/>
  <arg name="seed" default="0" doc="the seed of the resets' random stream"/>
  <arg name="reward" default="original" doc="the reward published with each step: original, avg:N or sum:N"/>
  <arg name="lockstep" default="true" doc="true: one step per action; false: real time with the latest action held"/>
  <arg name="action_timeout" default="60" doc="seconds to wait for an answer in lockstep (0: forever)"/>
  <arg name="spin_us" default="100" doc="microseconds it polls for the next action before it sleeps"/>
  <arg name="command_topic" default="command" doc="std_msgs/Float64MultiArray effort commands (one per actuator), besides agent/action"/>
  <arg name="episodes" default="0" doc="0: sim/reset starts episodes; N: the simulator runs N episodes itself, logs their returns, then ends"/>
  <arg name="evaluation" default="false" doc="with episodes:=N, run them on the evaluation instance (the episodes play gives)"/>
  <arg name="agent_node" default="anyone" doc="the run's agent node (or its nodelet manager): the only caller of sim/reset and publisher of agent/action; anyone: every node, the first publisher"/>
  <arg name="manager" default="none" doc="a nodelet manager to load into; none: its own process"/>
  <arg name="use_sim_time" default="true" doc="set /use_sim_time: the nodes beside the simulator (robot_state_publisher, tf tools, rviz) take /clock, the simulation's time, as now; false: leave /use_sim_time as it is"/>
  <arg name="publish_tf" default="true" doc="publish /tf and /tf_static (the URDF's tree); false for a robot_state_publisher of your own on sim/joint_states"/>
  <!-- Paths as the caller gave them: roslaunch starts its nodes in $ROS_HOME, so a relative path
       is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="model_file" value="$(eval str(arg('model_path')) if str(arg('model_path')).startswith('/') or str(arg('model_path')) in ('', 'default') else (env('HOME') + str(arg('model_path'))[1:] if str(arg('model_path')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('model_path'))))"/>


  <!-- The simulator stamps everything with simulation time and publishes it on /clock -->
  <param name="/use_sim_time" value="true" if="$(arg use_sim_time)"/>

  <!-- The robot's URDF, made from the same model (rviz's RobotModel, robot_state_publisher) -->
  <param name="robot_description"
         command="$(eval 'rosrun pomdp_rl urdf --task ' + task_spec + ('' if model_file == 'default' else ' --model ' + model_file))"/>
  <arg name="sim_args" value="load pomdp_rl/Sim $(arg manager)" if="$(eval manager not in ('', 'none'))"/>
  <arg name="sim_args" value="standalone pomdp_rl/Sim" if="$(eval manager in ('', 'none'))"/>
  <node pkg="nodelet" type="nodelet" name="sim" args="$(arg sim_args)" required="true" clear_params="true" output="screen">
    <param name="task" value="$(arg task_spec)"/>
    <param name="model_path" value="$(eval '' if model_file == 'default' else model_file)"/>
    <param name="seed" value="$(arg seed)" type="int"/>
    <param name="reward" value="$(arg reward)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="action_timeout" value="$(arg action_timeout)" type="double"/>
    <param name="spin_us" value="$(arg spin_us)" type="int"/>
    <param name="command_topic" value="$(arg command_topic)"/>
    <param name="episodes" value="$(arg episodes)" type="int"/>
    <param name="evaluation" value="$(arg evaluation)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="agent_node" value="$(arg agent_node)" unless="$(eval agent_node == 'anyone')"/>
  </node>
</launch>
