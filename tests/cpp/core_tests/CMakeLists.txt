# Builds the GoogleTests of one generated controller core (test/test_*.cpp) against the
# package's include/ directory, without ROS. Used by tests/generation/test_core_cpp.py:
#
#   cmake -S tests/cpp/core_tests -B BUILD -DPACKAGE_DIR=generated/<robot>/<robot>_controller
#         [-DSANITIZE=ON]
#   cmake --build BUILD && BUILD/test_core
cmake_minimum_required(VERSION 3.16)
project(mulinex_core_tests LANGUAGES CXX)

if(NOT DEFINED PACKAGE_DIR)
  message(FATAL_ERROR "pass -DPACKAGE_DIR=<generated/<robot>/<robot>_controller>")
endif()
get_filename_component(PACKAGE_DIR "${PACKAGE_DIR}" ABSOLUTE)
file(GLOB CORE_TEST_SOURCES "${PACKAGE_DIR}/test/test_*.cpp")
# test_load_<controller>.cpp loads the plugin into a controller_manager: a ROS test
list(FILTER CORE_TEST_SOURCES EXCLUDE REGEX "/test_load_[^/]*\\.cpp$")
if(NOT CORE_TEST_SOURCES OR NOT IS_DIRECTORY "${PACKAGE_DIR}/include")
  message(FATAL_ERROR "${PACKAGE_DIR} has no test/test_*.cpp and include/")
endif()
option(SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(GTest REQUIRED)

add_executable(test_core ${CORE_TEST_SOURCES})
target_include_directories(test_core PRIVATE "${PACKAGE_DIR}/include" "${PACKAGE_DIR}/test")
target_compile_options(test_core PRIVATE
  -Wall -Wextra -Wpedantic -Werror -Wconversion -Wshadow)
target_link_libraries(test_core PRIVATE GTest::gtest_main)
if(SANITIZE)
  # -O0: with the sanitizers, optimising this GoogleTest-heavy file costs 5-10x the time.
  target_compile_options(test_core PRIVATE
    -O0 -g -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(test_core PRIVATE -fsanitize=address,undefined)
else()
  # Optimised, so that the flow-based warnings (-Wmaybe-uninitialized, ...) are active too.
  target_compile_options(test_core PRIVATE -O2)
endif()
