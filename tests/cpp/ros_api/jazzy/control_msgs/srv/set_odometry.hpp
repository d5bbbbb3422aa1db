// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): control_msgs/srv/SetOdometry, which
// control_msgs ships from 5.8 (Jazzy) on and Humble's 4.x does not: on the include path of the
// Jazzy compiles only, so that the adapter's __has_include switch is exercised both ways.
#ifndef ROS_API__CONTROL_MSGS__SRV__SET_ODOMETRY_HPP_
#define ROS_API__CONTROL_MSGS__SRV__SET_ODOMETRY_HPP_

#include <string>

namespace control_msgs::srv
{
struct SetOdometry
{
  struct Request
  {
    double x = 0.0;
    double y = 0.0;
    double z = 0.0;
    double roll = 0.0;
    double pitch = 0.0;
    double yaw = 0.0;
  };
  struct Response
  {
    bool success = false;
    std::string message;
  };
};
}  // namespace control_msgs::srv

#endif  // ROS_API__CONTROL_MSGS__SRV__SET_ODOMETRY_HPP_
