# dor_bag: scans, poses and times from ROS 1 bags (Debian's rosbag_storage and message headers).
# ROS and Boost stay inside this library; the core never sees them. Built only when the packages
# are installed (scripts/dor.sh installs them).
find_path(DOR_ROSBAG_INCLUDE rosbag/bag.h)
find_path(DOR_PLUGINLIB_INCLUDE pluginlib/class_loader.hpp PATH_SUFFIXES pluginlib)
find_path(DOR_CLASS_LOADER_INCLUDE class_loader/class_loader.hpp PATH_SUFFIXES class_loader)
find_path(DOR_RCPPUTILS_INCLUDE rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils)
find_path(DOR_RCUTILS_INCLUDE rcutils/types.h PATH_SUFFIXES rcutils)
find_path(DOR_AMENT_INDEX_INCLUDE ament_index_cpp/get_package_prefix.hpp PATH_SUFFIXES ament_index_cpp)
find_path(DOR_ROS_MSGS_INCLUDE sensor_msgs/PointCloud2.h)
find_path(DOR_NAV_MSGS_INCLUDE nav_msgs/Odometry.h)
find_path(DOR_TF2_MSGS_INCLUDE tf2_msgs/TFMessage.h)
set(DOR_ROS_LIBRARY_NAMES rosbag_storage roscpp_serialization rostime cpp_common console_bridge roslz4 bz2)
set(DOR_ROS_LIBRARIES)
set(DOR_ROS_FOUND TRUE)
foreach(name ${DOR_ROS_LIBRARY_NAMES})
  find_library(DOR_ROS_LIB_${name} ${name})
  if(NOT DOR_ROS_LIB_${name})
    set(DOR_ROS_FOUND FALSE)
  endif()
  list(APPEND DOR_ROS_LIBRARIES ${DOR_ROS_LIB_${name}})
endforeach()
foreach(dir DOR_ROSBAG_INCLUDE DOR_PLUGINLIB_INCLUDE DOR_CLASS_LOADER_INCLUDE DOR_RCPPUTILS_INCLUDE
            DOR_RCUTILS_INCLUDE DOR_AMENT_INDEX_INCLUDE DOR_ROS_MSGS_INCLUDE DOR_NAV_MSGS_INCLUDE
            DOR_TF2_MSGS_INCLUDE)
  if(NOT ${dir})
    set(DOR_ROS_FOUND FALSE)
  endif()
endforeach()
if(NOT DOR_ROS_FOUND)
  message(STATUS "dor_bag: ROS bag packages not found (librosbag-storage-dev, libsensor-msgs-dev, "
                 "libnav-msgs-dev, libtf2-msgs-dev): no --bag input")
  return()
endif()

# The ROS headers and libraries, for dor_bag and for tests that write bags.
add_library(dor_ros INTERFACE)
target_include_directories(dor_ros SYSTEM INTERFACE ${DOR_ROSBAG_INCLUDE} ${DOR_PLUGINLIB_INCLUDE}
  ${DOR_CLASS_LOADER_INCLUDE} ${DOR_RCPPUTILS_INCLUDE} ${DOR_RCUTILS_INCLUDE} ${DOR_AMENT_INDEX_INCLUDE}
  ${DOR_ROS_MSGS_INCLUDE} ${DOR_NAV_MSGS_INCLUDE} ${DOR_TF2_MSGS_INCLUDE})
target_link_libraries(dor_ros INTERFACE ${DOR_ROS_LIBRARIES})

add_library(dor_bag STATIC
  src/BagSequence.cpp
  src/BagStructure.cpp
  src/PointCloud2.cpp
  src/PoseBuffer.cpp
)
dor_fuzz_coverage(src/BagSequence.cpp src/BagStructure.cpp src/PointCloud2.cpp src/PoseBuffer.cpp)
target_include_directories(dor_bag PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(dor_bag PRIVATE ${DOR_WARNINGS})
target_link_libraries(dor_bag PUBLIC dor_core PRIVATE dor_ros)
