<!-- A policy file (rosrun pomdp_rl export RUN_DIR) deployed on Eigen, without libtorch:
       roslaunch pomdp_rl policy.launch policy:=hopper.policy input:=joint_states rate:=125
     Publishes pomdp_rl/Action on action and std_msgs/Float64MultiArray on command; zero torque
     on bad input and while no input has come for timeout seconds. -->
<launch>
  <arg name="policy" doc="the policy file (rosrun pomdp_rl export RUN_DIR --out FILE); required"/>
  <arg name="input" default="observation" doc="observation (pomdp_rl/Observation) or joint_states"/>
  <arg name="input_topic" default="agent/observation" doc="with input:=observation"/>
  <arg name="joint_states" default="/joint_states" doc="with input:=joint_states"/>
  <arg name="odometry" default="/odometry" doc="with input:=joint_states, Ant only"/>
  <arg name="action_topic" default="agent/action" doc="the pomdp_rl/Action it publishes"/>
  <arg name="command_topic" default="command" doc="the std_msgs/Float64MultiArray effort command it publishes"/>
  <arg name="rate" default="0" doc="actions per second on the latest input; 0: one per input message"/>
  <arg name="timeout" default="0.5" doc="seconds without input before the fault action; 0: no watchdog"/>
  <arg name="max_age" default="task" doc="seconds by its stamp after which an input is stale (a fault); task: 3 control periods of the policy's task; 0: off"/>
  <arg name="fault_action" default="zero" doc="what a fault sends: zero (torque off), hold (the last command) or damp (-damp_gain x joint velocity; input:=joint_states)"/>
  <arg name="damp_gain" default="0.1" doc="with fault_action:=damp: the command per unit of joint velocity"/>
  <arg name="ramp_time" default="0.5" doc="seconds over which the command goes from the fault's to the policy's when good input comes back; 0: at once"/>
  <arg name="start_enabled" default="true" doc="false: the fault action until ~enable (std_srvs/SetBool) turns the policy on"/>
  <arg name="task" default="any" doc="the robot's task, when known: a policy trained on another task is refused at start; any: not checked"/>
  <!-- A task file's path as the caller gave it: roslaunch starts its nodes in $ROS_HOME, so a relative
       path is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="task_spec" value="$(eval str(arg('task')) if str(arg('task')).startswith('/') or not str(arg('task')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('task'))[1:] if str(arg('task')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('task'))))"/>
  <arg name="observer" default="file" doc="the observer the policy must carry (docs/observers.md); file: the file's, not checked"/>
  <arg name="required" default="false" doc="true: the launch ends when the policy node ends (it ends at start on bad input)"/>
  <!-- Paths as the caller gave them: roslaunch starts its nodes in $ROS_HOME, so a relative path
       is resolved (below, where it is used) against the folder roslaunch was started in ($PWD), ~
       against $HOME. -->


  <node pkg="pomdp_rl" type="policy_node" name="policy" clear_params="true" output="screen" required="$(arg required)">
    <param name="policy" value="$(eval str(arg('policy')) if str(arg('policy')).startswith('/') or str(arg('policy')) in ('',) else (env('HOME') + str(arg('policy'))[1:] if str(arg('policy')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('policy'))))"/>
    <param name="input" value="$(arg input)"/>
    <param name="input_topic" value="$(arg input_topic)"/>
    <param name="joint_states_topic" value="$(arg joint_states)"/>
    <param name="odometry_topic" value="$(arg odometry)"/>
    <param name="action_topic" value="$(arg action_topic)"/>
    <param name="command_topic" value="$(arg command_topic)"/>
    <param name="rate" value="$(arg rate)" type="double"/>
    <param name="timeout" value="$(arg timeout)" type="double"/>
    <param name="max_age" value="$(arg max_age)" type="double" unless="$(eval arg('max_age') == 'task')"/>
    <param name="fault_action" value="$(arg fault_action)"/>
    <param name="damp_gain" value="$(arg damp_gain)" type="double"/>
    <param name="ramp_time" value="$(arg ramp_time)" type="double"/>
    <param name="start_enabled" value="$(arg start_enabled)"/>
    <param name="task" value="$(eval '' if task == 'any' else task_spec)"/>
    <param name="observer" value="$(arg observer)" unless="$(eval arg('observer') == 'file')"/>
  </node>
</launch>
