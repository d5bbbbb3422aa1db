// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): an interface handle is a name and a
// pointer to the hardware's double (what StateInterface / CommandInterface hold).
#ifndef ROS_API__HARDWARE_INTERFACE__HANDLE_HPP_
#define ROS_API__HARDWARE_INTERFACE__HANDLE_HPP_

#include <string>
#include <utility>

#include "hardware_interface/version.h"

namespace hardware_interface
{
class Handle
{
public:
  Handle(std::string prefix_name, std::string interface_name, double * value)
  : prefix_name_(std::move(prefix_name)), interface_name_(std::move(interface_name)), value_(value)
  {
  }
  std::string get_name() const { return prefix_name_ + "/" + interface_name_; }
  const std::string & get_prefix_name() const { return prefix_name_; }
  const std::string & get_interface_name() const { return interface_name_; }

protected:
  std::string prefix_name_;
  std::string interface_name_;
  double * value_;
};
}  // namespace hardware_interface

#endif  // ROS_API__HARDWARE_INTERFACE__HANDLE_HPP_
