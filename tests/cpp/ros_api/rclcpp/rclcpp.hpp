// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): the parts of rclcpp the generated
// adapter uses — Time, Duration, QoS, Logger/Clock and the logging macros, publishers,
// subscriptions (with QoS deadline events), services and timers. Signatures follow rclcpp
// 16 (Humble) / 28 (Jazzy); both agree on everything used here.
#ifndef ROS_API__RCLCPP__RCLCPP_HPP_
#define ROS_API__RCLCPP__RCLCPP_HPP_

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <map>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>

#include "builtin_interfaces/msg/time.hpp"

namespace rclcpp
{
class Duration
{
public:
  Duration(std::int32_t seconds, std::uint32_t nanoseconds)
  : nanoseconds_(static_cast<std::int64_t>(seconds) * 1000000000 + nanoseconds)
  {
  }
  static Duration from_seconds(double seconds)
  {
    return Duration(static_cast<std::int64_t>(seconds * 1e9));
  }
  static Duration from_nanoseconds(std::int64_t nanoseconds) { return Duration(nanoseconds); }
  double seconds() const { return static_cast<double>(nanoseconds_) * 1e-9; }
  std::int64_t nanoseconds() const { return nanoseconds_; }

private:
  explicit Duration(std::int64_t nanoseconds) : nanoseconds_(nanoseconds) {}
  std::int64_t nanoseconds_;
};

class Time
{
public:
  Time(std::int32_t seconds, std::uint32_t nanoseconds)
  : nanoseconds_(static_cast<std::int64_t>(seconds) * 1000000000 + nanoseconds)
  {
  }
  explicit Time(std::int64_t nanoseconds = 0) : nanoseconds_(nanoseconds) {}
  operator builtin_interfaces::msg::Time() const
  {
    builtin_interfaces::msg::Time t;
    t.sec = static_cast<std::int32_t>(nanoseconds_ / 1000000000);
    t.nanosec = static_cast<std::uint32_t>(nanoseconds_ % 1000000000);
    return t;
  }
  double seconds() const { return static_cast<double>(nanoseconds_) * 1e-9; }
  std::int64_t nanoseconds() const { return nanoseconds_; }

private:
  std::int64_t nanoseconds_;
};

class Clock
{
public:
  using SharedPtr = std::shared_ptr<Clock>;
  Time now() const { return now_; }
  Time now_{};  // the test's clock: set by the test, not by the system
};

class Logger
{
};

namespace detail
{
/// Every RCLCPP_* macro: printf-checked like rcutils_log().
[[gnu::format(printf, 2, 3)]] inline void log(const Logger & /*logger*/, const char * /*format*/, ...)
{
}
}  // namespace detail

// QoS ------------------------------------------------------------------------------------
struct QoSInitialization
{
  std::size_t depth;
};
struct KeepLast : QoSInitialization
{
  explicit KeepLast(std::size_t depth) : QoSInitialization{ depth } {}
};

class QoS
{
public:
  explicit QoS(const QoSInitialization & initialization) : depth_(initialization.depth) {}
  explicit QoS(std::size_t history_depth) : depth_(history_depth) {}
  QoS & best_effort()
  {
    reliable_ = false;
    return *this;
  }
  QoS & reliable()
  {
    reliable_ = true;
    return *this;
  }
  QoS & deadline(const Duration & deadline)
  {
    deadline_ns_ = deadline.nanoseconds();
    return *this;
  }
  std::size_t depth() const { return depth_; }
  bool is_reliable() const { return reliable_; }
  std::int64_t deadline_ns() const { return deadline_ns_; }

private:
  std::size_t depth_;
  bool reliable_ = true;
  std::int64_t deadline_ns_ = 0;
};
class SystemDefaultsQoS : public QoS
{
public:
  SystemDefaultsQoS() : QoS(KeepLast(10)) {}
};
class ServicesQoS : public QoS
{
public:
  ServicesQoS() : QoS(KeepLast(10)) {}
};

// Events (rmw_requested_deadline_missed_status_t) -----------------------------------------
struct QOSDeadlineRequestedInfo
{
  std::int32_t total_count = 0;
  std::int32_t total_count_change = 0;
};
using QOSDeadlineRequestedCallbackType = std::function<void(QOSDeadlineRequestedInfo &)>;
struct SubscriptionEventCallbacks
{
  QOSDeadlineRequestedCallbackType deadline_callback;
};
template <class Allocator>
struct SubscriptionOptionsWithAllocator
{
  SubscriptionEventCallbacks event_callbacks;
};
using SubscriptionOptions = SubscriptionOptionsWithAllocator<std::allocator<void>>;
template <class Allocator>
struct PublisherOptionsWithAllocator
{
};
using PublisherOptions = PublisherOptionsWithAllocator<std::allocator<void>>;

// Entities --------------------------------------------------------------------------------
class SubscriptionBase
{
public:
  using SharedPtr = std::shared_ptr<SubscriptionBase>;
  virtual ~SubscriptionBase() = default;
};

/// Holds the callback so that a test can deliver a message as the executor would.
template <class MessageT>
class Subscription : public SubscriptionBase
{
public:
  using SharedPtr = std::shared_ptr<Subscription>;
  using Callback = std::function<void(std::shared_ptr<const MessageT>)>;
  Subscription(std::string topic, QoS qos, Callback callback, SubscriptionOptions options)
  : topic_(std::move(topic)), qos_(std::move(qos)), callback_(std::move(callback)),
    options_(std::move(options))
  {
  }
  const char * get_topic_name() const { return topic_.c_str(); }
  void deliver(std::shared_ptr<const MessageT> message) const { callback_(std::move(message)); }

private:
  std::string topic_;
  QoS qos_;
  Callback callback_;
  SubscriptionOptions options_;
};

template <class MessageT>
class Publisher
{
public:
  using SharedPtr = std::shared_ptr<Publisher>;
  explicit Publisher(std::string topic) : topic_(std::move(topic)) {}
  virtual ~Publisher() = default;
  const char * get_topic_name() const { return topic_.c_str(); }
  void publish(const MessageT & message)
  {
    last_ = message;
    ++count_;
  }
  /// As rclcpp::PublisherBase: the matched subscriptions (here what a test sets, 1 by default).
  size_t get_subscription_count() const { return subscribers_.load(); }
  size_t get_intra_process_subscription_count() const { return 0; }
  MessageT last_{};
  std::size_t count_ = 0;
  std::atomic<std::size_t> subscribers_{ 1 };

private:
  std::string topic_;
};

class ServiceBase
{
public:
  using SharedPtr = std::shared_ptr<ServiceBase>;
  virtual ~ServiceBase() = default;
};

template <class ServiceT>
class Service : public ServiceBase
{
public:
  using SharedPtr = std::shared_ptr<Service>;
  using Callback = std::function<void(const std::shared_ptr<typename ServiceT::Request>,
                                      std::shared_ptr<typename ServiceT::Response>)>;
  Service(std::string name, Callback callback) : name_(std::move(name)), callback_(std::move(callback)) {}
  const char * get_service_name() const { return name_.c_str(); }
  void call(const std::shared_ptr<typename ServiceT::Request> request,
            std::shared_ptr<typename ServiceT::Response> response) const
  {
    callback_(request, std::move(response));
  }

private:
  std::string name_ = "controller";
  Callback callback_;
};

class TimerBase
{
public:
  using SharedPtr = std::shared_ptr<TimerBase>;
  virtual ~TimerBase() = default;
  virtual void execute_callback() = 0;
};

template <class CallbackT>
class WallTimer : public TimerBase
{
public:
  using SharedPtr = std::shared_ptr<WallTimer>;
  explicit WallTimer(CallbackT callback) : callback_(std::move(callback)) {}
  void execute_callback() override { callback_(); }

private:
  CallbackT callback_;
};

/// The node API the adapter calls through get_node() (rclcpp::Node and LifecycleNode agree).
class NodeApi
{
public:
  virtual ~NodeApi() = default;
  Logger get_logger() const { return logger_; }
  Clock::SharedPtr get_clock() { return clock_; }
  Time now() const { return clock_->now(); }
  /// "/" unless a test puts the node under a namespace (as a launch file's namespace= does).
  const char * get_namespace() const { return namespace_.c_str(); }
  std::string namespace_ = "/";
  /// The controller's name (the controller_manager names its node so); "controller" unless a test sets it.
  const char * get_name() const { return name_.c_str(); }
  std::string name_ = "controller";

