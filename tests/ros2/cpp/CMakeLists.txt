# Plain CMake (no ament) consumer of a built ROS 2 interface package: it sees
# only the installed headers and libraries, as a downstream C++ program would.
cmake_minimum_required(VERSION 3.16)
project(msg_roundtrip CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(MSG_PREFIX "" CACHE PATH "install prefix of the built message package")
set(MSG_PACKAGE "pi3hat_moteus_int_msgs" CACHE STRING "name of the message package")
set(ROS_PREFIX "" CACHE PATH "ament prefix of the ROS 2 wheels (the venv root)")
foreach(var MSG_PREFIX ROS_PREFIX)
  if(NOT IS_DIRECTORY "${${var}}")
    message(FATAL_ERROR "${var} must name an existing folder (got '${${var}}')")
  endif()
endforeach()

# ROS 2 installs every package's headers into include/<package>/.
file(GLOB ros_include_dirs LIST_DIRECTORIES true "${ROS_PREFIX}/include/*")
list(FILTER ros_include_dirs EXCLUDE REGEX "/python[0-9.]*$")

function(ros_library out name prefix)
  find_library(${out} NAMES ${name} PATHS "${prefix}/lib" NO_DEFAULT_PATH REQUIRED)
endfunction()
ros_library(MSG_TYPESUPPORT_CPP ${MSG_PACKAGE}__rosidl_typesupport_cpp "${MSG_PREFIX}")
ros_library(ROSIDL_TYPESUPPORT_CPP rosidl_typesupport_cpp "${ROS_PREFIX}")
ros_library(ROSIDL_RUNTIME_C rosidl_runtime_c "${ROS_PREFIX}")
ros_library(RMW_FASTRTPS_CPP rmw_fastrtps_cpp "${ROS_PREFIX}")
ros_library(RMW rmw "${ROS_PREFIX}")
ros_library(RCUTILS rcutils "${ROS_PREFIX}")

# The wheels' auditwheel-vendored libraries (OpenSSL, tinyxml2, lttng-ust):
# needed to resolve the DDS libraries' own dependencies at link time.  At run
# time they come from LD_LIBRARY_PATH (tools/ros2env.py), which the type
# support dispatch also needs to dlopen the package's fastrtps type support.
file(GLOB vendored_lib_dirs LIST_DIRECTORIES true
  "${ROS_PREFIX}/lib/python3*/site-packages/ros_*.libs")
set(rpath_link "${MSG_PREFIX}/lib" "${ROS_PREFIX}/lib" ${vendored_lib_dirs})
list(JOIN rpath_link ":" rpath_link)

add_executable(msg_roundtrip msg_roundtrip.cpp)
target_link_options(msg_roundtrip PRIVATE "LINKER:-rpath-link,${rpath_link}")
target_compile_options(msg_roundtrip PRIVATE -Wall -Wextra -Werror)
target_compile_definitions(msg_roundtrip PRIVATE MSG_PACKAGE_NAME="${MSG_PACKAGE}")
target_include_directories(msg_roundtrip PRIVATE "${MSG_PREFIX}/include/${MSG_PACKAGE}")
target_include_directories(msg_roundtrip SYSTEM PRIVATE ${ros_include_dirs})
target_link_libraries(msg_roundtrip PRIVATE
  ${MSG_TYPESUPPORT_CPP} ${ROSIDL_TYPESUPPORT_CPP} ${RMW_FASTRTPS_CPP} ${RMW}
  ${ROSIDL_RUNTIME_C} ${RCUTILS})
