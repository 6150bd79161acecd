<!-- The whole graph: the simulator, the variant's degradation chain, the agent (training with the
     core trainer's protocol) and the bag logger, in one nodelet manager by default.
     roslaunch pomdp_rl experiment.launch task:=hopper variant:=rn algo:=mtd3 n:=5 seed:=0 steps:=300000
     The run ends the graph when it completes; results (config.yaml, progress.csv, episodes.csv,
     checkpoint/) and the bag (run.bag) are in `out`. -->
<launch>
  <arg name="task" default="hopper" doc="a registered task (rosrun pomdp_rl train --describe lists them) or a task file (docs/tasks.md)"/>
  <!-- A task file's path as the caller gave it: roslaunch starts its nodes in $ROS_HOME, so a relative
       path is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="task_spec" value="$(eval str(arg('task')) if str(arg('task')).startswith('/') or not str(arg('task')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('task'))[1:] if str(arg('task')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('task'))))"/>
  <arg name="variant" default="mdp" doc="degradation spec: mdp, or registered stages joined by +, e.g. rv+flk:p=0.2 (train --describe lists the stages)"/>
  <arg name="observer" default="none" doc="the agent's observer: none, or registered observers joined by +, e.g. hold+fd+stack:3 (docs/observers.md)"/>
  <arg name="algo" default="td3" doc="a registered algorithm (rosrun pomdp_rl train --describe lists them)"/>
  <arg name="n" default="default" doc="multi-step n; default: the algorithm's own (1; mtd3 and msac: 5; ppo_nstep: 5)"/>
  <arg name="steps" default="300000" doc="environment steps of training (mode train)"/>
  <arg name="seed" default="0" doc="the run seed: every random stream (resets, noise, stages, networks) derives from it"/>
  <arg name="reward" default="original" doc="original, avg:N or sum:N"/>
  <arg name="options" default="{}" doc="any other train option, as a YAML map: {start_steps: 1000}"/>
  <arg name="config" default="none" doc="a YAML file of train options (the train tool's --config); none: the defaults and options:="/>
  <arg name="out" default="$(eval env('HOME') + '/pomdp_rl_runs/' + str(arg('task')).rsplit('/', 1)[-1].rsplit('.', 1)[0] + '_' + str(arg('algo')) + '_s' + str(arg('seed')))" doc="the results folder (a task file: named by its file name)"/>
  <arg name="mode" default="train" doc="train, play (a trained run's policy, from checkpoint) or random"/>
  <arg name="checkpoint" default="none" doc="play: the results folder of a trained run (required with mode:=play)"/>
  <arg name="episodes" default="5" doc="play: episodes to run"/>
  <arg name="bag" default="true" doc="record the run to out/run.bag"/>
  <arg name="record" default="default" doc="the topics to record, space- or comma-separated; default: all but agent/ghost_markers, which ghost:=true adds, e.g. record:='sim/observation agent/observation agent/action agent/episode agent/evaluation /clock'"/>
  <arg name="record_every" default="1" doc="record every N-th training episode (and every evaluation episode), whole; 1: all"/>
  <arg name="ghost" default="false" doc="publish agent/ghost_markers: the robot posed from the degraded observation (and record it)"/>
  <arg name="rviz" default="false" doc="open rviz with the package's view of the run"/>
  <arg name="separate_processes" default="false" doc="every node its own process, instead of one nodelet manager"/>
  <arg name="lockstep" default="true" doc="false: the simulation runs in real time with the latest action held"/>
  <arg name="manager" default="pomdp_rl_manager" doc="the nodelet manager's name (ignored with separate_processes:=true)"/>
  <arg name="agent_cpu" default="-1" doc="pin the agent's thread to this CPU (-1: any)"/>
  <arg name="spin_us" default="100" doc="microseconds a lockstep node polls for its next message before it sleeps (0: never polls)"/>
  <!-- Paths as the caller gave them: roslaunch starts its nodes in $ROS_HOME, so a relative path
       is resolved here against the folder roslaunch was started in ($PWD), ~ against $HOME. -->
  <arg name="out_path" value="$(eval str(arg('out')) if str(arg('out')).startswith('/') or str(arg('out')) in ('',) else (env('HOME') + str(arg('out'))[1:] if str(arg('out')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('out'))))"/>
  <arg name="config_path" value="$(eval str(arg('config')) if str(arg('config')).startswith('/') or str(arg('config')) in ('', 'none') else (env('HOME') + str(arg('config'))[1:] if str(arg('config')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('config'))))"/>
  <arg name="checkpoint_path" value="$(eval str(arg('checkpoint')) if str(arg('checkpoint')).startswith('/') or str(arg('checkpoint')) in ('', 'none') else (env('HOME') + str(arg('checkpoint'))[1:] if str(arg('checkpoint')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('checkpoint'))))"/>
  <arg name="variant_spec" value="$(eval str(arg('variant')) if str(arg('variant')).startswith('/') or not str(arg('variant')).endswith(('.yaml', '.yml')) else (env('HOME') + str(arg('variant'))[1:] if str(arg('variant')).startswith('~') else optenv('PWD', '.') + '/' + str(arg('variant'))))"/>


  <group unless="$(arg separate_processes)">
    <node pkg="pomdp_rl" type="manager" name="$(arg manager)" required="true" clear_params="true" output="screen">
      <param name="num_worker_threads" value="2"/>
    </node>
  </group>

  <include file="$(find pomdp_rl)/launch/sim.launch">
    <arg name="task" value="$(arg task_spec)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="reward" value="$(arg reward)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="spin_us" value="$(arg spin_us)"/>
    <arg name="manager" value="$(arg manager)" unless="$(arg separate_processes)"/>
    <arg name="manager" value="" if="$(arg separate_processes)"/>
    <!-- only the run's agent resets the simulator and steps it: its manager's node, or its own process -->
    <arg name="agent_node" value="$(arg manager)" unless="$(arg separate_processes)"/>
    <arg name="agent_node" value="agent" if="$(arg separate_processes)"/>
  </include>

  <include file="$(find pomdp_rl)/launch/degradation.launch">
    <arg name="variant" value="$(arg variant_spec)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="spin_us" value="$(arg spin_us)"/>
    <arg name="manager" value="$(arg manager)" unless="$(arg separate_processes)"/>
    <arg name="manager" value="" if="$(arg separate_processes)"/>
    <!-- a training run's variant is its config.yaml's: its stages refuse dynamic_reconfigure -->
    <arg name="reconfigure" value="$(eval mode != 'train')"/>
  </include>

  <arg name="agent_args" value="load pomdp_rl/Agent $(arg manager)" unless="$(arg separate_processes)"/>
  <arg name="agent_args" value="standalone pomdp_rl/Agent" if="$(arg separate_processes)"/>
  <!-- clear_params: the agent starts from this launch's parameters only, never from a previous run's on the same roscore -->
  <node pkg="nodelet" type="nodelet" name="agent" args="$(arg agent_args)" required="true" clear_params="true" output="screen">
    <param name="mode" value="$(arg mode)"/>
    <param name="task" value="$(arg task_spec)"/>
    <param name="variant" value="$(arg variant_spec)"/>
    <param name="observer" value="$(arg observer)" unless="$(eval arg('observer') == 'none')"/>
    <param name="algo" value="$(arg algo)"/>
    <param name="n" value="$(arg n)" type="int" if="$(eval str(arg('n')) not in ('', 'default'))"/>
    <param name="steps" value="$(arg steps)" type="int"/>
    <param name="seed" value="$(arg seed)" type="int"/>
    <param name="reward" value="$(arg reward)"/>
    <param name="config" value="$(arg config_path)" unless="$(eval arg('config') == 'none')"/>
    <param name="out" value="$(arg out_path)"/>
    <param name="checkpoint" value="$(arg checkpoint_path)" unless="$(eval arg('checkpoint') == 'none')"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="wait_for_logger" value="$(arg bag)"/>
    <param name="cpu" value="$(arg agent_cpu)" type="int"/>
    <param name="spin_us" value="$(arg spin_us)" type="int"/>
    <!-- in one manager the last stage is the manager's node: no other may publish agent/observation -->
    <param name="observation_publisher" value="$(arg manager)" unless="$(arg separate_processes)"/>
    <param name="observation_publisher" value="degradation_chain" if="$(arg separate_processes)"/>
    <rosparam param="options" subst_value="true">$(arg options)</rosparam>
  </node>

  <group if="$(arg bag)">
    <arg name="logger_args" value="load pomdp_rl/BagLogger $(arg manager)" unless="$(arg separate_processes)"/>
    <arg name="logger_args" value="standalone pomdp_rl/BagLogger" if="$(arg separate_processes)"/>
    <!-- required: a logger that refuses its record list stops the graph -->
    <node pkg="nodelet" type="nodelet" name="logger" args="$(arg logger_args)" required="true" clear_params="true" output="screen">
      <param name="bag" value="$(arg out_path)/run.bag"/>
      <param name="config" value="$(arg out_path)/config.yaml"/>
      <param name="record" value="$(arg record)" unless="$(eval arg('record') == 'default')"/>
      <param name="record_every" value="$(arg record_every)"/>
      <param name="ghost" value="$(arg ghost)"/>
    </node>
  </group>

  <include file="$(find pomdp_rl)/launch/ghost.launch" if="$(arg ghost)">
    <arg name="task" value="$(arg task_spec)"/>
    <arg name="manager" value="$(arg manager)" unless="$(arg separate_processes)"/>
    <arg name="manager" value="" if="$(arg separate_processes)"/>
  </include>

  <include file="$(find pomdp_rl)/launch/rviz.launch" if="$(arg rviz)"/>
</launch>
