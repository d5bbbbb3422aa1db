# Control-loop benchmark of the generated controllers (see ../README.md).
#
#   cmake -S benchmarks/control_loop -B BUILD [-DMULINEX_GENERATED=generated]
#   cmake --build BUILD && BUILD/control_loop_bench
#
# One translation unit per generated robot, written at build time by extract_adapter.py from
# generated/<robot>/<robot>_controller (adapter code pasted verbatim, core included).
cmake_minimum_required(VERSION 3.16)
project(mulinex_control_loop_bench LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)  # -O3 -DNDEBUG, as a ROS 2 release build
endif()

find_package(benchmark REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)

get_filename_component(_default_generated "${CMAKE_CURRENT_SOURCE_DIR}/../../generated" ABSOLUTE)
set(MULINEX_GENERATED "${_default_generated}" CACHE PATH "the generated/ tree to benchmark")
set(MULINEX_PYTHON "${Python3_EXECUTABLE}" CACHE FILEPATH "Python with PyYAML for the extraction")

# The real ROS 2 Jazzy message structs the publishing variants fill (messages.py: the PyPI
# wheels' headers, the rest generated with their rosidl_generator_cpp), written into the build.
execute_process(
  COMMAND "${MULINEX_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/messages.py"
          --generated "${MULINEX_GENERATED}" --out "${CMAKE_CURRENT_BINARY_DIR}/messages"
  OUTPUT_VARIABLE _message_dirs
  RESULT_VARIABLE _messages_rc)
if(NOT _messages_rc EQUAL 0)
  message(FATAL_ERROR "messages.py failed: no real message headers for the publishing variants")
endif()
string(STRIP "${_message_dirs}" _message_dirs)
string(REPLACE "\n" ";" MESSAGE_INCLUDES "${_message_dirs}")

file(GLOB _cores "${MULINEX_GENERATED}/*/*_controller/include/*_controller/core.hpp")
set(ROBOTS "")
set(ROBOT_SOURCES "")
set(ROBOT_INCLUDES "")
set(_list "")
foreach(core IN LISTS _cores)
  string(REGEX REPLACE "^.*/([a-z0-9_]+)_controller/include/.*$" "\\1" robot "${core}")
  set(pkg "${MULINEX_GENERATED}/${robot}/${robot}_controller")
  if(NOT EXISTS "${pkg}/src/${robot}_controller.cpp")
    continue()
  endif()
  list(APPEND ROBOTS ${robot})
  set(out "${CMAKE_CURRENT_BINARY_DIR}/robots/bench_${robot}.cpp")
  add_custom_command(
    OUTPUT "${out}"
    COMMAND "${MULINEX_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/extract_adapter.py"
            --generated "${MULINEX_GENERATED}" --robot ${robot} --out "${out}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/extract_adapter.py"
            "${pkg}/src/${robot}_controller.cpp"
            "${pkg}/include/${robot}_controller/${robot}_controller.hpp"
            "${pkg}/include/${robot}_controller/core.hpp"
            "${pkg}/config/${robot}_controllers.yaml"
    COMMENT "benchmark adapter model of ${robot}"
    VERBATIM)
  list(APPEND ROBOT_SOURCES "${out}")
  list(APPEND ROBOT_INCLUDES "${pkg}/include")
  string(APPEND _list " X(${robot})")
endforeach()
if(NOT ROBOTS)
  message(FATAL_ERROR "no generated controller packages under ${MULINEX_GENERATED}")
endif()
message(STATUS "control-loop benchmark robots: ${ROBOTS}")
file(WRITE "${CMAKE_CURRENT_BINARY_DIR}/robots/robots.inc.tmp"
  "// Written by CMake.\n#define MULINEX_BENCH_ROBOTS(X)${_list}\n")
configure_file("${CMAKE_CURRENT_BINARY_DIR}/robots/robots.inc.tmp"
  "${CMAKE_CURRENT_BINARY_DIR}/robots/robots.inc" COPYONLY)

add_executable(control_loop_bench
  main.cpp
  generic_controller.cpp
  alloc_counter.cpp
  ${ROBOT_SOURCES})
# The real messages first: the minimal ROS API below also has a builtin_interfaces/msg/time.hpp.
target_include_directories(control_loop_bench PRIVATE
  "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_BINARY_DIR}/robots" ${MESSAGE_INCLUDES}
  "${CMAKE_CURRENT_SOURCE_DIR}/../../tests/cpp/ros_api" ${ROBOT_INCLUDES})
# -g only adds line tables (for callgrind --dump-instr=yes annotations); code is unchanged.
target_compile_options(control_loop_bench PRIVATE -g -Wall -Wextra)
find_package(Threads REQUIRED)
target_link_libraries(control_loop_bench PRIVATE benchmark::benchmark Threads::Threads)
