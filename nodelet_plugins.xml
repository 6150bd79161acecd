<library path="lib/libpomdp_rl_nodelets">
  <class name="pomdp_rl/Sim" type="pomdp_rl::ros_graph::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>The MuJoCo task: observations, joint states, tf, geom markers and the clock; lockstep or real time.</description>
  </class>
  <class name="pomdp_rl/Agent" type="pomdp_rl::ros_graph::AgentNodelet" base_class_type="nodelet::Nodelet">
    <description>The core agents and trainer over topics: train, play a checkpoint, or act at random.</description>
  </class>
  <class name="pomdp_rl/BagLogger" type="pomdp_rl::ros_graph::BagLoggerNodelet" base_class_type="nodelet::Nodelet">
    <description>Records the run's topics to a bag, losing nothing, and closes it cleanly.</description>
  </class>
  <class name="pomdp_rl/PassThrough" type="pomdp_rl::ros_graph::PassThroughNodelet" base_class_type="nodelet::Nodelet">
    <description>The fully observed variant: forwards observations unchanged.</description>
  </class>
  <class name="pomdp_rl/VelocityStrip" type="pomdp_rl::ros_graph::VelocityStripNodelet" base_class_type="nodelet::Nodelet">
    <description>RV: keeps the non-velocity entries of the observation.</description>
  </class>
  <class name="pomdp_rl/Noise" type="pomdp_rl::ros_graph::NoiseNodelet" base_class_type="nodelet::Nodelet">
    <description>RN(sigma): adds Gaussian noise to every entry; sigma reconfigurable at run time.</description>
  </class>
  <class name="pomdp_rl/Flicker" type="pomdp_rl::ros_graph::FlickerNodelet" base_class_type="nodelet::Nodelet">
    <description>FLK(p): blanks the whole observation with probability p; p reconfigurable at run time.</description>
  </class>
  <class name="pomdp_rl/Dropout" type="pomdp_rl::ros_graph::DropoutNodelet" base_class_type="nodelet::Nodelet">
    <description>RSM(p): zeroes each entry with probability p; p reconfigurable at run time.</description>
  </class>
  <class name="pomdp_rl/Delay" type="pomdp_rl::ros_graph::DelayNodelet" base_class_type="nodelet::Nodelet">
    <description>DLY(k): delivers each observation k steps late.</description>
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
