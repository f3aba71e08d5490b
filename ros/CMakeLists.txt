# The ROS 1 node and nodelet (docs/ros.md), on Debian's ROS packages (ros-core-dev,
# libroscpp-dev, libsensor-msgs-dev, libmessage-filters-dev, libnodeletlib-dev), built with
# plain CMake. The node's logic is handseg::HandTracker, in the library.

set(ros_packages roscpp rosconsole roscpp_serialization rostime message_filters)
set(ros_include_dirs "")
set(ros_libraries "")
foreach(package ${ros_packages})
  find_package(${package} CONFIG REQUIRED)
  list(APPEND ros_include_dirs ${${package}_INCLUDE_DIRS})
  list(APPEND ros_libraries ${${package}_LIBRARIES})
endforeach()

add_library(handseg_ros_node_core STATIC src/segmentation_node.cpp src/image_message.cpp)
set_target_properties(handseg_ros_node_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(handseg_ros_node_core SYSTEM PUBLIC ${ros_include_dirs})
target_link_libraries(handseg_ros_node_core PUBLIC handseg::runtime ${ros_libraries})
handseg_warnings(handseg_ros_node_core)

add_executable(handseg_node src/node_main.cpp)
target_link_libraries(handseg_node PRIVATE handseg_ros_node_core)
handseg_warnings(handseg_node)

add_library(handseg_nodelet SHARED src/nodelet.cpp)
# A ROS prefix in the build tree, as installed: pluginlib finds the nodelet through the ament
# resource index (share/ament_index) and the library under lib/.
set(ros_prefix ${PROJECT_BINARY_DIR}/ros-prefix)
set_target_properties(handseg_nodelet PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ros_prefix}/lib)
configure_file(nodelet_plugins.xml ${ros_prefix}/share/handseg/nodelet_plugins.xml COPYONLY)
configure_file(package.xml ${ros_prefix}/share/handseg/package.xml COPYONLY)
file(WRITE ${ros_prefix}/share/ament_index/resource_index/packages/handseg "")
file(WRITE ${ros_prefix}/share/ament_index/resource_index/nodelet__pluginlib__plugin/handseg
     "share/handseg/nodelet_plugins.xml\n")
# class_loader's and pluginlib's CMake packages want ament's Python tools: found by hand.
find_library(CLASS_LOADER_LIBRARY class_loader REQUIRED)
find_path(PLUGINLIB_INCLUDE_DIR pluginlib/class_list_macros.hpp PATH_SUFFIXES pluginlib REQUIRED)
find_path(CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp PATH_SUFFIXES class_loader
          REQUIRED)
find_path(RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp PATH_SUFFIXES rcpputils REQUIRED)
find_path(RCUTILS_INCLUDE_DIR rcutils/types.h PATH_SUFFIXES rcutils)
target_include_directories(handseg_nodelet SYSTEM PRIVATE ${PLUGINLIB_INCLUDE_DIR}
                           ${CLASS_LOADER_INCLUDE_DIR} ${RCPPUTILS_INCLUDE_DIR}
                           ${RCUTILS_INCLUDE_DIR})
target_link_libraries(handseg_nodelet PRIVATE handseg_ros_node_core ${NODELET_LIBRARY}
                      ${CLASS_LOADER_LIBRARY})
handseg_warnings(handseg_nodelet)

if(HANDSEG_INSTALL)
  # As a ROS package: share/handseg (package.xml, plugins, launch), lib/handseg (the node).
  install(TARGETS handseg_node RUNTIME DESTINATION ${CMAKE_INSTALL_LIBDIR}/handseg)
  install(TARGETS handseg_nodelet LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES package.xml nodelet_plugins.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/handseg)
  install(DIRECTORY ${ros_prefix}/share/ament_index DESTINATION ${CMAKE_INSTALL_DATADIR})
  install(DIRECTORY launch DESTINATION ${CMAKE_INSTALL_DATADIR}/handseg)
  # roslaunch finds a node in the package's folder (share/handseg) or in a catkin prefix's
  # lib/handseg, which it only searches where the prefix holds catkin's .catkin marker: a link in
  # share/handseg lets `roslaunch handseg handseg.launch` run with PREFIX/share on ROS_PACKAGE_PATH.
  file(RELATIVE_PATH node_from_share "${CMAKE_INSTALL_FULL_DATADIR}/handseg"
       "${CMAKE_INSTALL_FULL_LIBDIR}/handseg/handseg_node")
  install(CODE
          "execute_process(COMMAND \"${CMAKE_COMMAND}\" -E create_symlink \"${node_from_share}\"
                \"\$ENV{DESTDIR}${CMAKE_INSTALL_FULL_DATADIR}/handseg/handseg_node\")")
endif()

find_package(GTest QUIET)
if(HANDSEG_BUILD_TESTS AND GTest_FOUND)
  add_executable(handseg_ros_node_test ${PROJECT_SOURCE_DIR}/tests/ros/node_test.cpp)
  target_include_directories(handseg_ros_node_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(handseg_ros_node_test PRIVATE handseg_ros_node_core handseg::synth
                                                    GTest::gtest)
  target_compile_definitions(handseg_ros_node_test PRIVATE
                             HANDSEG_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
  handseg_warnings(handseg_ros_node_test)
  add_test(NAME ros.node_publishes_the_librarys_masks
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/ros/run_node_test.sh
             $<TARGET_FILE:handseg_ros_node_test>
                   $<TARGET_FILE:handseg_node>)
  # The nodelet, loaded by nodelet's own loader from the build tree's ROS prefix.
  find_program(NODELET_PROGRAM nodelet PATHS /usr/lib/nodelet)
  if(NODELET_PROGRAM)
    add_test(NAME ros.nodelet_publishes_the_librarys_masks
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/ros/run_node_test.sh
               $<TARGET_FILE:handseg_ros_node_test>
                     ${NODELET_PROGRAM} standalone handseg/SegmentationNodelet)
    set_tests_properties(ros.nodelet_publishes_the_librarys_masks PROPERTIES
                         ENVIRONMENT "AMENT_PREFIX_PATH=${ros_prefix}:/usr")
  endif()
endif()
