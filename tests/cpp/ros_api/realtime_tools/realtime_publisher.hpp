// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): realtime_tools::RealtimePublisher
// with the lock / msg_ / unlockAndPublish API of realtime_tools 2.x (Humble) and 3.x (Jazzy).
// The real one hands the message to a publishing thread; this one publishes at once.
#ifndef ROS_API__REALTIME_TOOLS__REALTIME_PUBLISHER_HPP_
#define ROS_API__REALTIME_TOOLS__REALTIME_PUBLISHER_HPP_

#include <memory>
#include <mutex>
#include <utility>

#include "rclcpp/rclcpp.hpp"

namespace realtime_tools
{
template <class MessageT>
class RealtimePublisher
{
public:
  using PublisherType = rclcpp::Publisher<MessageT>;
  using PublisherSharedPtr = typename rclcpp::Publisher<MessageT>::SharedPtr;

  MessageT msg_;

  explicit RealtimePublisher(PublisherSharedPtr publisher) : publisher_(std::move(publisher)) {}
  RealtimePublisher(const RealtimePublisher &) = delete;
  RealtimePublisher & operator=(const RealtimePublisher &) = delete;

  bool trylock() { return mutex_.try_lock(); }
  void lock() { mutex_.lock(); }
  void unlock() { mutex_.unlock(); }
  void unlockAndPublish()
  {
    publisher_->publish(msg_);
    mutex_.unlock();
  }
  bool try_publish(const MessageT & message)
  {
    if (!mutex_.try_lock()) {
      return false;
    }
    msg_ = message;
    unlockAndPublish();
    return true;
  }

private:
  PublisherSharedPtr publisher_;
  std::mutex mutex_;
};
}  // namespace realtime_tools

#endif  // ROS_API__REALTIME_TOOLS__REALTIME_PUBLISHER_HPP_
