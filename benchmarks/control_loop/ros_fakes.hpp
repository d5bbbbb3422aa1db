// Stand-ins for the few ROS 2 types the generated adapter's update path touches, so that the
// adapter's own read_state() / write_commands() / update() (extracted verbatim from the
// generated .cpp by extract_adapter.py) compile and run without ROS.
//
// Hardware interfaces are modelled as flat arrays of doubles: a loaned interface is a handle
// holding a pointer into that array (ros2_control's LoanedStateInterface -> Handle -> double*),
// so every variant pays the same one indirection per access. Real Jazzy handles additionally
// take a shared try-lock per access; that cost is the same for every variant and left out.
// Publishing is modelled in publishers.hpp, with the real message structs.
#ifndef MULINEX_BENCH__ROS_FAKES_HPP_
#define MULINEX_BENCH__ROS_FAKES_HPP_

#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "builtin_interfaces/msg/time.hpp"  // the real one (messages.py puts it first)

// The RealtimeBuffer is the one of the suite's minimal ROS API (tests/cpp/ros_api/), which
// the adapter compile test builds the generated adapters against.
#include "realtime_tools/realtime_buffer.hpp"

namespace bench
{
struct StateHandle
{
  std::string prefix;     // joint / component name ("LF_HFE"), as get_prefix_name()
  std::string interface;  // interface name ("position"), as get_interface_name()
  const double * value = nullptr;
  double get_value() const { return *value; }
};

struct CommandHandle
{
  std::string prefix;
  std::string interface;
  double * value = nullptr;
  void set_value(double v) { *value = v; }
};

/// "joint/interface" -> (prefix, interface), split at the last '/'.
inline std::pair<std::string, std::string> split_name(const std::string & full)
{
  const std::size_t slash = full.rfind('/');
  return {full.substr(0, slash), full.substr(slash + 1)};
}
}  // namespace bench

namespace rclcpp
{
/// Seconds as a double: every variant is handed exactly the same `now`; in nanoseconds (the
/// topic schedule) and as a message stamp as rclcpp::Time has them.
class Time
{
public:
  explicit Time(double seconds = 0.0)
  : seconds_(seconds), nanoseconds_(static_cast<std::int64_t>(std::llround(seconds * 1e9)))
  {
  }
  explicit Time(std::int64_t nanoseconds)
  : seconds_(static_cast<double>(nanoseconds) * 1e-9), nanoseconds_(nanoseconds)
  {
  }
  double seconds() const { return seconds_; }
  std::int64_t nanoseconds() const { return nanoseconds_; }
  operator builtin_interfaces::msg::Time() const
  {
    builtin_interfaces::msg::Time stamp;
    stamp.sec = static_cast<std::int32_t>(nanoseconds_ / 1000000000);
    stamp.nanosec = static_cast<std::uint32_t>(nanoseconds_ % 1000000000);
    return stamp;
  }

private:
  double seconds_;
  std::int64_t nanoseconds_;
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
