# core component (learning on libtorch, no ROS): see docs/architecture.md.
# Owned by the CORE engineer, except the PROSPEC block below.

set(PROSPEC_CORE_SOURCES
  src/core/networks.cpp
  src/core/config.cpp
  src/core/replay_buffer.cpp
  src/core/augmentation.cpp
  src/core/sac_learner.cpp
  src/core/acting_model.cpp
  src/core/checkpoint.cpp
  src/core/agent.cpp
)

# ---- PROSPEC block (flow dynamics, planner, ProSpec losses; owned by PROSPEC) ----
# Placeholder written by CORE so the library links before PROSPEC fills it: every PROSPEC
# source that exists is built; without the factory, ProSpec features refuse to start.
foreach(prospec_src latent_dynamics flow_dynamics mlp_dynamics prospective_planner
                    prospec_objective prospec_config prospec_factory)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/${prospec_src}.cpp)
    list(APPEND PROSPEC_CORE_SOURCES src/core/${prospec_src}.cpp)
  endif()
endforeach()
set(PROSPEC_CORE_DEFINITIONS "")
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/core/prospec_factory.cpp)
  set(PROSPEC_CORE_DEFINITIONS PROSPEC_CORE_NO_FACTORY)
endif()
set(PROSPEC_CORE_TESTS "")
# ---- end PROSPEC block ----

add_library(prospec_core STATIC ${PROSPEC_CORE_SOURCES})
target_include_directories(prospec_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(prospec_core SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_link_libraries(prospec_core PUBLIC ${TORCH_LIBRARIES} yaml-cpp Threads::Threads)
target_compile_options(prospec_core PRIVATE ${PROSPEC_WARNINGS})
target_compile_definitions(prospec_core PRIVATE ${PROSPEC_CORE_DEFINITIONS})
set_target_properties(prospec_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

prospec_add_gtest(prospec_core_test
  SOURCES test/core/networks_test.cpp test/core/replay_buffer_test.cpp
          test/core/config_test.cpp
          test/core/checkpoint_test.cpp
  LIBS prospec_core)
prospec_add_gtest(prospec_core_learning_test
  SOURCES test/core/learning_test.cpp
  LIBS prospec_core prospec_sim)


install(TARGETS prospec_core
  ARCHIVE DESTINATION ${PROSPEC_LIB_DESTINATION}
  LIBRARY DESTINATION ${PROSPEC_LIB_DESTINATION}
  RUNTIME DESTINATION ${PROSPEC_BIN_DESTINATION})
