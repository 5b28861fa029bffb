# ros_sim component: the mujoco_sim node (thin ROS plumbing over prospec_sim). Catkin only.

# Shared by the nodes: who may publish to them (caller id filter) and its parameter, the
# DescribeTask service <-> core::TaskDescription.
add_library(prospec_ros_common STATIC
  src/ros/publisher_filter.cpp
  src/ros/name_list_param.cpp
  src/ros/task_description_conversions.cpp
  src/ros/action_checks.cpp)
target_include_directories(prospec_ros_common PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(prospec_ros_common SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(prospec_ros_common PUBLIC ${catkin_LIBRARIES})
target_link_libraries(prospec_ros_common PRIVATE prospec_warnings)
set_target_properties(prospec_ros_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_dependencies(prospec_ros_common ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_library(prospec_ros_sim
  src/ros/sim_lock_step.cpp
  src/ros/sim_conversions.cpp
  src/ros/sim_health.cpp
  src/ros/sim_node.cpp)
target_include_directories(prospec_ros_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(prospec_ros_sim SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(prospec_ros_sim PUBLIC prospec_sim prospec_sim_urdf prospec_ros_common
  ${catkin_LIBRARIES})
target_link_libraries(prospec_ros_sim PRIVATE prospec_warnings)
add_dependencies(prospec_ros_sim ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

add_executable(mujoco_sim src/nodes/mujoco_sim_main.cpp)
target_link_libraries(mujoco_sim prospec_ros_sim)
target_link_libraries(mujoco_sim prospec_warnings)

# Benchmark helper: answers every observation at once (bench/sim_responder.cpp).
add_executable(prospec_sim_responder bench/sim_responder.cpp)
target_link_libraries(prospec_sim_responder prospec_ros_sim)
target_link_libraries(prospec_sim_responder prospec_warnings)

install(TARGETS prospec_ros_common prospec_ros_sim
  ARCHIVE DESTINATION ${PROSPEC_LIB_DESTINATION}
  LIBRARY DESTINATION ${PROSPEC_LIB_DESTINATION})
install(TARGETS mujoco_sim prospec_sim_responder RUNTIME DESTINATION ${PROSPEC_BIN_DESTINATION})

# Tests.
prospec_add_gtest(sim_test_lock_step SOURCES test/ros/sim_test_lock_step.cpp LIBS prospec_ros_sim)
prospec_add_gtest(sim_health_test SOURCES test/ros/sim_health_test.cpp LIBS prospec_ros_sim)
prospec_add_gtest(publisher_filter_test SOURCES test/ros/publisher_filter_test.cpp
  LIBS prospec_ros_common)
if(CATKIN_ENABLE_TESTING)
  # rostest comes with the catkin components found in CMakeLists.txt
  prospec_add_rostest(sim_test_node TEST test/ros/sim_node.test
    SOURCES test/ros/sim_test_node.cpp LIBS prospec_ros_sim gtest_main NODES mujoco_sim)
  add_rostest(test/ros/sim_robot_state_publisher.test DEPENDENCIES sim_test_node)
  prospec_add_rostest(sim_test_free_running TEST test/ros/sim_free_running.test
    SOURCES test/ros/sim_test_free_running.cpp LIBS prospec_ros_sim gtest_main NODES mujoco_sim)
  prospec_add_rostest(clocked_diagnostics_test TEST test/ros/clocked_diagnostics.test
    SOURCES test/ros/clocked_diagnostics_test.cpp LIBS prospec_ros_common)
else()
  message(STATUS "prospec: CATKIN_ENABLE_TESTING is off, the simulator's rostests are not registered")
endif()