  template <class MessageT, class CallbackT>
  typename Subscription<MessageT>::SharedPtr create_subscription(
    const std::string & topic_name, const QoS & qos, CallbackT && callback,
    const SubscriptionOptions & options = SubscriptionOptions())
  {
    auto subscription = std::make_shared<Subscription<MessageT>>(
      topic_name, qos, typename Subscription<MessageT>::Callback(std::forward<CallbackT>(callback)),
      options);
    remember(topic_name, subscription);
    return subscription;
  }

  template <class ServiceT, class CallbackT>
  typename Service<ServiceT>::SharedPtr create_service(
    const std::string & service_name, CallbackT && callback, const QoS & /*qos*/ = ServicesQoS())
  {
    auto service = std::make_shared<Service<ServiceT>>(
      service_name, typename Service<ServiceT>::Callback(std::forward<CallbackT>(callback)));
    remember(service_name, service);
    return service;
  }

  /// What a test reaches as the node's graph would: the entity the adapter created under
  /// `name` with type T (the last one), or null.
  template <class T>
  std::shared_ptr<T> find(const std::string & name) const
  {
    const auto it = entities_.find(name + "|" + typeid(T).name());
    return it == entities_.end() ? nullptr : std::static_pointer_cast<T>(it->second);
  }

  template <class DurationRepT, class DurationT, class CallbackT>
  typename WallTimer<std::decay_t<CallbackT>>::SharedPtr create_wall_timer(
    std::chrono::duration<DurationRepT, DurationT> /*period*/, CallbackT && callback)
  {
    return std::make_shared<WallTimer<std::decay_t<CallbackT>>>(std::forward<CallbackT>(callback));
  }

protected:
  template <class T>
  void remember(const std::string & name, const std::shared_ptr<T> & entity)
  {
    entities_[name + "|" + typeid(T).name()] = entity;
  }

private:
  Logger logger_;
  Clock::SharedPtr clock_ = std::make_shared<Clock>();
  std::map<std::string, std::shared_ptr<void>> entities_;
};
}  // namespace rclcpp

