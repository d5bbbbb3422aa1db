// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): LoanedStateInterface. Humble reads
// with `double get_value() const`; Jazzy >= 4.27 with `std::optional<T> get_optional()`, and
// its get_value() is deprecated (so -Werror rejects an adapter that still calls it).
#ifndef ROS_API__HARDWARE_INTERFACE__LOANED_STATE_INTERFACE_HPP_
#define ROS_API__HARDWARE_INTERFACE__LOANED_STATE_INTERFACE_HPP_

#include <optional>
#include <string>
#include <utility>

#include "hardware_interface/handle.hpp"

namespace hardware_interface
{
class LoanedStateInterface : public Handle
{
public:
  using Handle::Handle;
  LoanedStateInterface(const LoanedStateInterface &) = delete;
  LoanedStateInterface(LoanedStateInterface &&) = default;
  virtual ~LoanedStateInterface() = default;

#if HARDWARE_INTERFACE_VERSION_GTE(4, 27, 0)
  template <typename T = double>
  [[nodiscard]] std::optional<T> get_optional(unsigned int /*max_tries*/ = 10) const
  {
    return static_cast<T>(*value_);
  }
  [[deprecated("Use std::optional<T> get_optional() instead to retrieve the value.")]]
  double get_value() const
  {
    return *value_;
  }
#else
  double get_value() const { return *value_; }
#endif
};
}  // namespace hardware_interface

#endif  // ROS_API__HARDWARE_INTERFACE__LOANED_STATE_INTERFACE_HPP_
