# pgcd-run's library: the programs executed concretely (SEMANTICS §3 through the checker's semantics seam),
# motions given a concrete behaviour, and a monitor that judges every sample. It uses the frontend, the
# checker and the geometry (the numeric evaluator, exact separation), never the VC code. Ceres is confined
# to src/nearest_post.cpp.
find_package(Ceres REQUIRED)

add_library(pgcd_runtime
  src/program_data.cpp
  src/monitor.cpp
  src/simulator.cpp
  src/motion_behaviour.cpp
  src/concrete_shapes.cpp
  src/nearest_post.cpp
  src/html_report.cpp
)
target_include_directories(pgcd_runtime PUBLIC include PRIVATE src)
target_link_libraries(pgcd_runtime PUBLIC pgcd_frontend pgcd_checker pgcd_kinematics pgcd_separation Eigen3::Eigen
  PRIVATE Ceres::ceres)

# The ROS 1 backend (ros_backend.h), built by default. ROS 1's message headers are C++17 only, so they are
# confined to pgcd_ros_link (ros/), whose interface is plain C++; the nodes and the coordinator are ours.
option(PGCD_WITH_ROS "build pgcd-run's ROS 1 backend (roscpp, tf2_ros, sensor_msgs, rosbag)" ON)
if(PGCD_WITH_ROS)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PGCD_ROS IMPORTED_TARGET roscpp tf2_ros)
  find_library(PGCD_ROSBAG_STORAGE rosbag_storage)
  find_path(PGCD_PLUGINLIB_INCLUDE pluginlib/class_loader.hpp PATHS /usr/include/pluginlib)
  find_path(PGCD_CLASS_LOADER_INCLUDE class_loader/class_loader.hpp PATHS /usr/include/class_loader)
  find_path(PGCD_RCPPUTILS_INCLUDE rcpputils/shared_library.hpp PATHS /usr/include/rcpputils)
  find_path(PGCD_RCUTILS_INCLUDE rcutils/types.h PATHS /usr/include/rcutils)
  find_path(PGCD_AMENT_INDEX_INCLUDE ament_index_cpp/get_package_prefix.hpp PATHS /usr/include/ament_index_cpp)
  find_path(PGCD_SENSOR_MSGS_INCLUDE sensor_msgs/JointState.h)
  find_path(PGCD_TF2_GEOMETRY_MSGS_INCLUDE tf2_geometry_msgs/tf2_geometry_msgs.h)
  if(NOT PGCD_ROS_FOUND OR NOT PGCD_ROSBAG_STORAGE OR NOT PGCD_PLUGINLIB_INCLUDE OR NOT PGCD_CLASS_LOADER_INCLUDE
     OR NOT PGCD_RCPPUTILS_INCLUDE OR NOT PGCD_RCUTILS_INCLUDE OR NOT PGCD_AMENT_INDEX_INCLUDE
     OR NOT PGCD_SENSOR_MSGS_INCLUDE OR NOT PGCD_TF2_GEOMETRY_MSGS_INCLUDE)
    message(FATAL_ERROR "pgcd-run's ROS backend needs Debian's ROS 1 packages: run scripts/install-deps.sh, "
                        "or configure with -DPGCD_WITH_ROS=OFF to build without it")
  endif()
  add_library(pgcd_ros_link ros/src/ros_link.cpp)
  set_target_properties(pgcd_ros_link PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
  target_include_directories(pgcd_ros_link PUBLIC ros/include)
  target_include_directories(pgcd_ros_link SYSTEM PRIVATE ${PGCD_PLUGINLIB_INCLUDE} ${PGCD_CLASS_LOADER_INCLUDE}
    ${PGCD_RCPPUTILS_INCLUDE} ${PGCD_RCUTILS_INCLUDE} ${PGCD_AMENT_INDEX_INCLUDE})
  target_link_libraries(pgcd_ros_link PRIVATE PkgConfig::PGCD_ROS ${PGCD_ROSBAG_STORAGE})
  target_sources(pgcd_runtime PRIVATE src/loopback.cpp src/ros_wiring.cpp src/ros_node.cpp src/ros_coordinator.cpp)
  target_link_libraries(pgcd_runtime PRIVATE pgcd_ros_link nlohmann_json::nlohmann_json)
else()
  target_sources(pgcd_runtime PRIVATE src/ros_unavailable.cpp)
endif()
