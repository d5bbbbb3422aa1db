// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): rclcpp_lifecycle::State.
#ifndef ROS_API__RCLCPP_LIFECYCLE__STATE_HPP_
#define ROS_API__RCLCPP_LIFECYCLE__STATE_HPP_

#include <cstdint>
#include <string>
#include <utility>

namespace rclcpp_lifecycle
{
class State
{
public:
  State() = default;
  State(std::uint8_t id, std::string label) : id_(id), label_(std::move(label)) {}
  std::uint8_t id() const { return id_; }
  std::string label() const { return label_; }

private:
  std::uint8_t id_ = 0;
  std::string label_ = "unknown";
};
}  // namespace rclcpp_lifecycle

#endif  // ROS_API__RCLCPP_LIFECYCLE__STATE_HPP_
