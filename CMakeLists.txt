cmake_minimum_required(VERSION 3.16)
project(sorts)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS
  roscpp rospy roslib std_msgs geometry_msgs visualization_msgs message_generation dynamic_reconfigure)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(ZLIB REQUIRED)
# FCL (Debian libfcl-dev) for the planner's separation checks.
find_package(fcl REQUIRED)
# catkin sets PYTHON_VERSION; tell pybind11 to use the same interpreter explicitly.
set(PYBIND11_PYTHON_VERSION ${PYTHON_VERSION})
find_package(pybind11 REQUIRED)

catkin_python_setup()

add_message_files(FILES
  AircraftState.msg
  Traffic.msg
  AircraftCommand.msg
  IntentNode.msg
  SimStatus.msg
  PlannerDecision.msg
  Event.msg)
add_service_files(FILES
  IntentQuery.srv
  SpawnAircraft.srv
  RemoveAircraft.srv
  ResetSimulation.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)
# dynamic_reconfigure for the planner node (c1, c2, budget, separation).
generate_dynamic_reconfigure_options(cfg/PlannerNode.cfg)

# ---- LCM types for the event log (lcm-gen at build time) -----------------------
find_program(LCM_GEN lcm-gen REQUIRED)
set(SORTS_LCM_TYPES aircraft_state_t traffic_t command_t planner_decision_t event_t)
set(SORTS_LCM_PY_DIR ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_PYTHON_DESTINATION})
set(SORTS_LCM_FILES)
set(SORTS_LCM_OUTPUTS ${SORTS_LCM_PY_DIR}/sorts_lcm/__init__.py)
foreach(t ${SORTS_LCM_TYPES})
  list(APPEND SORTS_LCM_FILES ${PROJECT_SOURCE_DIR}/lcm/${t}.lcm)
  list(APPEND SORTS_LCM_OUTPUTS ${SORTS_LCM_PY_DIR}/sorts_lcm/${t}.py)
endforeach()
add_custom_command(OUTPUT ${SORTS_LCM_OUTPUTS}
  COMMAND ${CMAKE_COMMAND} -E remove_directory ${SORTS_LCM_PY_DIR}/sorts_lcm
  COMMAND ${LCM_GEN} -p --ppath ${SORTS_LCM_PY_DIR} ${SORTS_LCM_FILES}
  DEPENDS ${SORTS_LCM_FILES}
  COMMENT "lcm-gen: Python LCM types (sorts_lcm)")
add_custom_target(sorts_lcm_types ALL DEPENDS ${SORTS_LCM_OUTPUTS})
install(DIRECTORY ${SORTS_LCM_PY_DIR}/sorts_lcm DESTINATION ${CATKIN_GLOBAL_PYTHON_DESTINATION})

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES sorts_core
  CATKIN_DEPENDS message_runtime roscpp rospy roslib std_msgs geometry_msgs visualization_msgs dynamic_reconfigure
  DEPENDS EIGEN3)

# ---- The planner core: plain C++17, no ROS types --------------------------------
add_library(sorts_core STATIC
  src/primitive_library.cpp
  src/airport.cpp
  src/config_yaml.cpp
  src/yaml_document.cpp
  src/reference_path.cpp
  src/cost_map.cpp
  src/situation.cpp
  src/trajectory.cpp
  src/tcpa.cpp
  src/separation.cpp
  src/search_tree.cpp
  src/mcts_planner.cpp
  src/baseline_planner.cpp
  src/planner_config_yaml.cpp
  src/models.cpp)
target_include_directories(sorts_core PUBLIC include ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(sorts_core PUBLIC yaml-cpp ZLIB::ZLIB fcl)
set_target_properties(sorts_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Fixture-grade analytic evaluators (intent, value, polyline reference) for the
# planner's tests and benchmark; not installed, not the project's models.
add_library(sorts_standins STATIC src/standin_models.cpp)
target_link_libraries(sorts_standins PUBLIC sorts_core)

# The planner benchmark: prints one JSON object (simulations/s, latency) for
# fixed 2-, 3- and 4-aircraft situations with the stand-in evaluators.

# ---- The roscpp planner node: a thin adapter over the core ---------------------------
# ROS types stay here (intent service client, node); sorts_core has none.
add_executable(sorts_planner src/planner_node.cpp src/intent_client.cpp)
target_include_directories(sorts_planner PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(sorts_planner sorts_core ${catkin_LIBRARIES})
add_dependencies(sorts_planner ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

# The planner benchmark: prints one JSON object (simulations/s, latency) for
# fixed 2-, 3- and 4-aircraft situations with the stand-in evaluators, and
# with the real evaluators and the intent service (/intent/query) when it
# can reach or start one.
add_executable(planner_bench src/planner_bench.cpp src/intent_client.cpp)
target_include_directories(planner_bench PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(planner_bench sorts_standins sorts_core ${catkin_LIBRARIES})
target_compile_definitions(planner_bench PRIVATE SORTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(planner_bench ${PROJECT_NAME}_generate_messages_cpp)

# ---- sorts._core: the core seen from Python --------------------------------------
# Built into the devel space's Python package (for tests from the build tree)
# and installed next to the rest of the `sorts` Python package.
pybind11_add_module(_core src/python_bindings.cpp src/python_bindings_maps.cpp)
target_link_libraries(_core PRIVATE sorts_core)
set_target_properties(_core PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CATKIN_DEVEL_PREFIX}/${CATKIN_PACKAGE_PYTHON_DESTINATION})

# ---- Install ----------------------------------------------------------------------
install(TARGETS sorts_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS planner_bench sorts_planner RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(TARGETS _core LIBRARY DESTINATION ${CATKIN_PACKAGE_PYTHON_DESTINATION})
# The stand-in evaluators are for tests and the benchmark only: not installed.
install(DIRECTORY include/sorts/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION}
  PATTERN "standin_models.h" EXCLUDE)
install(DIRECTORY config launch rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# Nodes keep `#!/usr/bin/env python3` so they run on the interpreter first on
# PATH: the project's venv (Debian's python3 plus torch), see the Makefile.
install(PROGRAMS
  scripts/airport_markers
  scripts/flight_sim
  scripts/traffic_markers
  scripts/event_logger
  scripts/episode_manager
  scripts/intent_service
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- Tests ------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  set(SORTS_TEST_DEFS SORTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # One gtest binary per file; every test may use the stand-in evaluators.
  foreach(t test_primitive_library test_airport test_reference_path test_cost_map test_models
            test_search_tree test_separation test_tcpa test_mcts_planner test_baseline_planner
            test_planner_config)
    catkin_add_gtest(${t} test/gtest/${t}.cpp)
    target_link_libraries(${t} sorts_standins sorts_core gtest_main)
    target_compile_definitions(${t} PRIVATE ${SORTS_TEST_DEFS})
  endforeach()

  add_rostest(test/rostest/airport_markers.test)
  add_rostest(test/rostest/flight_sim_scripted.test)
  add_rostest(test/rostest/flight_sim_lockstep.test)
  add_rostest(test/rostest/screenshot.test)
  add_rostest(test/rostest/event_log.test)
  add_rostest(test/rostest/planner_node.test)
  add_rostest(test/rostest/intent_fallback.test)
  add_rostest(test/rostest/planner_input.test)
  add_rostest(test/rostest/closed_loop_landing.test)
  add_rostest(test/rostest/self_play_pair.test)
  add_rostest(test/rostest/self_play_four.test)
  add_rostest(test/rostest/self_play_scripted.test)
  add_rostest(test/rostest/intent_service.test)
endif()
