// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): std_srvs/srv/SetBool.
#ifndef ROS_API__STD_SRVS__SRV__SET_BOOL_HPP_
#define ROS_API__STD_SRVS__SRV__SET_BOOL_HPP_

#include <string>

namespace std_srvs::srv
{
struct SetBool
{
  struct Request
  {
    bool data = false;
  };
  struct Response
  {
    bool success = false;
    std::string message;
  };
};
}  // namespace std_srvs::srv

#endif  // ROS_API__STD_SRVS__SRV__SET_BOOL_HPP_
