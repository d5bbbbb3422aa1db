// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): builtin_interfaces/msg/Time.
#ifndef ROS_API__BUILTIN_INTERFACES__MSG__TIME_HPP_
#define ROS_API__BUILTIN_INTERFACES__MSG__TIME_HPP_

#include <cstdint>

namespace builtin_interfaces::msg
{
struct Time
{
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};
}  // namespace builtin_interfaces::msg

#endif  // ROS_API__BUILTIN_INTERFACES__MSG__TIME_HPP_
