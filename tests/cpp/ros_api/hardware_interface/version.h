// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): hardware_interface/version.h, as
// ament_generate_version_header writes it. -DROS_API_DISTRO_JAZZY selects a Jazzy release
// (4.x, with get_optional() and a bool set_value()), else a Humble one (2.x).
#ifndef ROS_API__HARDWARE_INTERFACE__VERSION_H_
#define ROS_API__HARDWARE_INTERFACE__VERSION_H_

#if defined(ROS_API_DISTRO_JAZZY)
// -DROS_API_JAZZY_MINOR=46 selects a Jazzy release from 4.44 on (the chainable controller's
// on_export_reference_interfaces() deprecated, on_export_reference_interfaces_list() added).
#ifndef ROS_API_JAZZY_MINOR
#define ROS_API_JAZZY_MINOR 33
#endif
#define HARDWARE_INTERFACE_VERSION_MAJOR 4
#define HARDWARE_INTERFACE_VERSION_MINOR ROS_API_JAZZY_MINOR
#define HARDWARE_INTERFACE_VERSION_PATCH 0
#else
#define HARDWARE_INTERFACE_VERSION_MAJOR 2
#define HARDWARE_INTERFACE_VERSION_MINOR 50
#define HARDWARE_INTERFACE_VERSION_PATCH 0
#endif

#define HARDWARE_INTERFACE_VERSION_GTE(major, minor, patch)                                         \
  ((major < HARDWARE_INTERFACE_VERSION_MAJOR) ? true                                               \
   : (major > HARDWARE_INTERFACE_VERSION_MAJOR) ? false                                            \
   : (minor < HARDWARE_INTERFACE_VERSION_MINOR) ? true                                             \
   : (minor > HARDWARE_INTERFACE_VERSION_MINOR) ? false                                            \
   : (patch <= HARDWARE_INTERFACE_VERSION_PATCH))

#endif  // ROS_API__HARDWARE_INTERFACE__VERSION_H_
