// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): ControllerInterface, after
// controller_interface_base.hpp / controller_interface.hpp. Humble and Jazzy agree but on the
// chaining API every controller has: export_reference_interfaces() returns the interfaces by
// value on Humble (2.x), as shared pointers on Jazzy (4.x), which also exports state interfaces.
#ifndef ROS_API__CONTROLLER_INTERFACE__CONTROLLER_INTERFACE_HPP_
#define ROS_API__CONTROLLER_INTERFACE__CONTROLLER_INTERFACE_HPP_

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "hardware_interface/handle.hpp"
#include "hardware_interface/loaned_command_interface.hpp"
#include "hardware_interface/loaned_state_interface.hpp"
#include "rclcpp/rclcpp.hpp"
#include "rclcpp_lifecycle/lifecycle_node.hpp"

namespace controller_interface
{
using CallbackReturn = rclcpp_lifecycle::node_interfaces::LifecycleNodeInterface::CallbackReturn;

enum class return_type : std::uint8_t { OK = 0, ERROR = 1 };

enum class interface_configuration_type : std::uint8_t { ALL = 0, INDIVIDUAL = 1, NONE = 2 };

struct InterfaceConfiguration
{
  interface_configuration_type type;
  std::vector<std::string> names = {};
};

class ControllerInterfaceBase : public rclcpp_lifecycle::node_interfaces::LifecycleNodeInterface
{
public:
  ControllerInterfaceBase() = default;
  virtual ~ControllerInterfaceBase() = default;

  virtual InterfaceConfiguration command_interface_configuration() const = 0;
  virtual InterfaceConfiguration state_interface_configuration() const = 0;
  virtual CallbackReturn on_init() = 0;
  virtual return_type update(const rclcpp::Time & time, const rclcpp::Duration & period) = 0;
  virtual bool is_chainable() const = 0;
#if HARDWARE_INTERFACE_VERSION_GTE(4, 0, 0)
  virtual std::vector<hardware_interface::CommandInterface::SharedPtr> export_reference_interfaces() = 0;
  virtual std::vector<hardware_interface::StateInterface::ConstSharedPtr> export_state_interfaces() = 0;
#else
  virtual std::vector<hardware_interface::CommandInterface> export_reference_interfaces() = 0;
#endif
  virtual bool set_chained_mode(bool chained_mode) = 0;
  virtual bool is_in_chained_mode() const = 0;

  /// What the controller_manager does before activating: hand over the claimed interfaces.
  virtual void assign_interfaces(std::vector<hardware_interface::LoanedCommandInterface> && command_interfaces,
                                 std::vector<hardware_interface::LoanedStateInterface> && state_interfaces)
  {
    command_interfaces_ = std::move(command_interfaces);
    state_interfaces_ = std::move(state_interfaces);
  }
  virtual void release_interfaces()
  {
    command_interfaces_.clear();
    state_interfaces_.clear();
  }

  std::shared_ptr<rclcpp_lifecycle::LifecycleNode> get_node() { return node_; }
  std::shared_ptr<const rclcpp_lifecycle::LifecycleNode> get_node() const { return node_; }
  /// The controller's rate [Hz], which init() takes from its `update_rate` parameter or the
  /// controller_manager's; 0 on Humble when neither was given (a test sets it).
  unsigned int get_update_rate() const { return update_rate_; }
  void set_update_rate(unsigned int rate) { update_rate_ = rate; }

protected:
  std::vector<hardware_interface::LoanedCommandInterface> command_interfaces_;
  std::vector<hardware_interface::LoanedStateInterface> state_interfaces_;

private:
  unsigned int update_rate_ = 0;
  std::shared_ptr<rclcpp_lifecycle::LifecycleNode> node_ = std::make_shared<rclcpp_lifecycle::LifecycleNode>();
};

class ControllerInterface : public ControllerInterfaceBase
{
public:
  bool is_chainable() const final { return false; }
#if HARDWARE_INTERFACE_VERSION_GTE(4, 0, 0)
  std::vector<hardware_interface::CommandInterface::SharedPtr> export_reference_interfaces() final { return {}; }
  std::vector<hardware_interface::StateInterface::ConstSharedPtr> export_state_interfaces() final { return {}; }
#else
  std::vector<hardware_interface::CommandInterface> export_reference_interfaces() final { return {}; }
#endif
  bool set_chained_mode(bool /*chained_mode*/) final { return false; }
  bool is_in_chained_mode() const final { return false; }
};
}  // namespace controller_interface

#endif  // ROS_API__CONTROLLER_INTERFACE__CONTROLLER_INTERFACE_HPP_
