// Drives a generated adapter through the controller_manager's sequence against the minimal
// ROS 2 API (tests/cpp/ros_api/): on_init, on_configure, interfaces assigned in claim order,
// on_activate, a second of update() cycles, on_deactivate, on_activate again, on_cleanup. Built
// by tests/generation/test_adapter_cpp.py with -DADAPTER_HEADER="<pkg>/<pkg>.hpp",
// -DADAPTER_CLASS=<pkg>::<Class> and -DMESSAGES_NS=<messages package>::msg, under
// AddressSanitizer and UBSan: a message sized in on_configure and written out of range in
// publish(), or a wrong interface index, fails here. The publisher thread: it runs from
// on_activate to on_deactivate and on_cleanup; waking on its own once a period (update() does
// not wake it), it publishes every cycle's ~/joints_state and ~/debug/joints_command (none
// skipped) with the cycle's stamp, the same in both, also for a burst of cycles handed over
// between two of its wake-ups; a topic nobody subscribes to is no longer published.
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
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

/// Until the publisher thread has published the last snapshot update() handed over (5 s at most).
bool caught_up(const ADAPTER_CLASS & controller)
{
  for (int i = 0; i < 250000; ++i) {
    if (controller.published_cycle() == controller.handed_over_cycle()) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(20));
  }
  return false;
}

bool stamped_at(const builtin_interfaces::msg::Time & stamp, std::int64_t ns)
{
  return static_cast<std::int64_t>(stamp.sec) * 1000000000 + static_cast<std::int64_t>(stamp.nanosec) == ns;
}
}  // namespace

int main()
{
  ADAPTER_CLASS controller;
  controller.set_update_rate(500);  // as the controller_manager's init() does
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
  if (!controller.publisher_running()) {
    return fail("the publisher thread started by on_activate");
  }
  const auto node = controller.get_node();
  const auto joints_state = node->find<rclcpp::Publisher<MESSAGES_NS::JointsStates>>("~/joints_state");
  const auto joints_command = node->find<rclcpp::Publisher<MESSAGES_NS::JointsCommand>>("~/debug/joints_command");
  if (joints_state == nullptr || joints_command == nullptr) {
    return fail("the ~/joints_state and ~/debug/joints_command publishers");
  }
  const rclcpp::Duration period = rclcpp::Duration::from_seconds(0.002);
  int k = 0;
  const auto cycle = [&]() {
    ++k;
    return controller.update(rclcpp::Time(static_cast<std::int64_t>(k) * 2000000), period) ==
             controller_interface::return_type::OK &&
           caught_up(controller);
  };
  for (int n = 0; n < 500; ++n) {
    if (!cycle()) {
      return fail("update (and its publication)");
    }
  }
  if (joints_state->count_ != 500U || joints_command->count_ != 500U || controller.skipped_snapshots() != 0U) {
    std::fprintf(stderr, "adapter smoke: %zu ~/joints_state, %zu ~/debug/joints_command, %llu skipped\n",
                 joints_state->count_, joints_command->count_, static_cast<unsigned long long>(controller.skipped_snapshots()));
    return fail("one ~/joints_state and one ~/debug/joints_command per cycle");
  }
  if (!stamped_at(joints_state->last_.header.stamp, 500LL * 2000000) ||
      !stamped_at(joints_command->last_.header.stamp, 500LL * 2000000)) {
    return fail("the stamp of the last cycle on both topics");
  }
  // A burst: fewer cycles than half the ring, back to back, then the thread's own wake-up
  // publishes them all, in order.
  for (int n = 0; n < 7; ++n) {
    ++k;
    if (controller.update(rclcpp::Time(static_cast<std::int64_t>(k) * 2000000), period) !=
        controller_interface::return_type::OK) {
      return fail("update (burst)");
    }
  }
  if (!caught_up(controller) || joints_state->count_ != 507U || controller.skipped_snapshots() != 0U ||
      !stamped_at(joints_state->last_.header.stamp, 507LL * 2000000)) {
    return fail("a burst of 7 cycles published by the thread's own wake-up");
  }
  // Nobody listens to ~/joints_state: after the thread saw it (its next wake-up), not published.
  joints_state->subscribers_ = 0;
  if (!cycle()) {
    return fail("update");
  }
  const std::size_t before = joints_state->count_;
  for (int n = 0; n < 10; ++n) {
    if (!cycle()) {
      return fail("update");
    }
  }
  if (joints_state->count_ != before || joints_command->count_ != 518U) {
    return fail("~/joints_state without subscriber not published, ~/debug/joints_command still");
  }
  joints_state->subscribers_ = 1;
  if (controller.on_deactivate(state) != CallbackReturn::SUCCESS) {
    return fail("on_deactivate");
  }
  if (controller.publisher_running()) {
    return fail("the publisher thread stopped by on_deactivate");
  }
  if (controller.on_activate(state) != CallbackReturn::SUCCESS || !controller.publisher_running()) {
    return fail("on_activate again, with its publisher thread");
  }
  if (!cycle()) {
    return fail("update after reactivation");
  }
  if (controller.on_cleanup(state) != CallbackReturn::SUCCESS || controller.publisher_running()) {
    return fail("on_cleanup, which stops the publisher thread");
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
