// Drives a chainable generated adapter (command.chainable) against the minimal ROS 2 API
// (tests/cpp/ros_api/) as the controller_manager does in a chain: on_init, on_configure,
// export_reference_interfaces(), set_chained_mode(), interfaces assigned, on_activate, then
// ~/activate_srv and two phases of 100 cycles (2 ms):
//  A. a twist on ~/twist_cmd every cycle, the reference interfaces left alone;
//  B. the same twist written through the exported reference interfaces every cycle (as a
//     preceding controller's update() does; the last joint's position reference too, where the
//     robot has joints), nothing on the topic.
// Run as `chained chained` it checks that A leaves every wheel command at exactly 0, that B
// turns every wheel the IK turns in the IK's direction (and commands the joint's position),
// and that B's values are consumed; as `chained topic` that A turns the wheels as B did
// chained and that B's values are never read. Built by tests/generation/test_adapter_cpp.py
// with -DADAPTER_HEADER, -DADAPTER_CLASS, -DCORE_NS (-DPOSTURE_KINEMATICS), sanitized.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include ADAPTER_HEADER

namespace
{
using controller_interface::CallbackReturn;
namespace core = CORE_NS;

int failures = 0;

void check(bool ok, const char * what)
{
  if (!ok) {
    std::fprintf(stderr, "adapter chained: %s\n", what);
    ++failures;
  }
}

std::pair<std::string, std::string> split(const std::string & full)
{
  const std::size_t slash = full.rfind('/');
  return { full.substr(0, slash), full.substr(slash + 1) };
}

std::size_t index_of(const std::vector<std::string> & names, const std::string & name)
{
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

// The exported interfaces: by value on Humble, shared pointers from 4.0 (Jazzy).
#if HARDWARE_INTERFACE_VERSION_GTE(4, 0, 0)
hardware_interface::CommandInterface & deref(const std::shared_ptr<hardware_interface::CommandInterface> & i) { return *i; }
#else
hardware_interface::CommandInterface & deref(hardware_interface::CommandInterface & i) { return i; }
#endif

void write(hardware_interface::CommandInterface & interface, double value)
{
#if HARDWARE_INTERFACE_VERSION_GTE(4, 20, 0)
  check(interface.set_value(value), "a reference interface refused a value");
#else
  interface.set_value(value);
#endif
}

double read(const hardware_interface::CommandInterface & interface)
{
#if HARDWARE_INTERFACE_VERSION_GTE(4, 27, 0)
  return interface.get_optional<double>().value_or(0.0);
#else
  return interface.get_value();
#endif
}
}  // namespace

int main(int argc, char ** argv)
{
  if (argc != 2 || (std::string(argv[1]) != "chained" && std::string(argv[1]) != "topic")) {
    std::fprintf(stderr, "usage: chained chained|topic\n");
    return 2;
  }
  const bool chained = std::string(argv[1]) == "chained";
  ADAPTER_CLASS controller;
  const rclcpp_lifecycle::State state;
  const auto node = controller.get_node();
  node->name_ = "base_controller";  // the name the controller_manager gives the node
  check(controller.on_init() == CallbackReturn::SUCCESS, "on_init");
  check(controller.on_configure(state) == CallbackReturn::SUCCESS, "on_configure");

  auto references = controller.export_reference_interfaces();
  check(references.size() == core::kNumReferenceInterfaces, "not every reference interface is exported");
  if (references.size() != core::kNumReferenceInterfaces) {
    return 1;
  }
  std::vector<std::string> reference_names;
  for (std::size_t i = 0; i < references.size(); ++i) {
    reference_names.push_back(deref(references[i]).get_name());
    check(reference_names.back() == "base_controller/" + std::string(core::kReferenceInterfaces[i]), "a reference interface is misnamed");
    check(std::isnan(read(deref(references[i]))), "a reference interface does not start at NaN");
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
#ifdef POSTURE_KINEMATICS
  for (std::size_t j = 0; j < core::kNumJoints; ++j) {  // the legs stand in the nominal posture
    state_values[index_of(states, std::string(core::kMotorNames[core::kNumWheels + j]) + "/position")] = core::kNominalPosture[j];
  }
#endif
  check(controller.set_chained_mode(chained), "set_chained_mode refused");
  check(controller.is_in_chained_mode() == chained, "not in the requested mode");
  check(controller.on_activate(state) == CallbackReturn::SUCCESS, "on_activate");
  const auto activate = node->find<rclcpp::Service<std_srvs::srv::SetBool>>("~/activate_srv");
  check(activate != nullptr, "no ~/activate_srv");
  if (activate == nullptr) {
    return 1;
  }
  auto request = std::make_shared<std_srvs::srv::SetBool::Request>();
  auto response = std::make_shared<std_srvs::srv::SetBool::Response>();
  request->data = true;
  activate->call(request, response);
  check(response->success, "~/activate_srv refused");

  const auto topic = node->find<rclcpp::Subscription<geometry_msgs::msg::Twist>>("~/twist_cmd");
  check(topic != nullptr, "no ~/twist_cmd (geometry_msgs/Twist)");
  if (topic == nullptr) {
    return 1;
  }
  const core::Twist tw{ 0.2, core::features::kLateral ? 0.1 : 0.0, 0.3 };
  const core::Core reference;
  const auto rates = reference.wheel_rates(tw);
  auto message = std::make_shared<geometry_msgs::msg::Twist>();
  message->linear.x = tw.vx;
  message->linear.y = tw.vy;
  message->angular.z = tw.wz;
  std::int64_t k = 0;
  const auto cycle = [&]() {
    ++k;
    check(controller.update(rclcpp::Time(k * 2000000), rclcpp::Duration::from_seconds(0.002)) == controller_interface::return_type::OK, "update");
  };
  const auto wheels_follow = [&]() {  // every wheel the IK turns turns in its direction
    bool follow = true;
    for (std::size_t w = 0; w < core::kNumWheels; ++w) {
      const double command = command_values[index_of(commands, std::string(core::kMotorNames[w]) + "/velocity")];
      follow = follow && (rates[w] == 0.0 || command * rates[w] > 0.0);
    }
    return follow;
  };
  const auto wheels_still = [&]() {
    bool still = true;
    for (std::size_t w = 0; w < core::kNumWheels; ++w) {
      still = still && command_values[index_of(commands, std::string(core::kMotorNames[w]) + "/velocity")] == 0.0;
    }
    return still;
  };

  // A: the topic.
  bool still = true;
  for (int n = 0; n < 100; ++n) {
    topic->deliver(message);
    cycle();
    still = still && wheels_still();
  }
  if (chained) {
    check(still, "a ~/twist_cmd message moved the wheels in chained mode");
  } else {
    check(wheels_follow(), "~/twist_cmd does not drive the wheels outside chained mode");
  }
  std::printf("adapter chained (%s): after 100 twists on ~/twist_cmd the wheels %s\n", argv[1], still ? "stand" : "turn");

  // B: the reference interfaces.
  const std::size_t vx = index_of(reference_names, "base_controller/linear/x/velocity");
  const std::size_t vy = index_of(reference_names, "base_controller/linear/y/velocity");
  const std::size_t wz = index_of(reference_names, "base_controller/angular/z/velocity");
  check(vx < references.size() && wz < references.size(), "no linear/x or angular/z velocity reference");
  check((vy < references.size()) == core::features::kLateral, "a linear/y velocity reference exactly where the drive moves sideways");
  bool consumed = true;
  bool kept = true;
  for (int n = 0; n < 100; ++n) {
    write(deref(references[vx]), tw.vx);
    if (vy < references.size()) {
      write(deref(references[vy]), tw.vy);
    }
    write(deref(references[wz]), tw.wz);
#if defined(CHAINED_JOINT)
    write(deref(references.back()), 0.05);  // the last joint's position
#endif
    cycle();
    std::vector<std::size_t> written = { vx, wz };
    if (vy < references.size()) {
      written.push_back(vy);
    }
#if defined(CHAINED_JOINT)
    written.push_back(references.size() - 1);
#endif
    for (const std::size_t i : written) {
      consumed = consumed && std::isnan(read(deref(references[i])));
      kept = kept && !std::isnan(read(deref(references[i])));
    }
  }
  if (chained) {
    check(wheels_follow(), "the reference interfaces do not drive the wheels in chained mode");
    check(consumed, "a reference value was not consumed");
#if defined(CHAINED_JOINT)
    const std::size_t last = core::kNumJoints - 1;
    const double expected = std::min(std::max(0.05, core::kLowerLimit[last]), core::kUpperLimit[last]);
    const double got = command_values[index_of(commands, std::string(core::kMotorNames[core::kNumWheels + last]) + "/position")];
    if (got != expected) {
      std::fprintf(stderr, "adapter chained: position command %.17g, reference %.17g\n", got, expected);
    }
    check(got == expected, "the joint's position reference is not its position command");
#endif
  } else {
    check(kept, "a reference value was read outside chained mode");
  }
  std::printf("adapter chained (%s): after 100 references the wheels %s, the values %s\n", argv[1],
              wheels_follow() ? "follow the IK" : "do not follow the IK", consumed ? "consumed" : (kept ? "kept" : "mixed"));
  check(controller.on_deactivate(state) == CallbackReturn::SUCCESS, "on_deactivate");
  return failures == 0 ? 0 : 1;
}
