// Drives a generated adapter with pose odometry (publish.odometry: pose) against the minimal
// ROS 2 API (tests/cpp/ros_api/) and checks what a navigation stack reads: ~/odom
// (nav_msgs/Odometry) and the odom -> base transform on /tf. Built by
// tests/generation/test_adapter_cpp.py with -DADAPTER_HEADER, -DADAPTER_CLASS, -DCORE_NS
// (-DPOSTURE_KINEMATICS for wheels on legs) and the package's tf_frame_prefix set to "~" (the namespace); run as `odometry <namespace>
// The measured wheels turn at the IK rates of one twist for a second (500 cycles); then:
//  * ~/odom and /tf were published 51 times: at the first cycle, then every 20 ms exactly
//    (10 cycles of 2 ms, the controller's clock in whole nanoseconds);
//  * the frames of ~/odom and of the transform are the expected strings, the same in both;
//  * the transform is the pose of ~/odom, the pose the closed-form arc of the twist;
//  * the covariances sit in the (x, y, yaw) rows of the 6 x 6 layout, z / roll / pitch 0;
//  * ~/reset_odometry puts the pose at the origin in the next cycle, ~/set_odometry (where the
//    distro ships control_msgs/SetOdometry) at the requested pose.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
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
    std::fprintf(stderr, "adapter odometry: %s\n", what);
    ++failures;
  }
}

std::pair<std::string, std::string> split(const std::string & full)
{
  const std::size_t slash = full.rfind('/');
  return { full.substr(0, slash), full.substr(slash + 1) };
}

double yaw_of(const geometry_msgs::msg::Quaternion & q) { return 2.0 * std::atan2(q.z, q.w); }

/// Until the publisher thread has published the last snapshot update() handed over (5 s at most):
/// the counts below are those of the cycles, not of the thread's pace.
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
}  // namespace

int main(int argc, char ** argv)
{
  if (argc != 4) {
    std::fprintf(stderr, "usage: odometry <namespace> <odom frame> <base frame>\n");
    return 2;
  }
  const std::string odom_frame = argv[2];
  const std::string base_frame = argv[3];
  ADAPTER_CLASS controller;
  const rclcpp_lifecycle::State state;
  check(controller.on_init() == CallbackReturn::SUCCESS, "on_init");
  const auto node = controller.get_node();
  node->namespace_ = argv[1];
  check(controller.on_configure(state) == CallbackReturn::SUCCESS, "on_configure");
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
  // Wheels on legs: the legs stand in the posture the reference IK below is taken at.
  for (std::size_t j = 0; j < core::kNumJoints; ++j) {
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (states[i] == std::string(core::kMotorNames[core::kNumWheels + j]) + "/position") {
        state_values[i] = core::kNominalPosture[j];
      }
    }
  }