#define ROS_API_LOG(logger, ...)                                                                  \
  do {                                                                                           \
    static_assert(std::is_same<std::decay_t<decltype(logger)>, ::rclcpp::Logger>::value,         \
                  "First argument to logging macros must be an rclcpp::Logger");                 \
    ::rclcpp::detail::log(logger, __VA_ARGS__);                                                  \
  } while (false)
#define RCLCPP_DEBUG(logger, ...) ROS_API_LOG(logger, __VA_ARGS__)
#define RCLCPP_INFO(logger, ...) ROS_API_LOG(logger, __VA_ARGS__)
#define RCLCPP_WARN(logger, ...) ROS_API_LOG(logger, __VA_ARGS__)
#define RCLCPP_ERROR(logger, ...) ROS_API_LOG(logger, __VA_ARGS__)
#define RCLCPP_FATAL(logger, ...) ROS_API_LOG(logger, __VA_ARGS__)
// The clock argument is a Clock object (not a pointer), the duration in milliseconds.
#define ROS_API_LOG_THROTTLE(logger, clock, duration, ...)                                         \
  do {                                                                                           \
    const ::rclcpp::Clock & ros_api_clock = (clock);                                             \
    (void)ros_api_clock.now();                                                                   \
    (void)static_cast<std::int64_t>(duration);                                                   \
    ROS_API_LOG(logger, __VA_ARGS__);                                                            \
  } while (false)
#define RCLCPP_INFO_THROTTLE(logger, clock, duration, ...) ROS_API_LOG_THROTTLE(logger, clock, duration, __VA_ARGS__)
#define RCLCPP_WARN_THROTTLE(logger, clock, duration, ...) ROS_API_LOG_THROTTLE(logger, clock, duration, __VA_ARGS__)
#define RCLCPP_ERROR_THROTTLE(logger, clock, duration, ...) ROS_API_LOG_THROTTLE(logger, clock, duration, __VA_ARGS__)

#endif  // ROS_API__RCLCPP__RCLCPP_HPP_
