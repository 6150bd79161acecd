<!-- A variant's degradation stages on any sensor_msgs/JointState (a robot's, Gazebo's, mujoco_ros'
     or the simulator's sim/joint_states):
       roslaunch pomdp_rl degrade_joint_states.launch input:=/joint_states variant:=rv+rn
     RV empties velocity; RN, FLK, RSM and DLY act on the listed arrays (those of them present).
     The header, the names and their order are kept. One process per stage, or a manager's. -->
<launch>
  <arg name="input" default="/joint_states" doc="the sensor_msgs/JointState to degrade"/>
  <arg name="output" default="/joint_states_degraded" doc="the degraded joint states"/>
  <arg name="variant" default="mdp" doc="degradation spec: mdp, or registered stages joined by +, e.g. rv+rn"/>
  <arg name="seed" default="0" doc="the seed the stages' random streams derive from"/>
  <arg name="arrays" default="position,velocity,effort" doc="the arrays the stages act on (comma-separated)"/>
  <arg name="manager" default="none" doc="a nodelet manager to load the stages into; none: one process each"/>
  <arg name="spin_us" default="100" doc="microseconds each stage polls for its next message before it sleeps"/>
  <!-- Paths as the caller gave them: roslaunch starts its nodes in $ROS_HOME, so a relative path
       is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="variant_spec" value="$(eval str(arg('variant')) if str(arg('variant')).startswith('/') or not str(arg('variant')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('variant'))[1:] if str(arg('variant')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('variant'))))"/>


  <node pkg="pomdp_rl" type="degradation_chain" name="joint_state_degradation" clear_params="true" output="screen"
        required="$(eval manager in ('', 'none'))">
    <param name="variant" value="$(arg variant_spec)"/>
    <param name="seed" value="$(arg seed)" type="int"/>
    <param name="manager" value="$(eval '' if manager == 'none' else manager)"/>
    <param name="spin_us" value="$(arg spin_us)" type="int"/>
    <param name="input_topic" value="$(arg input)"/>
    <param name="output_topic" value="$(arg output)"/>
    <param name="message" value="joint_states"/>
    <param name="arrays" value="$(arg arrays)"/>
  </node>
</launch>
