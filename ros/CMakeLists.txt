# lookout_node: the runtime on ROS 1 (ros/lookout_node.cc), built only when Debian's ROS 1
# packages are found (libroscpp-dev, libtf2-ros-dev, libimage-transport-dev,
# libcv-bridge-dev and the message packages; scripts/setup.sh installs them). Without
# them the rest of the project builds and tests as before.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(LOOKOUT_ROS QUIET IMPORTED_TARGET roscpp tf2_ros cv_bridge)
endif()
# Debian 12's image_transport.pc requires a pluginlib.pc that no package ships: the library
# and its header directly.
find_library(LOOKOUT_IMAGE_TRANSPORT_LIB image_transport)
include(CheckIncludeFileCXX)
if(LOOKOUT_ROS_FOUND AND NOT LOOKOUT_IMAGE_TRANSPORT_LIB)
  set(LOOKOUT_ROS_FOUND OFF)
  set(_missing " (libimage_transport)")
endif()
if(LOOKOUT_ROS_FOUND)
  set(CMAKE_REQUIRED_INCLUDES ${LOOKOUT_ROS_INCLUDE_DIRS})
  set(CMAKE_REQUIRED_QUIET ON)
  foreach(_h image_transport/image_transport.h nav_msgs/Odometry.h visualization_msgs/MarkerArray.h geometry_msgs/PoseArray.h sensor_msgs/JointState.h)
    string(MAKE_C_IDENTIFIER "LOOKOUT_HAVE_${_h}" _var)
    check_include_file_cxx(${_h} ${_var})
    if(NOT ${_var})
      set(LOOKOUT_ROS_FOUND OFF)
      set(_missing " (${_h})")
    endif()
  endforeach()
endif()
if(NOT LOOKOUT_ROS_FOUND)
  message(STATUS "ROS 1 not found${_missing}: lookout_node is not built (scripts/setup.sh installs the packages)")
  set(LOOKOUT_ROS_NODE OFF PARENT_SCOPE)
  return()
endif()
message(STATUS "ROS 1 found (roscpp ${LOOKOUT_ROS_roscpp_VERSION}): building lookout_node")
set(LOOKOUT_ROS_NODE ON PARENT_SCOPE)
# node_session.cc (the runtime, C++20) and lookout_node.cc (ROS, C++17: the ROS 1 message
# headers use std::allocator<void>::rebind, gone in C++20), meeting in node_session.h.
add_library(lookout_node_session STATIC node_session.cc)
target_include_directories(lookout_node_session PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lookout_node_session PUBLIC lookout::run ${OpenCV_LIBS})
add_executable(lookout_node lookout_node.cc)
set_target_properties(lookout_node PROPERTIES CXX_STANDARD 17)
target_include_directories(lookout_node PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(lookout_node PRIVATE lookout_node_session PkgConfig::LOOKOUT_ROS ${LOOKOUT_IMAGE_TRANSPORT_LIB}
  yaml-cpp ${OpenCV_LIBS})
add_dependencies(lookout_node check_layers)

# A ROS package folder in the build tree (ROS_PACKAGE_PATH=<build>/ros: roslaunch finds the
# package, its launch file and rviz configuration, and the node next to them).
configure_file(package.xml ${CMAKE_CURRENT_BINARY_DIR}/package.xml @ONLY)
file(COPY launch rviz scripts DESTINATION ${CMAKE_CURRENT_BINARY_DIR})
install(TARGETS lookout_node RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/lookout COMPONENT ros)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/package.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/lookout COMPONENT ros)
install(DIRECTORY launch rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/lookout COMPONENT ros)
