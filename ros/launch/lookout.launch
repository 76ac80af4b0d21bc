<!-- lookout_node on a robot or a bag:
       roslaunch lookout lookout.launch config:=/etc/lookout/robot.yml rviz:=true
       roslaunch lookout lookout.launch bag:=/path/recording.bag rviz:=true     (plays the bag too)
     (from a build tree: ROS_PACKAGE_PATH=build/ros). Parameters: the robot YAML (`config`,
     `lookout run` with its print-config switch writes every key), then `params` (a rosparam YAML of the same
     sections: laser, camera, detector, ptu, pointing, output). -->
<launch>
  <arg name="config" default=""/>
  <arg name="params" default=""/>
  <arg name="scan" default="scan"/>
  <arg name="odom" default="odom"/>
  <arg name="image" default="camera/image_raw"/>
  <arg name="camera" default="ros"/>
  <arg name="bag" default=""/>
  <arg name="rviz" default="false"/>
  <node pkg="lookout" type="lookout_node" name="lookout_node" output="screen" required="true">
    <param name="config" value="$(arg config)"/>
    <param name="camera/source" value="$(arg camera)"/>
    <rosparam if="$(eval params != '')" command="load" file="$(arg params)"/>
    <remap from="scan" to="$(arg scan)"/>
    <remap from="odom" to="$(arg odom)"/>
    <remap from="image" to="$(arg image)"/>
  </node>
  <node if="$(eval bag != '')" pkg="rosbag" type="play" name="bag" args="-d 2 $(arg bag)"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find lookout)/rviz/lookout.rviz"/>
</launch>
