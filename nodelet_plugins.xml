<class_libraries>
  <library path="lib/libpomdp_rl_nodelets">
    <class name="pomdp_rl/Sim" type="pomdp_rl::ros_graph::SimNodelet" base_class_type="nodelet::Nodelet">
      <description>The MuJoCo task: observations, joint states, tf, geom markers and the clock; lockstep or real time.</description>
    </class>
    <class name="pomdp_rl/BagLogger" type="pomdp_rl::ros_graph::BagLoggerNodelet" base_class_type="nodelet::Nodelet">
      <description>Records the run's topics to a bag, losing nothing, and closes it cleanly.</description>
    </class>
    <class name="pomdp_rl/DegradationStage" type="pomdp_rl::ros_graph::DegradationNodelet" base_class_type="nodelet::Nodelet">
      <description>One degradation stage of the registry (~stage: mdp or a registered stage; train --describe lists them); its run-time parameters take dynamic_reconfigure with the core's ranges.</description>
    </class>
    <class name="pomdp_rl/Ghost" type="pomdp_rl::ros_graph::GhostNodelet" base_class_type="nodelet::Nodelet">
      <description>The robot as the agent sees it: geom markers posed from the degraded observation's positions, translucent.</description>
    </class>
    <class name="pomdp_rl/JointStateAdapter" type="pomdp_rl::ros_graph::JointStateAdapterNodelet" base_class_type="nodelet::Nodelet">
      <description>A task's Observation from sensor_msgs/JointState (and nav_msgs/Odometry for a floating root): a robot or another simulator in place of Sim.</description>
    </class>
    <class name="pomdp_rl/Policy" type="pomdp_rl::ros_graph::PolicyNodelet" base_class_type="nodelet::Nodelet">
      <description>A deployed policy file on Eigen (no libtorch): Action and Float64MultiArray torques per observation or at a rate; zero torque on stale or bad input.</description>
    </class>
  </library>
  <!-- The agent links libtorch; the robot-side nodelets above do not. -->
  <library path="lib/libpomdp_rl_agent_nodelet">
    <class name="pomdp_rl/Agent" type="pomdp_rl::ros_graph::AgentNodelet" base_class_type="nodelet::Nodelet">
      <description>The core agents and trainer over topics: train, play a checkpoint, or act at random.</description>
    </class>
  </library>
</class_libraries>
