// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): LoanedCommandInterface. Humble writes
// with `void set_value(double)`; Jazzy >= 4.20 with `[[nodiscard]] bool set_value(const T &)`.
#ifndef ROS_API__HARDWARE_INTERFACE__LOANED_COMMAND_INTERFACE_HPP_
#define ROS_API__HARDWARE_INTERFACE__LOANED_COMMAND_INTERFACE_HPP_

#include <optional>
#include <string>
#include <utility>

#include "hardware_interface/handle.hpp"

namespace hardware_interface
{
class LoanedCommandInterface : public Handle
{
public:
  using Handle::Handle;
  LoanedCommandInterface(const LoanedCommandInterface &) = delete;
  LoanedCommandInterface(LoanedCommandInterface &&) = default;
  virtual ~LoanedCommandInterface() = default;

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
  [[nodiscard]] std::optional<T> get_optional(unsigned int /*max_tries*/ = 10) const
  {
    return static_cast<T>(*value_);
  }
#else
  double get_value() const { return *value_; }
#endif
};
}  // namespace hardware_interface

#endif  // ROS_API__HARDWARE_INTERFACE__LOANED_COMMAND_INTERFACE_HPP_
