// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): an interface handle is a name and a
// pointer to the hardware's double (what StateInterface / CommandInterface hold). A
// CommandInterface is also what a chainable controller exports as a reference interface:
// Humble's ReadWriteHandle API (void set_value, get_value); Jazzy's Handle API from 4.18 on,
// where the (prefix, name, double *) constructor is deprecated, set_value returns a
// [[nodiscard]] bool (4.20) and get_optional replaces get_value (4.27).
#ifndef ROS_API__HARDWARE_INTERFACE__HANDLE_HPP_
#define ROS_API__HARDWARE_INTERFACE__HANDLE_HPP_

#include <memory>
#include <optional>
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

class CommandInterface : public Handle
{
public:
#if HARDWARE_INTERFACE_VERSION_GTE(4, 18, 0)
  [[deprecated("Use InterfaceDescription for initializing the Interface")]]
#endif
  CommandInterface(const std::string & prefix_name, const std::string & interface_name, double * value_ptr)
  : Handle(prefix_name, interface_name, value_ptr)
  {
  }
  CommandInterface(const CommandInterface &) = delete;
  CommandInterface(CommandInterface &&) = default;
  using SharedPtr = std::shared_ptr<CommandInterface>;

#if HARDWARE_INTERFACE_VERSION_GTE(4, 20, 0)
  template <typename T>
  [[nodiscard]] bool set_value(const T & value)
  {
    *value_ = value;
    return true;
  }
#else
  void set_value(double value) { *value_ = value; }
#endif
#if HARDWARE_INTERFACE_VERSION_GTE(4, 27, 0)
  template <typename T = double>
  [[nodiscard]] std::optional<T> get_optional() const
  {
    return static_cast<T>(*value_);
  }
#else
  double get_value() const { return *value_; }
#endif
};

class StateInterface : public Handle
{
public:
  using Handle::Handle;
  using SharedPtr = std::shared_ptr<StateInterface>;
  using ConstSharedPtr = std::shared_ptr<const StateInterface>;
};
}  // namespace hardware_interface

#endif  // ROS_API__HARDWARE_INTERFACE__HANDLE_HPP_
