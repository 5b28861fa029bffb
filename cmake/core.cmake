# core component (learning on libtorch, no ROS): see docs/architecture.md.
# Owned by the CORE engineer, except the PROSPEC block below.

set(PROSPEC_CORE_SOURCES
  src/core/networks.cpp
  src/core/convolution_check.cpp  # oneDNN's convolutions against libtorch's reference kernels
  src/core/config.cpp
  src/core/config_field.cpp
  src/core/config_fields.cpp
  src/core/renamed_keys.cpp
  src/core/replay_buffer.cpp
  src/core/augmentation.cpp
  src/core/sac_learner.cpp
  src/core/acting_model.cpp
  src/core/checkpoint.cpp
  src/core/agent.cpp
  src/core/error_text.cpp
  src/core/update_abandon.cpp   # abandoning an update in flight (torch-free)
  src/core/precision_support.cpp  # native bf16 on this CPU (torch-free)
  src/core/csv_rows.cpp         # a resumed run's CSV rows (torch-free)
  src/core/evaluation_log.cpp   # eval.csv, shared by prospec_train and the ROS agent (torch-free)
  src/core/curve_plot.cpp       # eval.png through gnuplot (torch-free)
  src/core/dense_layer.cpp      # packed small-batch layers (torch-free)
  src/core/fast_actor.cpp       # the actor on DenseLayers (torch-free)
  src/core/fast_critic.cpp      # the twin-Q critic on DenseLayers (torch-free)
)

# ---- PROSPEC block (flow dynamics, planner, ProSpec losses; owned by PROSPEC) ----
# The library sources; the tests and the benchmark are in the block at the end of this file.
list(APPEND PROSPEC_CORE_SOURCES
  src/core/latent_dynamics.cpp      # the interface's default rollouts
  src/core/flow_dynamics.cpp        # FlowDynamics (FDM)
  src/core/mlp_dynamics.cpp         # MlpDynamics (ProSpec-MLP)
  src/core/prospective_planner.cpp  # Algorithm 1
  src/core/fast_flow_step.cpp       # one flow step on DenseLayers (torch-free)
  src/core/fast_acting.cpp          # the acting copy's policy and planner on packed weights
  src/core/prospec_objective.cpp    # prediction + cycle-consistency losses
  src/core/prospec_factory.cpp      # make_latent_dynamics / make_prospec_objective / planner
)
set(PROSPEC_CORE_DEFINITIONS "")
set(PROSPEC_CORE_TESTS "")
# ---- end PROSPEC block ----

