<!-- An exported policy driving the simulator on its own, through standard effort commands:
       roslaunch pomdp_rl drive.launch policy:=hopper.policy task:=hopper seed:=3 episodes:=5
     sim_node -> (the variant's stages) -> policy_node -> std_msgs/Float64MultiArray on command ->
     sim_node. The simulator starts and resets the episodes itself, logs each one's return
     ("sim: evaluation episode E: return R, length L") and ends the launch after the last. With
     the run's task, variant and seed and evaluation:=true these are the episodes `play` gives. -->
<launch>
  <arg name="policy" doc="the policy file (rosrun pomdp_rl export RUN_DIR --out FILE); required"/>
  <arg name="task" default="hopper" doc="the policy's task"/>
  <!-- A task file's path as the caller gave it: roslaunch starts its nodes in $ROS_HOME, so a relative
       path is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="task_spec" value="$(eval str(arg('task')) if str(arg('task')).startswith('/') or not str(arg('task')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('task'))[1:] if str(arg('task')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('task'))))"/>
  <arg name="variant" default="mdp" doc="the policy's variant: the stages between the simulator and the policy"/>
  <arg name="seed" default="0" doc="the seed of the resets and the stages (the run's seed: the episodes play gives)"/>
  <arg name="episodes" default="5" doc="episodes to run, then the launch ends"/>
  <arg name="evaluation" default="true" doc="the evaluation instance (play's episodes) or, false, the training one"/>
  <arg name="lockstep" default="true" doc="true: one step per command; false: real time with the latest command held"/>
  <arg name="rviz" default="false" doc="open rviz with the package's view"/>

  <include file="$(find pomdp_rl)/launch/sim.launch">
    <arg name="task" value="$(arg task_spec)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="episodes" value="$(arg episodes)"/>
    <arg name="evaluation" value="$(arg evaluation)"/>
    <arg name="command_topic" value="command"/>
  </include>
  <include file="$(find pomdp_rl)/launch/degradation.launch">
    <arg name="variant" value="$(arg variant)"/>
    <arg name="seed" value="$(arg seed)"/>
  </include>
  <!-- In lockstep every command answers an observation: no rate, no watchdog's zero commands.
       Its pomdp_rl/Action goes to a topic of its own, so that only the commands drive the robot. -->
  <include file="$(find pomdp_rl)/launch/policy.launch">
    <arg name="policy" value="$(arg policy)"/>
    <!-- a policy of another robot, or a file that does not open, ends the launch at start -->
    <arg name="task" value="$(arg task_spec)"/>
    <arg name="required" value="true"/>
    <arg name="input_topic" value="agent/observation"/>
    <arg name="action_topic" value="policy/action"/>
    <arg name="command_topic" value="command"/>
    <arg name="timeout" value="0" if="$(arg lockstep)"/>
  </include>
  <include file="$(find pomdp_rl)/launch/rviz.launch" if="$(arg rviz)"/>
</launch>
