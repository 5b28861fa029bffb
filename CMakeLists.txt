cmake_minimum_required(VERSION 3.16)
project(prospec LANGUAGES C CXX)

# Layers (see docs/architecture.md):
#   prospec_sim, prospec_sim_urdf  MuJoCo tasks + OSMesa/EGL renderer; URDF kinematics. No ROS, no torch
#   prospec_core                   learning on libtorch, no ROS
#   prospec_agent_runtime          the agent node's ROS-free part (core)
#   prospec_ros_common, prospec_ros_sim, prospec_ros_agent
#                                  thin ROS adapters of the two nodes (only when catkin is found)
# Without catkin, or with -DPROSPEC_WITH_ROS=OFF (a GPU box with its own libtorch: -DTorch_DIR=...),
# core, sim, the agent runtime, the trainer, the benchmarks and their gtests build alone.
# A test that needs a missing tool is not registered, and configuring says so.

# C++17 at least; a libtorch that needs more says so through its target's compile features.
if(NOT DEFINED CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PROSPEC_WITH_ROS "Build the ROS nodes when catkin is available" ON)
option(PROSPEC_TSAN "Build with ThreadSanitizer" OFF)

if(PROSPEC_TSAN)
  add_compile_options(-fsanitize=thread -g -O1)
  add_link_options(-fsanitize=thread)
endif()

find_package(mujoco REQUIRED)
find_package(Torch REQUIRED)
# TorchConfig puts its C++ ABI flag on the torch target; our other libraries (yaml-cpp, gtest)
# are Debian's, built with the new ABI, so an old-ABI libtorch would fail at link time.
if(TORCH_CXX_FLAGS MATCHES "_GLIBCXX_USE_CXX11_ABI=0")
  message(FATAL_ERROR "prospec: the libtorch in ${Torch_DIR} uses the pre-C++11 ABI "
    "(_GLIBCXX_USE_CXX11_ABI=0); Debian's yaml-cpp needs the C++11 ABI: use a cxx11-abi libtorch")
endif()
message(STATUS "prospec: libtorch ${Torch_VERSION} from ${Torch_DIR}")
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)  # checkpoint files' CRC-32
find_package(CLI11 CONFIG REQUIRED)  # prospec_train's command line (header-only)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# Headers only: the renderer loads libOSMesa.so.8 or libEGL.so.1 at run time (cmake/sim.cmake).
find_path(OSMESA_INCLUDE_DIR GL/osmesa.h REQUIRED)
find_path(EGL_INCLUDE_DIR EGL/egl.h REQUIRED)

set(PROSPEC_HAVE_ROS OFF)
if(PROSPEC_WITH_ROS)
  find_package(catkin QUIET COMPONENTS
    roscpp std_msgs rosgraph_msgs std_srvs sensor_msgs geometry_msgs visualization_msgs
    trajectory_msgs message_filters diagnostic_updater diagnostic_msgs image_transport dynamic_reconfigure
    tf2 tf2_ros message_generation rostest)
  if(catkin_FOUND)
    set(PROSPEC_HAVE_ROS ON)
  endif()
endif()

