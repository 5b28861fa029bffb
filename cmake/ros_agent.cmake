# ros_agent component (owned by AGENT): the ROS-free agent runtime (src/agent), the prospec_agent
# node (src/ros/agent_*, src/nodes/prospec_agent_main.cpp), its tests and benchmark helpers.
# See docs/architecture.md and docs/studies/ros_loop.md ("Agent node").
if(NOT TARGET prospec_core)
  message(STATUS "ros_agent: prospec_core not defined yet; agent targets skipped")
  return()
endif()

# Runtime: AgentRuntime (agent_runtime.h) and the parts it composes.
add_library(prospec_agent_runtime STATIC
  src/agent/agent_input.cpp
  src/agent/observation_sequencer.cpp
  src/agent/observation_assembler.cpp
  src/agent/image_conversion.cpp
  src/agent/agent_health.cpp
  src/agent/background_learner.cpp
  src/agent/learner_schedule.cpp
  src/agent/evaluation_schedule.cpp
  src/agent/episode_book.cpp
  src/agent/planner_requests.cpp
  src/agent/candidate_trajectories.cpp
  src/agent/decision.cpp
  src/agent/probe_head.cpp
  src/agent/probe_visualiser.cpp
  src/agent/imagination_check.cpp
  src/agent/imagination_probe.cpp
  src/agent/probe_binding.cpp
  src/agent/checkpoint_writer.cpp
  src/agent/training_stats.cpp
  src/agent/run_statistics.cpp
  src/agent/progress_report.cpp
  src/agent/earlier_run.cpp
  src/agent/run_dir_lock.cpp
  src/agent/agent_runtime.cpp)
