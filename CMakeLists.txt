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
  LandAircraft.srv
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

# Sourcing the workspace is all a user does: an environment hook puts the
# project's venv (Debian's python3 plus torch) first on PATH, where the
# Python nodes' `#!/usr/bin/env python3` looks (cmake/env-hooks).
set(SORTS_VENV_BIN "${PROJECT_SOURCE_DIR}/.venv/bin")
catkin_add_env_hooks(50.sorts_venv SHELLS sh DIRECTORY ${PROJECT_SOURCE_DIR}/cmake/env-hooks)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES sorts_core
  CATKIN_DEPENDS message_runtime roscpp rospy roslib std_msgs geometry_msgs visualization_msgs dynamic_reconfigure
  DEPENDS EIGEN3)

# ---- The planner core (src/core/): plain C++17, no ROS types -------------------
# Public headers in include/sorts/; private ones beside their sources.
add_library(sorts_core STATIC
  src/core/primitive_library.cpp
  src/core/airport.cpp
  src/core/landing.cpp
  src/core/departure.cpp
  src/core/config_yaml.cpp
  src/core/yaml_document.cpp
  src/core/reference_path.cpp
  src/core/pattern_circuit.cpp
  src/core/landing_sequence.cpp
  src/core/cost_map.cpp
  src/core/situation.cpp
  src/core/trajectory.cpp
  src/core/tcpa.cpp
  src/core/traffic_tracks.cpp
  src/core/separation.cpp
  src/core/cornered_escape.cpp
  src/core/terrain_clearance.cpp
  src/core/pattern_speed.cpp
  src/core/field_crossing.cpp
  src/core/search_tree.cpp
  src/core/mcts_planner.cpp
  src/core/baseline_planner.cpp
  src/core/planner_config_yaml.cpp
  src/core/models.cpp)
