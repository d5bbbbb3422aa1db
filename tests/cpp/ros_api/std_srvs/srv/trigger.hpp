// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): std_srvs/srv/Trigger (an empty request;
// rosidl gives an empty message one placeholder member).
#ifndef ROS_API__STD_SRVS__SRV__TRIGGER_HPP_
#define ROS_API__STD_SRVS__SRV__TRIGGER_HPP_

#include <cstdint>
#include <string>

namespace std_srvs::srv
{
struct Trigger
{
  struct Request
  {
    std::uint8_t structure_needs_at_least_one_member = 0;
  };
  struct Response
  {
    bool success = false;
    std::string message;
  };
};
}  // namespace std_srvs::srv

#endif  // ROS_API__STD_SRVS__SRV__TRIGGER_HPP_