target_include_directories(prospec_agent_runtime PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(prospec_agent_runtime PUBLIC prospec_core Threads::Threads)
target_link_libraries(prospec_agent_runtime PRIVATE prospec_warnings)
set_target_properties(prospec_agent_runtime PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS prospec_agent_runtime
  ARCHIVE DESTINATION ${PROSPEC_LIB_DESTINATION}
  LIBRARY DESTINATION ${PROSPEC_LIB_DESTINATION})

# ROS-free tests of the runtime (driven by sim::Environment, state observations).
# The runtime's parts alone, one file per part (no torch in these tests).
prospec_add_gtest(test_agent_pieces SOURCES test/agent/test_agent_pieces.cpp
  test/agent/test_observation_sequencer.cpp test/agent/test_observation_rounds.cpp
  test/agent/test_observation_assembler.cpp test/agent/test_image_conversion.cpp
  test/agent/test_agent_health.cpp
  test/agent/test_learner_schedule.cpp
  test/agent/test_evaluation_schedule.cpp test/agent/test_episode_book.cpp
  test/agent/test_planner_requests.cpp test/agent/test_imagination_check.cpp
  test/agent/test_imagination_probe.cpp
  test/agent/test_run_statistics.cpp test/agent/test_earlier_run.cpp
  test/agent/test_run_dir_lock.cpp
  LIBS prospec_agent_runtime)
prospec_add_gtest(test_agent_runtime SOURCES test/agent/test_agent_runtime.cpp
  test/agent/test_probe_head.cpp test/agent/test_checkpoint_writer.cpp
  test/agent/test_probe_binding.cpp
  LIBS prospec_agent_runtime prospec_sim)

# Everything below needs ROS (CMakeLists.txt includes this file in the ROS-free build too).
if(NOT PROSPEC_HAVE_ROS)
  return()
endif()

# The prospec_agent node: ROS plumbing over the runtime (no torch in these TUs).
add_library(prospec_ros_agent STATIC
  src/ros/agent_conversions.cpp
  src/ros/agent_node_params.cpp
  src/ros/agent_node_options.cpp
  src/ros/agent_node.cpp)
target_include_directories(prospec_ros_agent PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(prospec_ros_agent SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(prospec_ros_agent PUBLIC prospec_agent_runtime prospec_core
  prospec_ros_common ${catkin_LIBRARIES})
target_link_libraries(prospec_ros_agent PRIVATE prospec_warnings)
add_dependencies(prospec_ros_agent ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS}
  ${PROJECT_NAME}_gencfg)
# The node's message conversions alone (no master).
prospec_add_gtest(agent_conversions_test SOURCES test/ros/agent_conversions_test.cpp
  LIBS prospec_ros_agent)
# Its parameter list against config/agent.yaml and the launch files (no master).
prospec_add_gtest(agent_node_params_test SOURCES test/ros/agent_node_params_test.cpp
  LIBS prospec_ros_agent yaml-cpp)

add_executable(prospec_agent src/nodes/prospec_agent_main.cpp)
target_link_libraries(prospec_agent prospec_ros_agent ${catkin_LIBRARIES})
target_link_libraries(prospec_agent prospec_warnings)
add_dependencies(prospec_agent ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})

install(TARGETS prospec_agent RUNTIME DESTINATION ${PROSPEC_BIN_DESTINATION})

# The observation_assembler node: the agent on a robot's standard topics (camera, joint states,
# reward; ObservationAssembler and convert_image in the runtime library do the work).
add_library(prospec_ros_assembler STATIC src/ros/observation_assembler_node.cpp)
target_include_directories(prospec_ros_assembler PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(prospec_ros_assembler SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(prospec_ros_assembler PUBLIC prospec_agent_runtime prospec_ros_common
  ${catkin_LIBRARIES})
target_link_libraries(prospec_ros_assembler PRIVATE prospec_warnings)
add_dependencies(prospec_ros_assembler ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
add_executable(observation_assembler src/nodes/observation_assembler_main.cpp)
target_link_libraries(observation_assembler prospec_ros_assembler ${catkin_LIBRARIES})
target_link_libraries(observation_assembler prospec_warnings)
install(TARGETS observation_assembler RUNTIME DESTINATION ${PROSPEC_BIN_DESTINATION})

# rostest: simulator + agent over ROS (state observations, the tiny test config).
if(CATKIN_ENABLE_TESTING)
  prospec_add_rostest(agent_test_node TEST test/ros/agent_node.test
    SOURCES test/ros/agent_test_node.cpp NODES mujoco_sim prospec_agent)
  # Two same-seed pairs side by side: identical actions and returns (reproducible mode).
  prospec_add_rostest(agent_reproducible_test_node TEST test/ros/agent_reproducible.test
    SOURCES test/ros/agent_reproducible_test_node.cpp NODES mujoco_sim prospec_agent)
  if(TARGET agent_reproducible_test_node)
    # Its negative control: the same pairs with free-running learners must differ.
    add_rostest(test/ros/agent_async_differs.test DEPENDENCIES agent_reproducible_test_node)
    # Two simulators feeding each agent (issue 13): the same seeds give the same run in
    # reproducible mode, and differ in async mode.
    add_rostest(test/ros/agent_reproducible_streams.test DEPENDENCIES agent_reproducible_test_node)
    add_rostest(test/ros/agent_async_differs_streams.test
      DEPENDENCIES agent_reproducible_test_node)
    # The simulators' lock-step recovery firing often: observations that come twice are
    # answered once, the same (Debian 13's CTest met a republish at the first observation).
    add_rostest(test/ros/agent_reproducible_republish.test
      DEPENDENCIES agent_reproducible_test_node)
  endif()
  # A learner that diverges mid-run: /diagnostics ERROR, acting and services go on (issue 30).
  prospec_add_rostest(agent_learner_failure_test_node TEST test/ros/agent_learner_failure.test
    SOURCES test/ros/agent_learner_failure_test_node.cpp NODES mujoco_sim prospec_agent)
  # Stray observations and actions from a foreign node against a real lock-step run (issue 12).
  prospec_add_rostest(agent_fuzz_test_node TEST test/ros/agent_fuzz.test
    SOURCES test/ros/agent_fuzz_test_node.cpp LIBS prospec_sim NODES mujoco_sim prospec_agent)
  # train.launch's simulator killed mid-episode: it respawns, the agent goes on (issue 12).
  prospec_add_rostest(sim_restart_test_node TEST test/ros/sim_restart.test
    SOURCES test/ros/sim_restart_test_node.cpp NODES mujoco_sim prospec_agent)
  # Two simulators, one killed mid-run: the other goes on, the killed one rejoins (issue 13).
  prospec_add_rostest(sims_restart_test_node TEST test/ros/sims_restart.test
    SOURCES test/ros/sims_restart_test_node.cpp NODES mujoco_sim prospec_agent)
  # observation_assembler against a robot played by the test node: pairing, conversion, rewards,
  # episodes and resets, bad samples, silent topics, the action relay (issue 30).
  prospec_add_rostest(assembler_test_node TEST test/ros/assembler.test
    SOURCES test/ros/assembler_test_node.cpp NODES observation_assembler)
  # Its other inputs and outputs: a Float64MultiArray state, an episode-end topic, no reward, a
  # JointTrajectory command.
  prospec_add_rostest(assembler_array_test_node TEST test/ros/assembler_array.test
    SOURCES test/ros/assembler_array_test_node.cpp NODES observation_assembler)
  # robot_example.launch learns cartpole from state through the assembler (issue 30).
  prospec_add_rostest(assembler_learning_test_node TEST test/ros/assembler_learning.test
    SOURCES test/ros/assembler_learning_test_node.cpp NODES mujoco_sim prospec_agent
    observation_assembler)
  # SIGINT / SIGTERM to the agent under roslaunch end it in time with a loadable autosave, and
  # its progress lines reach a redirected stdout as they happen (issue 12).
  add_test(NAME agent_signal_test
    COMMAND ${CATKIN_ENV} bash ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/agent_signal_test.sh
            ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(agent_signal_test PROPERTIES TIMEOUT 300)
  # The same with updates of several seconds: each signal comes mid-update, which the stop
  # abandons instead of waiting for it (issue 27).
  add_test(NAME agent_signal_slow_updates_test
    COMMAND ${CATKIN_ENV} bash ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/agent_signal_test.sh
            ${CMAKE_CURRENT_SOURCE_DIR} slow)
  set_tests_properties(agent_signal_slow_updates_test PROPERTIES TIMEOUT 400)
  # train.launch's simulators render the frame side the agent's resolved config expects (the
  # CPU pixel profile's 84 under profile auto, the task config's 100 otherwise).
  add_test(NAME train_launch_render_size_test
    COMMAND ${CATKIN_ENV} bash ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/train_launch_render_size_test.sh
            ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:prospec_train>)
  set_tests_properties(train_launch_render_size_test PROPERTIES TIMEOUT 180)
  # Every task of the task table starts through train.launch from state and learns.
  add_test(NAME train_launch_every_task_test
    COMMAND ${CATKIN_ENV} bash ${CMAKE_CURRENT_SOURCE_DIR}/test/ros/train_launch_every_task_test.sh
            ${CMAKE_CURRENT_SOURCE_DIR} $<TARGET_FILE:prospec_train>)
  set_tests_properties(train_launch_every_task_test PROPERTIES TIMEOUT 900)
else()
  message(STATUS "prospec: CATKIN_ENABLE_TESTING is off, the agent's rostests are not registered")
endif()

# Benchmark helper: observation -> action latency and step rate of a running pair
# (scripts/bench_agent.sh, docs/studies/ros_loop.md "Agent node").
add_executable(prospec_agent_latency bench/agent_latency.cpp)
target_include_directories(prospec_agent_latency SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(prospec_agent_latency ${catkin_LIBRARIES})
target_link_libraries(prospec_agent_latency prospec_warnings)
add_dependencies(prospec_agent_latency ${${PROJECT_NAME}_EXPORTED_TARGETS} ${catkin_EXPORTED_TARGETS})
install(TARGETS prospec_agent_latency RUNTIME DESTINATION ${PROSPEC_BIN_DESTINATION})