target_include_directories(sorts_core PUBLIC include ${EIGEN3_INCLUDE_DIRS})
target_link_libraries(sorts_core PUBLIC yaml-cpp ZLIB::ZLIB fcl)
set_target_properties(sorts_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The core stays ROS-free, checked at every build: Debian installs ROS headers
# in /usr/include, so only a look at what each core file includes can tell.
# Forbidden: this package's generated messages and the include folder of every
# ROS 1 (catkin) package under the prefixes catkin searches, and include/ros
# (roscpp's and roscpp_core's headers, the one folder not named after its package).
set(SORTS_ROS_INCLUDE_DIRS ${CATKIN_DEVEL_PREFIX}/include)
foreach(dir ${catkin_INCLUDE_DIRS})
  if(NOT dir IN_LIST CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES)
    list(APPEND SORTS_ROS_INCLUDE_DIRS ${dir})
  endif()
endforeach()
foreach(prefix ${CMAKE_PREFIX_PATH} /usr)
  if(IS_DIRECTORY ${prefix}/include/ros)
    list(APPEND SORTS_ROS_INCLUDE_DIRS ${prefix}/include/ros)
  endif()
  file(GLOB manifests ${prefix}/share/*/package.xml)
  foreach(manifest ${manifests})
    get_filename_component(pkg_dir ${manifest} DIRECTORY)
    get_filename_component(pkg ${pkg_dir} NAME)
    file(READ ${manifest} text)
    if(NOT pkg STREQUAL PROJECT_NAME AND IS_DIRECTORY ${prefix}/include/${pkg}
       AND text MATCHES "<buildtool_depend[^>]*>[ \t\n]*catkin[ \t\n]*<")
      list(APPEND SORTS_ROS_INCLUDE_DIRS ${prefix}/include/${pkg})
    endif()
  endforeach()
endforeach()
list(REMOVE_DUPLICATES SORTS_ROS_INCLUDE_DIRS)
file(GLOB SORTS_CORE_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.cpp
  ${PROJECT_SOURCE_DIR}/src/core/*.h ${PROJECT_SOURCE_DIR}/include/sorts/*.h)
# The check's arguments in a file, so that a test can run the same check on a
# file that does include ROS and see it fail (test/python/test_layout.py).
set(SORTS_ROS_FREE_ARGS ${CMAKE_BINARY_DIR}/check_ros_free_args.cmake)
file(WRITE ${SORTS_ROS_FREE_ARGS}
  "set(CXX \"${CMAKE_CXX_COMPILER}\")\n"
  "set(INCLUDES \"${PROJECT_SOURCE_DIR}/include;${EIGEN3_INCLUDE_DIRS}\")\n"
  "set(FORBIDDEN \"${SORTS_ROS_INCLUDE_DIRS}\")\n"
  "set(CORE_FILES \"${SORTS_CORE_FILES}\")\n")
add_custom_target(sorts_core_ros_free ALL
  COMMAND ${CMAKE_COMMAND} -DARGS_FILE=${SORTS_ROS_FREE_ARGS} -P ${PROJECT_SOURCE_DIR}/cmake/check_ros_free.cmake
  DEPENDS ${SORTS_CORE_FILES}
  COMMENT "check: the planner core (src/core/, include/sorts/) includes no ROS header")
add_dependencies(sorts_core sorts_core_ros_free)

# Fixture-grade analytic evaluators (intent, value, polyline reference) for the
# planner's tests and benchmark; not installed, not the project's models.
add_library(sorts_standins STATIC src/standins/standin_models.cpp)
target_include_directories(sorts_standins PUBLIC src/standins)
target_link_libraries(sorts_standins PUBLIC sorts_core)

# ---- The ROS adapters (src/node/): thin over the core ----------------------------
# ROS types live here only: the intent service client and the roscpp planner node.
add_library(sorts_intent_client STATIC src/node/intent_client.cpp)
target_include_directories(sorts_intent_client PUBLIC src/node ${catkin_INCLUDE_DIRS})
target_link_libraries(sorts_intent_client PUBLIC sorts_core ${catkin_LIBRARIES})
add_dependencies(sorts_intent_client ${PROJECT_NAME}_generate_messages_cpp)

add_executable(sorts_planner src/node/planner_node.cpp)
target_link_libraries(sorts_planner sorts_intent_client)
add_dependencies(sorts_planner ${PROJECT_NAME}_generate_messages_cpp ${PROJECT_NAME}_gencfg)

# ---- The planner benchmark (src/bench/) --------------------------------------------
# Prints one JSON object (simulations/s, latency) for fixed 2-, 3- and
# 4-aircraft situations with the stand-in evaluators, and with the real
# evaluators and the intent service (/intent/query) when it can reach or start one.
add_executable(planner_bench src/bench/planner_bench.cpp)
target_link_libraries(planner_bench sorts_standins sorts_intent_client)
target_compile_definitions(planner_bench PRIVATE SORTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ---- sorts._core (src/python/): the core seen from Python -------------------------
# Built into the devel space's Python package (for tests from the build tree)
# and installed next to the rest of the `sorts` Python package.
pybind11_add_module(_core src/python/bindings.cpp src/python/bindings_maps.cpp src/python/bindings_landing.cpp
  src/python/bindings_departure.cpp src/python/bindings_field_crossing.cpp)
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
install(DIRECTORY include/sorts/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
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
  scripts/teleop_keyboard
  scripts/teleop_joystick
  scripts/teleop_gamepad
  scripts/pilot_view
  scripts/pilot_model
  scripts/user_study
  scripts/launch_message
  scripts/adsb_layer
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- Tests ------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  set(SORTS_TEST_DEFS SORTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # One gtest binary per file; every test may use the stand-in evaluators.
  foreach(t test_primitive_library test_airport test_reference_path test_cost_map test_models
            test_search_tree test_separation test_tcpa test_mcts_planner test_baseline_planner
            test_planner_config test_landing test_traffic_tracks test_departure test_terrain_clearance
            test_pattern_speed test_field_crossing test_cornered_escape)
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
  add_rostest(test/rostest/intent_slow.test)
  add_rostest(test/rostest/sim_restart.test)
  add_rostest(test/rostest/planner_input.test)
  add_rostest(test/rostest/closed_loop_landing.test)
  add_rostest(test/rostest/self_play_pair.test)
  add_rostest(test/rostest/converging_final.test)
  add_rostest(test/rostest/decision_order.test)
  add_rostest(test/rostest/self_play_four.test)
  add_rostest(test/rostest/self_play_scripted.test)
  add_rostest(test/rostest/self_play_human.test)
  add_rostest(test/rostest/intent_service.test)
  add_rostest(test/rostest/repeatable_episode.test)
  add_rostest(test/rostest/teleop.test)
  add_rostest(test/rostest/fly.test)
  add_rostest(test/rostest/fly_pilot_model.test)
  add_rostest(test/rostest/pilot_view_screenshot.test)
  add_rostest(test/rostest/user_study.test)
  add_rostest(test/rostest/planner_failure.test)
  add_rostest(test/rostest/adsb_layer.test)
  add_rostest(test/rostest/self_play_wind.test)
  add_rostest(test/rostest/departures.test)
  add_rostest(test/rostest/self_play_jsbsim.test)
  add_rostest(test/rostest/fly_jsbsim.test)
endif()
