// Drives a generated adapter through the controller_manager's sequence against the minimal
// ROS 2 API (tests/cpp/ros_api/): on_init, on_configure, interfaces assigned in claim order,
// on_activate, a second of update() cycles, on_deactivate. Built by
// tests/generation/test_adapter_cpp.py with -DADAPTER_HEADER="<pkg>/<pkg>.hpp" and
// -DADAPTER_CLASS=<pkg>::<Class>, under AddressSanitizer and UBSan: a message sized in
// on_configure and written out of range in publish(), or a wrong interface index, fails here.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include ADAPTER_HEADER

namespace
{
using controller_interface::CallbackReturn;

int fail(const char * step)
{
  std::fprintf(stderr, "adapter smoke: %s failed\n", step);
  return 1;
}

std::pair<std::string, std::string> split(const std::string & full)
{
  const std::size_t slash = full.rfind('/');
  return { full.substr(0, slash), full.substr(slash + 1) };
}
}  // namespace

int main()
{
  ADAPTER_CLASS controller;
  const rclcpp_lifecycle::State state;
  if (controller.on_init() != CallbackReturn::SUCCESS) {
    return fail("on_init");
  }
  if (controller.on_configure(state) != CallbackReturn::SUCCESS) {
    return fail("on_configure");
  }
  const std::vector<std::string> commands = controller.command_interface_configuration().names;
  const std::vector<std::string> states = controller.state_interface_configuration().names;
  std::vector<double> command_values(commands.size(), 0.0);
  std::vector<double> state_values(states.size(), 0.0);
  std::vector<hardware_interface::LoanedCommandInterface> loaned_commands;
  std::vector<hardware_interface::LoanedStateInterface> loaned_states;
  for (std::size_t i = 0; i < commands.size(); ++i) {
    auto [prefix, name] = split(commands[i]);
    loaned_commands.emplace_back(prefix, name, &command_values[i]);
  }
  for (std::size_t i = 0; i < states.size(); ++i) {
    auto [prefix, name] = split(states[i]);
    loaned_states.emplace_back(prefix, name, &state_values[i]);
  }
  controller.assign_interfaces(std::move(loaned_commands), std::move(loaned_states));
  if (controller.on_activate(state) != CallbackReturn::SUCCESS) {
    return fail("on_activate");
  }
  const rclcpp::Duration period = rclcpp::Duration::from_seconds(0.002);
  for (int k = 1; k <= 500; ++k) {
    if (controller.update(rclcpp::Time(static_cast<std::int64_t>(k) * 2000000), period) !=
        controller_interface::return_type::OK) {
      return fail("update");
    }
  }
  if (controller.on_deactivate(state) != CallbackReturn::SUCCESS) {
    return fail("on_deactivate");
  }
  for (const std::string & name : commands) {
    std::printf("claimed command %s\n", name.c_str());
  }
  for (const std::string & name : states) {
    std::printf("claimed state %s\n", name.c_str());
  }
  std::printf("adapter smoke: %zu command and %zu state interfaces, 500 cycles\n", commands.size(),
              states.size());
  return 0;
}
