# sim component: MuJoCo tasks + OSMesa/EGL renderer (no ROS, no torch). See docs/development.md.
add_library(prospec_sim
  src/sim/tolerance.cpp
  src/sim/task.cpp
  src/sim/dmc_physics.cpp
  src/sim/walker_task.cpp
  src/sim/cartpole_task.cpp
  src/sim/finger_spin_task.cpp
  src/sim/reacher_task.cpp
  src/sim/cheetah_run_task.cpp
  src/sim/ball_in_cup_task.cpp
  src/sim/randomizers.cpp
  src/sim/render_backend.cpp
  src/sim/osmesa_context.cpp
  src/sim/egl_context.cpp
  src/sim/mesa_loading.cpp
  src/sim/gl_context_factory.cpp
  src/sim/offscreen_renderer.cpp
  src/sim/environment.cpp)
target_include_directories(prospec_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_include_directories(prospec_sim SYSTEM PRIVATE ${OSMESA_INCLUDE_DIR} ${EGL_INCLUDE_DIR})
# Neither libOSMesa nor libEGL is linked: the chosen backend dlopens its library (MuJoCo 2.2 takes
# its GL entry points from whichever of eglGetProcAddress / OSMesaGetProcAddress is global, so
# both loaded globally would break OSMesa). Only their headers are needed to build.
target_link_libraries(prospec_sim PUBLIC mujoco::mujoco PRIVATE ${CMAKE_DL_LIBS})
target_link_libraries(prospec_sim PRIVATE prospec_warnings)
set_target_properties(prospec_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS prospec_sim
  ARCHIVE DESTINATION ${PROSPEC_LIB_DESTINATION}
  LIBRARY DESTINATION ${PROSPEC_LIB_DESTINATION})

# Tests: each reads models/ from the source tree (PROSPEC_SOURCE_DIR).
prospec_add_gtest(test_sim_tolerance SOURCES test/sim/test_tolerance.cpp LIBS prospec_sim)
prospec_add_gtest(test_sim_rewards SOURCES test/sim/test_rewards.cpp LIBS prospec_sim)
prospec_add_gtest(test_sim_models SOURCES test/sim/test_models.cpp LIBS prospec_sim)
prospec_add_gtest(test_sim_environment SOURCES test/sim/test_environment.cpp LIBS prospec_sim)
prospec_add_gtest(test_sim_observations SOURCES test/sim/test_observations.cpp LIBS prospec_sim)
prospec_add_gtest(test_sim_stepping SOURCES test/sim/test_stepping.cpp LIBS prospec_sim)
# OSMesa and EGL render the same pixels (each backend in its own child process).
prospec_add_gtest(test_sim_render_backends SOURCES test/sim/test_render_backends.cpp
  LIBS prospec_sim)

# URDF forward kinematics (urdfdom, Eigen): a separate library so prospec_sim needs no urdfdom.
find_package(urdfdom QUIET)
if(urdfdom_FOUND)
  add_library(prospec_sim_urdf src/sim/urdf_kinematics.cpp)
  target_include_directories(prospec_sim_urdf PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_include_directories(prospec_sim_urdf SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
  target_link_libraries(prospec_sim_urdf PRIVATE ${urdfdom_LIBRARIES} Eigen3::Eigen)
  target_link_libraries(prospec_sim_urdf PRIVATE prospec_warnings)
  install(TARGETS prospec_sim_urdf
    ARCHIVE DESTINATION ${PROSPEC_LIB_DESTINATION}
    LIBRARY DESTINATION ${PROSPEC_LIB_DESTINATION})
  prospec_add_gtest(test_sim_urdf SOURCES test/sim/test_urdf.cpp
    LIBS prospec_sim_urdf prospec_sim)
else()
  message(STATUS "prospec: no urdfdom, prospec_sim_urdf and its test (test_sim_urdf) are not built")
endif()

# Raw in-process simulator throughput (docs/studies/simulator.md, scripts/bench_sim.sh).
add_executable(prospec_sim_benchmark bench/sim_benchmark.cpp)
target_link_libraries(prospec_sim_benchmark prospec_sim CLI11::CLI11)
target_link_libraries(prospec_sim_benchmark prospec_warnings)
install(TARGETS prospec_sim_benchmark RUNTIME DESTINATION ${PROSPEC_BIN_DESTINATION})
