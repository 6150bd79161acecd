<!-- The degradation chain of a variant, sim/observation -> agent/observation:
     roslaunch pomdp_rl degradation.launch variant:=rv+flk:p=0.2 manager:=pomdp_rl_manager
     One nodelet per stage; with manager:=none each stage is its own process. -->
<launch>
  <arg name="variant" default="mdp" doc="degradation spec: mdp, or registered stages joined by +, e.g. rv+flk:p=0.2"/>
  <arg name="seed" default="0" doc="the run seed the stages' random streams derive from"/>
  <arg name="manager" default="none" doc="a nodelet manager to load the stages into; none: one process each"/>
  <arg name="spin_us" default="100" doc="microseconds each stage polls for its next message before it sleeps"/>
  <arg name="input_topic" default="sim/observation" doc="the true observation (pomdp_rl/Observation)"/>
  <arg name="output_topic" default="agent/observation" doc="the degraded observation"/>
  <arg name="reconfigure" default="true" doc="false: the stages refuse dynamic_reconfigure (a training run's stages keep its config's values)"/>
  <!-- Paths as the caller gave them: roslaunch starts its nodes in $ROS_HOME, so a relative path
       is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="variant_spec" value="$(eval str(arg('variant')) if str(arg('variant')).startswith('/') or not str(arg('variant')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('variant'))[1:] if str(arg('variant')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('variant'))))"/>


  <node pkg="pomdp_rl" type="degradation_chain" name="degradation_chain" clear_params="true" output="screen"
        required="$(eval manager in ('', 'none'))">
    <param name="variant" value="$(arg variant_spec)"/>
    <param name="seed" value="$(arg seed)" type="int"/>
    <param name="manager" value="$(eval '' if manager == 'none' else manager)"/>
    <param name="spin_us" value="$(arg spin_us)" type="int"/>
    <param name="input_topic" value="$(arg input_topic)"/>
    <param name="output_topic" value="$(arg output_topic)"/>
    <param name="reconfigure" value="$(arg reconfigure)"/>
  </node>
</launch>
