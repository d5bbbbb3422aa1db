# Property, allocation and sanitizer builds of the generated controller cores (no ROS).
# Used by tests/properties/test_core_properties.py; see tests/properties/README.md.
#
#   cmake -S tests/cpp/properties -B BUILD [-DROBOTS="omnicar;quadruped"] [-DSANITIZE=ON]
#         [-DCORE_TESTS=ON] [-DMUTANTS="name|<pkg>_controller|/include/dir;..."]
#   cmake --build BUILD -j && BUILD/core_properties_<robot> --seed 1 --sequences 25000
#
# Targets per robot: core_properties_<robot> (the harness compiled against that robot's
# core.hpp), alloc_count_<robot> (not with SANITIZE: it interposes malloc) and, with
# CORE_TESTS=ON, test_core_<robot> (the package's generated GoogleTests test/test_*.cpp).
# MUTANTS builds core_properties_mutant_<name> (alloc_count_mutant_<name> for names starting
# with alloc_) against a modified copy of a core: tests/properties proves with them that the
# checks can fail.
cmake_minimum_required(VERSION 3.16)
project(mulinex_core_properties LANGUAGES CXX)

get_filename_component(_default_generated "${CMAKE_CURRENT_SOURCE_DIR}/../../../generated" ABSOLUTE)
set(GENERATED_DIR "${_default_generated}" CACHE PATH "the generated/ tree")
set(ROBOTS "" CACHE STRING "robots to build (default: every generated/<r>/<r>_controller)")
set(MUTANTS "" CACHE STRING "name|package|include_dir entries: harness builds against modified cores")
option(SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CORE_TESTS "also build each robot's generated test/test_*.cpp (GoogleTest)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

if(NOT ROBOTS)
  file(GLOB _cores "${GENERATED_DIR}/*/*_controller/include/*_controller/core.hpp")
  foreach(_core IN LISTS _cores)
    string(REGEX REPLACE "^.*/([a-z0-9_]+)_controller/include/[a-z0-9_]+_controller/core\\.hpp$" "\\1" _robot "${_core}")
    list(APPEND ROBOTS "${_robot}")
  endforeach()
  list(SORT ROBOTS)
endif()
if(NOT ROBOTS AND NOT MUTANTS)
  message(FATAL_ERROR "no generated cores under ${GENERATED_DIR}")
endif()

set(_warnings -Wall -Wextra -Wpedantic -Werror)
set(_sanitize -g1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)

# Warnings always; `plain_opt`, or the sanitizers at `sanitized_opt` (the harness runs many
# cycles: -O1, ASan's recommended level; GoogleTest files compile 3x faster at -O0 and run in
# ms). Mutants are built at -O0: they compile twice as fast and stop at their first failure.
function(mulinex_flags target sanitized_opt plain_opt)
  target_compile_options(${target} PRIVATE ${_warnings})
  if(SANITIZE)
    target_compile_options(${target} PRIVATE ${sanitized_opt} ${_sanitize})
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  else()
    target_compile_options(${target} PRIVATE ${plain_opt})
  endif()
endfunction()

# The harness against one core: namespace <package>::core, header <package>/core.hpp.
function(mulinex_harness target robot package include_dir plain_opt)
  if(NOT EXISTS "${include_dir}/${package}/core.hpp")
    message(FATAL_ERROR "${include_dir}/${package}/core.hpp does not exist")
  endif()
  add_executable(${target} core_properties.cpp)
  target_include_directories(${target} PRIVATE "${include_dir}")
  target_compile_definitions(${target} PRIVATE
    "MULINEX_NAMESPACE=${package}"
    "MULINEX_CORE_HEADER=\"${package}/core.hpp\""
    "MULINEX_ROBOT=\"${robot}\"")
  mulinex_flags(${target} -O1 ${plain_opt})
endfunction()

# The allocation check against one core (it replaces operator new and interposes malloc).
function(mulinex_alloc target robot package include_dir)
  add_executable(${target} alloc_count.cpp)
  target_include_directories(${target} PRIVATE "${include_dir}")
  target_compile_definitions(${target} PRIVATE
    "MULINEX_NAMESPACE=${package}"
    "MULINEX_CORE_HEADER=\"${package}/core.hpp\""
    "MULINEX_ROBOT=\"${robot}\"")
  mulinex_flags(${target} -O1 -O2)
endfunction()

if(CORE_TESTS)
  find_package(GTest REQUIRED)
endif()

foreach(robot IN LISTS ROBOTS)
  set(_pkg "${robot}_controller")
  set(_dir "${GENERATED_DIR}/${robot}/${_pkg}")
  mulinex_harness(core_properties_${robot} ${robot} ${_pkg} "${_dir}/include" -O2)
  if(NOT SANITIZE)
    mulinex_alloc(alloc_count_${robot} ${robot} ${_pkg} "${_dir}/include")
  endif()
  if(CORE_TESTS)
    file(GLOB _tests "${_dir}/test/test_*.cpp")
    # test_load_<controller>.cpp loads the plugin into a controller_manager: a ROS test
    list(FILTER _tests EXCLUDE REGEX "/test_load_[^/]*\\.cpp$")
    add_executable(test_core_${robot} ${_tests})
    target_include_directories(test_core_${robot} PRIVATE "${_dir}/include" "${_dir}/test")
    target_link_libraries(test_core_${robot} PRIVATE GTest::gtest_main)
    mulinex_flags(test_core_${robot} -O0 -O2)
  endif()
endforeach()

foreach(_entry IN LISTS MUTANTS)
  string(REPLACE "|" ";" _parts "${_entry}")
  list(LENGTH _parts _n)
  if(NOT _n EQUAL 3)
    message(FATAL_ERROR "MUTANTS entry '${_entry}' is not name|package|include_dir")
  endif()
  list(GET _parts 0 _name)
  list(GET _parts 1 _pkg)
  list(GET _parts 2 _inc)
  string(REGEX REPLACE "_controller$" "" _robot "${_pkg}")
  if(_name MATCHES "^alloc_")
    mulinex_alloc(alloc_count_mutant_${_name} ${_robot} ${_pkg} "${_inc}")
  else()
    mulinex_harness(core_properties_mutant_${_name} ${_robot} ${_pkg} "${_inc}" -O0)
  endif()
endforeach()