add_library(prospec_core STATIC ${PROSPEC_CORE_SOURCES})
target_include_directories(prospec_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(prospec_core SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(prospec_core PUBLIC ${TORCH_LIBRARIES} yaml-cpp Threads::Threads
                      PRIVATE ZLIB::ZLIB)
target_link_libraries(prospec_core PRIVATE prospec_warnings)
target_compile_definitions(prospec_core PRIVATE ${PROSPEC_CORE_DEFINITIONS})
set_target_properties(prospec_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Headless tools: core + sim, no ROS. The trainer, and the planner check (what the planner's
# choices are worth in the simulator), over what they share.
add_library(prospec_tools STATIC src/tools/environment_setup.cpp src/tools/planner_diagnostics.cpp
            src/tools/planner_check.cpp src/tools/planner_check_summary.cpp
            src/tools/position_check.cpp)
target_include_directories(prospec_tools PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/tools)
# prospec_agent_runtime: the node's probe head, which the planner check's position check fits.
target_link_libraries(prospec_tools PUBLIC prospec_core prospec_sim prospec_agent_runtime)
target_link_libraries(prospec_tools PRIVATE prospec_warnings)
add_executable(prospec_train src/tools/train_main.cpp)
# prospec_agent_runtime (cmake/ros_agent.cmake, ROS-free): the schedules and the progress line
# the agent node runs by, so that each train.* key means the same in both.
target_link_libraries(prospec_train prospec_tools prospec_agent_runtime CLI11::CLI11)
target_link_libraries(prospec_train prospec_warnings)
add_executable(prospec_planner_check src/tools/planner_check_main.cpp)
target_link_libraries(prospec_planner_check prospec_tools CLI11::CLI11)
target_link_libraries(prospec_planner_check prospec_warnings)

add_executable(prospec_core_benchmark bench/core_benchmark.cpp)
target_link_libraries(prospec_core_benchmark prospec_core CLI11::CLI11)
target_link_libraries(prospec_core_benchmark prospec_warnings)


prospec_add_gtest(prospec_core_test
  SOURCES test/core/networks_test.cpp test/core/convolution_check_test.cpp
          test/core/replay_buffer_test.cpp
          test/core/config_test.cpp
          test/core/checkpoint_test.cpp test/core/prospec_integration_test.cpp
          test/core/sac_learner_test.cpp
          test/core/evaluation_log_test.cpp test/core/curve_plot_test.cpp
  LIBS prospec_core)
prospec_add_gtest(prospec_core_learning_test
  SOURCES test/core/learning_test.cpp
  LIBS prospec_core prospec_sim)
# The pixel update and acting on a CUDA device (skipped without one; scripts/device/gpu_run.sh).
prospec_add_gtest(prospec_core_cuda_test SOURCES test/core/cuda_test.cpp
  LIBS prospec_core prospec_sim)
# The tools' end-to-end tests: bash test/tools/<script> <tool binaries...> <source dir>, 300 s.
function(prospec_add_tool_test name script)
  set(binaries)
  foreach(tool ${ARGN})
    list(APPEND binaries $<TARGET_FILE:${tool}>)
  endforeach()
  add_test(NAME ${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/${script} ${binaries}
            ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300)
endfunction()
# SIGINT / SIGTERM mid-episode: prospec_train stops within seconds and --resume goes on.
prospec_add_tool_test(prospec_train_signal_test train_signal_test.sh prospec_train)
# The same with updates of several seconds, each signal mid-update (abandoned: issue 27).
add_test(NAME prospec_train_signal_slow_updates_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/train_signal_test.sh
          $<TARGET_FILE:prospec_train> ${CMAKE_CURRENT_SOURCE_DIR} slow)
set_tests_properties(prospec_train_signal_slow_updates_test PROPERTIES TIMEOUT 700)
# A run interrupted at an episode boundary and resumed gives the uninterrupted run's episodes.
prospec_add_tool_test(prospec_train_resume_test train_resume_test.sh prospec_train)
# A second run into a live run's --out is refused naming it; the first goes on, intact.
prospec_add_tool_test(prospec_train_run_dir_lock_test train_run_dir_lock_test.sh prospec_train)
# From pixels past the random steps: planning, its diagnostics, eval.csv and eval.png.
prospec_add_tool_test(prospec_train_pixels_test train_pixels_test.sh prospec_train)
# prospec_planner_check on a small trained checkpoint: its self-checks, and the cases whose
# answer is known (t = 0: imagined and real CQ are the same numbers; k = 1: nothing to gain).
prospec_add_tool_test(prospec_planner_check_test planner_check_test.sh prospec_train
  prospec_planner_check)
prospec_add_gtest(planner_check_summary_test SOURCES test/tools/planner_check_summary_test.cpp
  LIBS prospec_tools)
prospec_add_gtest(position_check_test SOURCES test/tools/position_check_test.cpp
  LIBS prospec_tools)


install(TARGETS prospec_core prospec_train prospec_planner_check
  ARCHIVE DESTINATION ${PROSPEC_LIB_DESTINATION}
  LIBRARY DESTINATION ${PROSPEC_LIB_DESTINATION}
  RUNTIME DESTINATION ${PROSPEC_BIN_DESTINATION})

# --- ProSpec components (owned by PROSPEC) ---
prospec_add_gtest(flow_dynamics_test SOURCES test/core/flow_dynamics_test.cpp LIBS prospec_core)
prospec_add_gtest(mlp_dynamics_test SOURCES test/core/mlp_dynamics_test.cpp LIBS prospec_core)
prospec_add_gtest(prospective_planner_test
  SOURCES test/core/prospective_planner_test.cpp LIBS prospec_core)
prospec_add_gtest(dense_layer_test SOURCES test/core/dense_layer_test.cpp LIBS prospec_core)
# FastActing (and through it FastActor, FastCritic, FastFlowStep) against the libtorch path.
prospec_add_gtest(fast_acting_test SOURCES test/core/fast_acting_test.cpp LIBS prospec_core)
prospec_add_gtest(prospec_objective_test
  SOURCES test/core/prospec_objective_test.cpp LIBS prospec_core)
add_executable(prospec_benchmark bench/prospec_benchmark.cpp)
target_link_libraries(prospec_benchmark prospec_core CLI11::CLI11)
target_link_libraries(prospec_benchmark prospec_warnings)
# --- end ProSpec components ---

# The experiment runner: a tiny grid killed half-way resumes and summarises its runs' CSVs.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME prospec_grid_resume
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/test_prospec_grid.py
                   --trainer $<TARGET_FILE:prospec_train>)
  set_tests_properties(prospec_grid_resume PROPERTIES TIMEOUT 900)
  # Every committed grid still sets up as its runs would start: a key renamed or removed since a
  # grid ran would otherwise stop the rerun its figures' commands promise.
  add_test(NAME committed_grids_check
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/prospec_grid.py check
                   ${CMAKE_CURRENT_SOURCE_DIR}/grids --trainer $<TARGET_FILE:prospec_train>)
  set_tests_properties(committed_grids_check PROPERTIES TIMEOUT 900)
  # Issue 26's per-task tables from committed rows (scripts/imagination_table.py).
  add_test(NAME imagination_table
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/test_imagination_table.py)
  # scripts/test.sh's list of skipped gtests, on both gtest versions' XML.
  add_test(NAME list_skipped
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/test_list_skipped.py)
  # docs/RESULTS.md's and the README's tables against the committed rows
  # (scripts/results_tables.py): a figure cannot drift from the rows behind it.
  add_test(NAME results_tables
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/test_results_tables.py)
  # docs/nodes.md and the README's node table against the nodes' code
  # (scripts/node_reference.py): a parameter cannot be added without its line.
  add_test(NAME node_reference
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/tools/test_node_reference.py)
else()
  message(STATUS "prospec: no python3, the tests of prospec_grid_resume, committed_grids_check, imagination_table, list_skipped, results_tables and node_reference are not registered")
endif()
