// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): LifecycleNode and the lifecycle
// callbacks' return type. create_publisher() returns a LifecyclePublisher, as the real one.
#ifndef ROS_API__RCLCPP_LIFECYCLE__LIFECYCLE_NODE_HPP_
#define ROS_API__RCLCPP_LIFECYCLE__LIFECYCLE_NODE_HPP_

#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "rclcpp/rclcpp.hpp"
#include "rclcpp_lifecycle/state.hpp"

namespace rclcpp_lifecycle
{
namespace node_interfaces
{
class LifecycleNodeInterface
{
public:
  enum class CallbackReturn : std::uint8_t { SUCCESS = 97, FAILURE = 98, ERROR = 99 };
  virtual ~LifecycleNodeInterface() = default;
  virtual CallbackReturn on_configure(const State & /*previous_state*/) { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_cleanup(const State & /*previous_state*/) { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_shutdown(const State & /*previous_state*/) { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_activate(const State & /*previous_state*/) { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_deactivate(const State & /*previous_state*/) { return CallbackReturn::SUCCESS; }
  virtual CallbackReturn on_error(const State & /*previous_state*/) { return CallbackReturn::SUCCESS; }
};
}  // namespace node_interfaces

template <class MessageT>
class LifecyclePublisher : public rclcpp::Publisher<MessageT>
{
public:
  using SharedPtr = std::shared_ptr<LifecyclePublisher>;
  using rclcpp::Publisher<MessageT>::Publisher;
};

class LifecycleNode : public rclcpp::NodeApi
{
public:
  using SharedPtr = std::shared_ptr<LifecycleNode>;
  template <class MessageT>
  std::shared_ptr<LifecyclePublisher<MessageT>> create_publisher(
    const std::string & topic_name, const rclcpp::QoS & /*qos*/,
    const rclcpp::PublisherOptions & /*options*/ = rclcpp::PublisherOptions())
  {
    auto publisher = std::make_shared<LifecyclePublisher<MessageT>>(topic_name);
    remember(topic_name, std::static_pointer_cast<rclcpp::Publisher<MessageT>>(publisher));
    return publisher;
  }
};
}  // namespace rclcpp_lifecycle

#endif  // ROS_API__RCLCPP_LIFECYCLE__LIFECYCLE_NODE_HPP_
