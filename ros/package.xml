<?xml version="1.0"?>
<!-- The ROS 1 package of lookout_node, for roslaunch and rospack: the build copies it, the
     launch file and the rviz configuration next to the node (build/ros/), and `cmake install` puts them in share/lookout and the node in lib/lookout. -->
<package format="2">
  <name>lookout</name>
  <version>@PROJECT_VERSION@</version>
  <description>Moving-object tracking with a 2D laser, PTU pointing and HOG-cascade pedestrian detection (lookout run as a ROS node).</description>
  <maintainer email="lookout@example.org">lookout developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>tf2_ros</depend>
  <depend>image_transport</depend>
  <depend>cv_bridge</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_msgs</depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
</package>
