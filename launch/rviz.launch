<!-- rviz with the package's view: the robot (sim/markers), its body frames (/tf) and the
     observation topics. -->
<launch>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(find pomdp_rl)/config/rviz/pomdp_rl.rviz"/>
</launch>
