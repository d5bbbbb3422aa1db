// Minimal ROS 2 API (see tests/cpp/ros_api/README.md): ChainableControllerInterface, after
// controller_interface/chainable_controller_interface.hpp and its .cpp of the humble (2.x) and
// jazzy (4.x) branches of ros2_control:
//  * update() is final: update_reference_from_subscribers() when not in chained mode, then
//    update_and_write_commands(); update_reference_from_subscribers() takes no argument on
//    Humble, (time, period) from 4.0;
//  * on_export_reference_interfaces() returns CommandInterfaces by value on both; pure virtual
//    on Humble and before 4.20, a default from exported_reference_interface_names_ (4.15) from
//    4.20, deprecated from 4.44 for on_export_reference_interfaces_list() (shared pointers);
//  * export_reference_interfaces() checks that reference_interfaces_ has one value per exported
//    interface and that each interface's prefix is the controller's name (Humble: equal to it,
//    nothing exported otherwise; Jazzy: begins with it, std::runtime_error otherwise);
//  * set_chained_mode() calls on_set_chained_mode() and takes the mode when it returns true
//    (the real one refuses while the controller is active: the lifecycle state is not modelled).
#ifndef ROS_API__CONTROLLER_INTERFACE__CHAINABLE_CONTROLLER_INTERFACE_HPP_
#define ROS_API__CONTROLLER_INTERFACE__CHAINABLE_CONTROLLER_INTERFACE_HPP_

#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "controller_interface/controller_interface.hpp"
#include "hardware_interface/handle.hpp"

namespace controller_interface
{
class ChainableControllerInterface : public ControllerInterfaceBase
{
public:
  return_type update(const rclcpp::Time & time, const rclcpp::Duration & period) final
  {
    if (!is_in_chained_mode()) {
#if HARDWARE_INTERFACE_VERSION_GTE(4, 0, 0)
      const return_type ret = update_reference_from_subscribers(time, period);
#else
      const return_type ret = update_reference_from_subscribers();
#endif
      if (ret != return_type::OK) {
        return ret;
      }
    }
    return update_and_write_commands(time, period);
  }

  bool is_chainable() const final { return true; }

#if HARDWARE_INTERFACE_VERSION_GTE(4, 0, 0)
  std::vector<hardware_interface::StateInterface::ConstSharedPtr> export_state_interfaces() final { return {}; }

  std::vector<hardware_interface::CommandInterface::SharedPtr> export_reference_interfaces() final
  {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
    std::vector<hardware_interface::CommandInterface> interfaces = on_export_reference_interfaces();
#pragma GCC diagnostic pop
    if (reference_interfaces_.size() != interfaces.size()) {
      throw std::runtime_error("reference_interfaces_ is not sized to the exported reference interfaces");
    }
    std::vector<hardware_interface::CommandInterface::SharedPtr> out;
    for (hardware_interface::CommandInterface & interface : interfaces) {
      if (interface.get_prefix_name().find(get_node()->get_name()) != 0) {
        throw std::runtime_error("the prefix of " + interface.get_name() + " does not begin with the controller's name");
      }
      out.push_back(std::make_shared<hardware_interface::CommandInterface>(std::move(interface)));
    }
#if HARDWARE_INTERFACE_VERSION_GTE(4, 44, 0)
    for (const hardware_interface::CommandInterface::SharedPtr & interface : on_export_reference_interfaces_list()) {
      out.push_back(interface);
    }
#endif
    return out;
  }
#else
  std::vector<hardware_interface::CommandInterface> export_reference_interfaces() final
  {
    std::vector<hardware_interface::CommandInterface> interfaces = on_export_reference_interfaces();
    if (reference_interfaces_.size() != interfaces.size()) {
      interfaces.clear();  // RCLCPP_FATAL, nothing exported
    }
    for (const hardware_interface::CommandInterface & interface : interfaces) {
      if (interface.get_prefix_name() != get_node()->get_name()) {
        interfaces.clear();  // RCLCPP_FATAL, nothing exported
        break;
      }
    }
    return interfaces;
  }
#endif

  bool set_chained_mode(bool chained_mode) final
  {
    const bool result = on_set_chained_mode(chained_mode);
    if (result) {
      in_chained_mode_ = chained_mode;
    }
    return result;
  }

  bool is_in_chained_mode() const final { return in_chained_mode_; }

protected:
#if HARDWARE_INTERFACE_VERSION_GTE(4, 20, 0)
#if HARDWARE_INTERFACE_VERSION_GTE(4, 44, 0)
  [[deprecated("Replaced by on_export_reference_interfaces_list()")]]
#endif
  virtual std::vector<hardware_interface::CommandInterface> on_export_reference_interfaces()
  {
    reference_interfaces_.resize(exported_reference_interface_names_.size(), 0.0);
    std::vector<hardware_interface::CommandInterface> interfaces;
    for (std::size_t i = 0; i < exported_reference_interface_names_.size(); ++i) {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
      interfaces.emplace_back(get_node()->get_name(), exported_reference_interface_names_[i], &reference_interfaces_[i]);
#pragma GCC diagnostic pop
    }
    return interfaces;
  }
#else
  virtual std::vector<hardware_interface::CommandInterface> on_export_reference_interfaces() = 0;
#endif
#if HARDWARE_INTERFACE_VERSION_GTE(4, 44, 0)
  virtual std::vector<hardware_interface::CommandInterface::SharedPtr> on_export_reference_interfaces_list() { return {}; }
#endif

  virtual bool on_set_chained_mode(bool /*chained_mode*/) { return true; }

#if HARDWARE_INTERFACE_VERSION_GTE(4, 0, 0)
  virtual return_type update_reference_from_subscribers(const rclcpp::Time & time, const rclcpp::Duration & period) = 0;
#else
  virtual return_type update_reference_from_subscribers() = 0;
#endif

  virtual return_type update_and_write_commands(const rclcpp::Time & time, const rclcpp::Duration & period) = 0;

  std::vector<double> reference_interfaces_;
#if HARDWARE_INTERFACE_VERSION_GTE(4, 15, 0)
  std::vector<std::string> exported_reference_interface_names_;
#endif

private:
  bool in_chained_mode_ = false;
};
}  // namespace controller_interface

#endif  // ROS_API__CONTROLLER_INTERFACE__CHAINABLE_CONTROLLER_INTERFACE_HPP_
