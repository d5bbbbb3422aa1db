// Stand-ins for the few ROS 2 types the generated adapter's update path touches, so that the
// adapter's own read_state() / write_commands() / update() (extracted verbatim from the
// generated .cpp by extract_adapter.py) compile and run without ROS.
//
// A loaned interface costs here what it costs in ros2_control Jazzy 4.46 (jazzy branch,
// hardware_interface/include/hardware_interface/handle.hpp, loaned_state_interface.hpp,
// loaned_command_interface.hpp), for every variant alike:
//   * the hardware's Handle owns a std::shared_mutex; Handle::get_optional() takes it with
//     std::shared_lock(mutex, std::try_to_lock), returns std::nullopt if not owned, else
//     switches on the handle's data type (DOUBLE: *value_ptr_);
//   * CommandInterface::set_limited_value() calls the command limiter, a std::function (by
//     default a lambda returning the value unchanged), then Handle::set_value() takes a
//     std::unique_lock(mutex, std::try_to_lock) and writes *value_ptr_;
//   * LoanedStateInterface::get_optional(max_tries = 10) and
//     LoanedCommandInterface::set_value(value, max_tries = 10) count every call in their
//     statistics (total, failed, timeout) and retry a failed try-lock after
//     std::this_thread::yield(), up to max_tries.
// The hardware's read()/write() are not part of the timed cycle, so no lock is ever contended
// here: the cost measured is the uncontended one the controller_manager pays per access.
#ifndef MULINEX_BENCH__ROS_FAKES_HPP_
#define MULINEX_BENCH__ROS_FAKES_HPP_

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <optional>
#include <shared_mutex>
#include <string>
#include <thread>
#include <utility>

// The RealtimeBuffer is the one of the suite's minimal ROS API (tests/cpp/ros_api/), which
// the adapter compile test builds the generated adapters against.
#include "realtime_tools/realtime_buffer.hpp"

namespace bench
{
/// hardware_interface::Handle (StateInterface / CommandInterface) of Jazzy 4.46.
class Handle
{
public:
  enum class DataType : std::uint8_t { kDouble, kBool };

  explicit Handle(double * value) : value_ptr_(value) {}
  Handle(const Handle &) = delete;
  Handle & operator=(const Handle &) = delete;

  std::optional<double> get_optional() const
  {
    std::shared_lock<std::shared_mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) {
      return std::nullopt;
    }
    switch (data_type_) {
      case DataType::kDouble:
        return *value_ptr_;
      default:
        return std::nullopt;  // ros2_control throws: a double read of a non-double handle
    }
  }
  bool set_value(double value)
  {
    std::unique_lock<std::shared_mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) {
      return false;
    }
    *value_ptr_ = value;
    return true;
  }
  /// CommandInterface::set_limited_value: the limiter, then set_value.
  bool set_limited_value(double value) { return set_value(limiter_(value, limited_)); }
  std::shared_mutex & mutex() const { return mutex_; }

private:
  double * value_ptr_;
  mutable std::shared_mutex mutex_;
  DataType data_type_ = DataType::kDouble;
  bool limited_ = false;
  std::function<double(double, bool &)> limiter_ = [](double value, bool & limited) {
    limited = false;
    return value;
  };
};

/// The statistics a loaned interface keeps of its accesses.
struct AccessStatistics
{
  unsigned int total = 0, failed = 0, timeout = 0;
};

/// LoanedStateInterface: a name and a reference to the hardware's handle.
struct StateHandle
{
  std::string prefix;     // joint / component name ("LF_HFE"), as get_prefix_name()
  std::string interface;  // interface name ("position"), as get_interface_name()
  const Handle * handle = nullptr;
  mutable AccessStatistics statistics{};

  std::optional<double> get_optional(unsigned int max_tries = 10) const
  {
    unsigned int tries = 0;
    do {
      ++statistics.total;
      const std::optional<double> data = handle->get_optional();
      if (data.has_value()) {
        return data;
      }
      ++statistics.failed;
      ++tries;
      std::this_thread::yield();
    } while (tries < max_tries);
    ++statistics.timeout;
    return std::nullopt;
  }
  /// The deprecated get_value(): NaN when the value could not be read.
  double get_value() const
  {
    const std::optional<double> v = get_optional();
    return v.has_value() ? *v : std::numeric_limits<double>::quiet_NaN();
  }
};

/// LoanedCommandInterface.
struct CommandHandle
{
  std::string prefix;
  std::string interface;
  Handle * handle = nullptr;
  AccessStatistics statistics{};

  [[nodiscard]] bool set_value(double value, unsigned int max_tries = 10)
  {
    unsigned int tries = 0;
    ++statistics.total;
    while (!handle->set_limited_value(value)) {
      ++statistics.failed;
      ++tries;
      if (tries == max_tries) {
        ++statistics.timeout;
        return false;
      }
      std::this_thread::yield();
    }
    return true;
  }
};

/// The hardware side: one Handle per exported interface, at a fixed address for the loans.
using Handles = std::deque<Handle>;

/// "joint/interface" -> (prefix, interface), split at the last '/'.
inline std::pair<std::string, std::string> split_name(const std::string & full)
{
  const std::size_t slash = full.rfind('/');
  return {full.substr(0, slash), full.substr(slash + 1)};
}
}  // namespace bench

namespace rclcpp
{
/// Seconds as a double: every variant is handed exactly the same `now`.
class Time
{
public:
  explicit Time(double seconds = 0.0) : seconds_(seconds) {}
  double seconds() const { return seconds_; }

private:
  double seconds_;
};
class Duration
{
};
}  // namespace rclcpp

namespace controller_interface
{
enum class return_type : std::uint8_t { OK = 0, ERROR = 1 };
}  // namespace controller_interface

#endif  // MULINEX_BENCH__ROS_FAKES_HPP_