#endif
  check(controller.on_activate(state) == CallbackReturn::SUCCESS, "on_activate");

  // The wheels turn at the IK rates of `tw`, as measured positions and velocities.
  const core::Twist tw{ 0.3, 0.0, 0.4 };
  const core::Core reference;
  const auto rates = reference.wheel_rates(tw);
  const double dt = 0.002;
  const int cycles = 500;
  for (int k = 1; k <= cycles; ++k) {
    for (std::size_t w = 0; w < core::kNumWheels; ++w) {
      for (std::size_t i = 0; i < states.size(); ++i) {
        const std::string wheel = core::kMotorNames[w];
        if (states[i] == wheel + "/velocity") {
          state_values[i] = rates[w];
        } else if (states[i] == wheel + "/position") {
          state_values[i] += rates[w] * dt;
        }
      }
    }
    check(controller.update(rclcpp::Time(static_cast<std::int64_t>(k) * 2000000), rclcpp::Duration::from_seconds(dt)) ==
            controller_interface::return_type::OK,
          "update");
    check(caught_up(controller), "the publisher thread did not publish the cycle");
  }
  const auto odom = node->find<rclcpp::Publisher<nav_msgs::msg::Odometry>>("~/odom");
  const auto tf = node->find<rclcpp::Publisher<tf2_msgs::msg::TFMessage>>("/tf");
  check(odom != nullptr && tf != nullptr, "no ~/odom (nav_msgs/Odometry) or /tf publisher");
  if (odom == nullptr || tf == nullptr) {
    return 1;
  }
  const nav_msgs::msg::Odometry & o = odom->last_;
  std::printf("adapter odometry: ~/odom published %zu times, /tf %zu times in %d cycles\n", odom->count_, tf->count_, cycles);
  check(odom->count_ == 1U + static_cast<std::size_t>(cycles) / 10U, "~/odom is not published at 50 Hz (odom_publish_rate)");
  check(tf->count_ == odom->count_, "/tf is not published with ~/odom");
  check(tf->last_.transforms.size() == 1, "/tf carries not exactly one transform");
  if (tf->last_.transforms.size() != 1) {
    return 1;
  }
  const geometry_msgs::msg::TransformStamped & t = tf->last_.transforms[0];
  std::printf("adapter odometry: namespace %s: ~/odom %s -> %s, /tf %s -> %s\n", argv[1], o.header.frame_id.c_str(),
              o.child_frame_id.c_str(), t.header.frame_id.c_str(), t.child_frame_id.c_str());
  check(o.header.frame_id == odom_frame && o.child_frame_id == base_frame, "~/odom's frames are not the expected ones");
  check(t.header.frame_id == o.header.frame_id && t.child_frame_id == o.child_frame_id, "/tf and ~/odom name other frames");
  check(t.header.stamp.sec == o.header.stamp.sec && t.header.stamp.nanosec == o.header.stamp.nanosec, "/tf and ~/odom are stamped differently");
  check(t.transform.translation.x == o.pose.pose.position.x && t.transform.translation.y == o.pose.pose.position.y &&
          t.transform.rotation.z == o.pose.pose.orientation.z && t.transform.rotation.w == o.pose.pose.orientation.w,
        "/tf is not the pose of ~/odom");
  // The closed-form arc of tw over the second driven (on_activate at t = 0 starts the period).
  const double time = static_cast<double>(cycles) * dt;
  const double th = tw.wz * time;
  const double x = tw.vx * std::sin(th) / tw.wz;
  const double y = tw.vx * (1.0 - std::cos(th)) / tw.wz;
  const double err = std::hypot(o.pose.pose.position.x - x, o.pose.pose.position.y - y);
  std::printf("adapter odometry: pose (%.12f, %.12f, %.12f), closed form (%.12f, %.12f, %.12f): |error| %.3g m\n",
              o.pose.pose.position.x, o.pose.pose.position.y, yaw_of(o.pose.pose.orientation), x, y, th, err);
  // 1e-9: the rounding of 500 periods is below 1e-12 (test_odometry.cpp's bound); a period
  // lost or counted twice would be 6e-4 m.
  check(err < 1e-9 && std::abs(yaw_of(o.pose.pose.orientation) - th) < 1e-9, "the pose is not the closed-form arc");
  check(std::abs(o.twist.twist.linear.x - tw.vx) < 1e-12 && std::abs(o.twist.twist.angular.z - tw.wz) < 1e-12,
        "the twist is not the driven one");
  const auto & p = o.pose.covariance;
  check(p[0] > 0.0 && p[7] > 0.0 && p[35] > 0.0, "the x, y, yaw variances are not positive");
  check(p[1] == p[6] && p[5] == p[30] && p[11] == p[31], "the pose covariance is not symmetric");
  check(p[14] == 0.0 && p[21] == 0.0 && p[28] == 0.0, "z, roll or pitch carry a variance");
  check(o.twist.covariance[0] > 0.0 && o.twist.covariance[35] > 0.0 && o.twist.covariance[14] == 0.0,
        "the twist covariance is not in the (vx, vy, wz) rows");

  // Reset and set: applied in the next cycle.
  int k = cycles;
  const auto next = [&]() {  // cycles up to the next ~/odom (at most one period of 50 Hz)
    const std::size_t published = odom->count_;
    for (int n = 0; n < 10 && odom->count_ == published; ++n) {
      ++k;
      (void)controller.update(rclcpp::Time(static_cast<std::int64_t>(k) * 2000000), rclcpp::Duration::from_seconds(dt));
      check(caught_up(controller), "the publisher thread did not publish the cycle");
    }
    check(odom->count_ == published + 1U, "no ~/odom within 20 ms");
  };
  // The wheels stand (position deltas of 0) until the next ~/odom, up to 9 cycles after the one
  // that applies the pose; its covariance restarts from 0 (9 periods of rate noise since).
  const double driven_variance = o.pose.covariance[0];
  const auto reset = node->find<rclcpp::Service<std_srvs::srv::Trigger>>("~/reset_odometry");
  check(reset != nullptr, "no ~/reset_odometry");
  if (reset != nullptr) {
    auto response = std::make_shared<std_srvs::srv::Trigger::Response>();
    reset->call(std::make_shared<std_srvs::srv::Trigger::Request>(), response);
    check(response->success, "~/reset_odometry refused");
    next();
    check(odom->last_.pose.pose.position.x == 0.0 && odom->last_.pose.pose.position.y == 0.0 &&
            odom->last_.pose.pose.orientation.z == 0.0 && odom->last_.pose.covariance[0] < 0.1 * driven_variance,
          "~/reset_odometry did not put the pose at the origin");
  }
#if __has_include("control_msgs/srv/set_odometry.hpp")  // as the adapter decides
  const auto set = node->find<rclcpp::Service<control_msgs::srv::SetOdometry>>("~/set_odometry");
  check(set != nullptr, "no ~/set_odometry although control_msgs ships SetOdometry");
  if (set != nullptr) {
    auto request = std::make_shared<control_msgs::srv::SetOdometry::Request>();
    auto response = std::make_shared<control_msgs::srv::SetOdometry::Response>();
    request->x = 1.0;
    request->y = -2.0;
    request->yaw = 0.5;
    set->call(request, response);
    check(response->success, "~/set_odometry refused");
    next();
    check(odom->last_.pose.pose.position.x == 1.0 && odom->last_.pose.pose.position.y == -2.0 &&
            std::abs(yaw_of(odom->last_.pose.pose.orientation) - 0.5) < 1e-15,
          "~/set_odometry did not set the pose");
    request->z = 0.1;  // not planar: refused
    set->call(request, response);
    check(!response->success, "~/set_odometry took a z");
  }
  std::printf("adapter odometry: ~/reset_odometry and ~/set_odometry applied\n");
#else
  std::printf("adapter odometry: ~/reset_odometry applied; no control_msgs/SetOdometry on this distro\n");
#endif
  check(controller.on_deactivate(state) == CallbackReturn::SUCCESS, "on_deactivate");
  return failures == 0 ? 0 : 1;
}