if(PROSPEC_HAVE_ROS)
  add_message_files(FILES Observation.msg Action.msg TrainingStats.msg)
  add_service_files(FILES ResetEpisode.srv DescribeTask.srv SaveCheckpoint.srv
    LoadCheckpoint.srv SetPlannerParams.srv GetPlannerParams.srv)
  generate_messages(DEPENDENCIES std_msgs sensor_msgs geometry_msgs)
  # The agent's live settings (rqt_reconfigure): prospec/AgentConfig.h.
  generate_dynamic_reconfigure_options(cfg/Agent.cfg)
  catkin_package(
    INCLUDE_DIRS include
    LIBRARIES prospec_sim prospec_core
    CATKIN_DEPENDS roscpp std_msgs rosgraph_msgs std_srvs sensor_msgs geometry_msgs visualization_msgs
      trajectory_msgs message_filters diagnostic_updater diagnostic_msgs image_transport dynamic_reconfigure
      tf2 tf2_ros message_runtime)
  include_directories(SYSTEM ${catkin_INCLUDE_DIRS})
  set(PROSPEC_BIN_DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  set(PROSPEC_LIB_DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
  set(PROSPEC_SHARE_DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
else()
  if(PROSPEC_WITH_ROS)
    message(STATUS "prospec: catkin/roscpp not found: building without ROS")
  endif()
  message(STATUS "prospec: ROS-free build (libraries, prospec_train, benchmarks, core/sim/agent "
    "gtests); skipped: messages, services, the mujoco_sim and prospec_agent nodes, rostests, "
    "catkin_lint")
  enable_testing()
  find_package(GTest QUIET)
  if(GTest_FOUND)
    include(GoogleTest)
  else()
    message(STATUS "prospec: no GTest (Debian: libgtest-dev), the gtests are not built")
  endif()
  set(PROSPEC_BIN_DESTINATION bin)
  set(PROSPEC_LIB_DESTINATION lib)
  set(PROSPEC_SHARE_DESTINATION share/prospec)
endif()

# The project's warnings, one target every library, node, test and tool links (PRIVATE: they are
# not imposed on whoever links our libraries).
add_library(prospec_warnings INTERFACE)
target_compile_options(prospec_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# Where tests and tools find models/ and config/ in the source tree.
add_compile_definitions(PROSPEC_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# prospec_add_gtest(<name> SOURCES ... LIBS ...): a gtest under catkin or plain CTest.
function(prospec_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(PROSPEC_HAVE_ROS)
    catkin_add_gtest(${name} ${ARG_SOURCES})
    if(TARGET ${name})
      target_link_libraries(${name} gtest_main)
    endif()
  elseif(NOT GTest_FOUND)
    return()
  else()
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} GTest::gtest_main)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
  if(TARGET ${name})
    target_link_libraries(${name} ${ARG_LIBS} Threads::Threads)
    target_link_libraries(${name} prospec_warnings)
  endif()
endfunction()

# prospec_add_rostest(<name> TEST <file.test> SOURCES ... [LIBS ...] [NODES ...]): a rostest
# with its own gtest node <name>, built from SOURCES with LIBS, ROS and prospec_warnings;
# it runs after the message targets and the NODES it launches (mujoco_sim, prospec_agent) are
# built. Registered only with CATKIN_ENABLE_TESTING (the callers check it).
function(prospec_add_rostest name)
  cmake_parse_arguments(ARG "" "TEST" "SOURCES;LIBS;NODES" ${ARGN})
  add_rostest_gtest(${name} ${ARG_TEST} ${ARG_SOURCES})
  if(TARGET ${name})
    target_link_libraries(${name} ${ARG_LIBS} ${catkin_LIBRARIES})
    target_link_libraries(${name} prospec_warnings)
    add_dependencies(${name} ${${PROJECT_NAME}_EXPORTED_TARGETS} ${ARG_NODES})
  endif()
endfunction()

# The package itself must stay clean for catkin: catkin_lint exits non-zero on any error.
if(PROSPEC_HAVE_ROS)
  find_program(CATKIN_LINT catkin_lint)
  if(CATKIN_LINT)
    add_test(NAME catkin_lint COMMAND ${CATKIN_LINT} -q --ignore missing_install_target,uninstalled_script
      ${CMAKE_CURRENT_SOURCE_DIR})
  else()
    message(STATUS "prospec: no catkin_lint, the catkin_lint test is not registered")
  endif()
endif()

# One formatting style (.clang-format) for every C++ file.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_test(NAME clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_format.sh)
else()
  message(STATUS "prospec: no clang-format, the clang_format test is not registered")
endif()
# The ThreadSanitizer report triage (scripts/test_tsan.sh) tells a race of ours from a library's.
add_test(NAME tsan_report_triage COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/tsan/selftest.sh)

include(cmake/sim.cmake)
include(cmake/core.cmake)
if(PROSPEC_HAVE_ROS)
  include(cmake/ros_sim.cmake)
endif()
# ros_agent.cmake starts with the ROS-free agent runtime and its gtests, and returns before the
# node when there is no ROS.
include(cmake/ros_agent.cmake)

install(DIRECTORY include/prospec/ DESTINATION include/prospec)
foreach(dir launch config models rviz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir})
    install(DIRECTORY ${dir} DESTINATION ${PROSPEC_SHARE_DESTINATION})
  endif()
endforeach()
