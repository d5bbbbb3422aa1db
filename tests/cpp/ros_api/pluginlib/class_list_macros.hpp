// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): PLUGINLIB_EXPORT_CLASS registers a
// factory of Derived as Base, so Derived must derive from Base and be concrete.
#ifndef ROS_API__PLUGINLIB__CLASS_LIST_MACROS_HPP_
#define ROS_API__PLUGINLIB__CLASS_LIST_MACROS_HPP_

#include <memory>
#include <type_traits>

namespace pluginlib::detail
{
template <class Derived, class Base>
struct Registration
{
  static_assert(std::is_base_of<Base, Derived>::value, "the plugin class must derive from its base class");
  static std::unique_ptr<Base> create() { return std::make_unique<Derived>(); }
};
}  // namespace pluginlib::detail

#define PLUGINLIB_EXPORT_CLASS(class_type, base_class_type)                                          \
  namespace                                                                                        \
  {                                                                                                \
  [[maybe_unused]] auto * const ros_api_plugin_factory =                                           \
    &::pluginlib::detail::Registration<class_type, base_class_type>::create;                       \
  }

#endif  // ROS_API__PLUGINLIB__CLASS_LIST_MACROS_HPP_
