# Fails when a file of the ROS-free planner core includes a ROS header.
#
#   cmake -DARGS_FILE=<build>/check_ros_free_args.cmake [-DFILES=<file;...>] -P check_ros_free.cmake
#
# ARGS_FILE (written by CMakeLists.txt) sets CXX, INCLUDES, FORBIDDEN and
# CORE_FILES; FILES defaults to CORE_FILES.
#
# On Debian, ROS headers sit in /usr/include beside every other library's, so
# leaving the ROS include paths off the core's target proves nothing: the
# compiler would find <ros/ros.h> anyway. This asks the preprocessor for every
# header each file pulls in (-M, system headers too; -MG so that a header of
# another library not on INCLUDES is no error) and refuses any under a
# FORBIDDEN folder: a ROS package's include folder or the generated messages.
if(DEFINED ARGS_FILE)
  include(${ARGS_FILE})
endif()
if(NOT DEFINED FILES AND DEFINED CORE_FILES)
  set(FILES ${CORE_FILES})
endif()
foreach(var CXX INCLUDES FORBIDDEN FILES)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_ros_free.cmake: -D${var}=... is required")
  endif()
endforeach()
set(flags -std=c++17 -x c++ -M -MG)
foreach(dir ${INCLUDES})
  list(APPEND flags -I${dir})
endforeach()
# The forbidden folders are searched last, so that a ROS header the core could
# only reach through a ROS include path (e.g. a generated message) shows too.
foreach(dir ${FORBIDDEN})
  list(APPEND flags -idirafter ${dir})
endforeach()
set(failures "")
foreach(file ${FILES})
  execute_process(COMMAND ${CXX} ${flags} ${file} OUTPUT_VARIABLE deps ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "check_ros_free: the preprocessor failed on ${file}:\n${err}")
  endif()
  string(REPLACE "\\\n" " " deps "${deps}")
  string(REGEX REPLACE "^[^:]*:" "" deps "${deps}")
  separate_arguments(deps UNIX_COMMAND "${deps}")
  foreach(dep ${deps})
    get_filename_component(dep "${dep}" REALPATH)
    foreach(dir ${FORBIDDEN})
      get_filename_component(dir "${dir}" REALPATH)
      string(FIND "${dep}" "${dir}/" at)
      if(at EQUAL 0)
        string(APPEND failures "\n  ${file} includes ${dep} (ROS: under ${dir})")
      endif()
    endforeach()
  endforeach()
endforeach()
if(failures)
  message(FATAL_ERROR "the planner core must not include ROS headers (keep ROS in src/node/):${failures}")
endif()
list(LENGTH FILES n)
message(STATUS "check_ros_free: ${n} core files include no ROS header")
