// Drives one generated core's pose odometry with recorded wheel data (no ROS), for
// tests/generation/test_odometry_comparison.py.
//
//   g++ -std=c++17 -I<pkg>/include -DMULINEX_NAMESPACE=<pkg>
//       -DMULINEX_CORE_HEADER='"<pkg>/core.hpp"' driver.cpp
//
// stdin:  "ik vx vy wz"             -> prints "ik <name> <rate> ..." (the core's IK of the twist)
//         "source position|velocity" then "t p_0 .. p_{K-1} v_0 .. v_{K-1}" lines (the first is
//         the reset), then "end"    -> prints "pose x y yaw" after the last line
// Numbers are printed with 17 significant digits.
#include <array>
#include <cstddef>
#include <cstdio>
#include <iostream>
#include <string>

#include MULINEX_CORE_HEADER

namespace core = MULINEX_NAMESPACE::core;

int main()
{
  std::string word;
  core::Params params;
  bool started = false;
  core::Config config;
  core::Core c;
  core::State s{};
  core::Commands out{};
  while (std::cin >> word) {
    if (word == "ik") {
      core::Twist t{};
      std::cin >> t.vx >> t.vy >> t.wz;
      const std::array<double, core::kNumWheels> rates = c.wheel_rates(t);
      std::printf("ik");
      for (std::size_t i = 0; i < core::kNumWheels; ++i) {
        std::printf(" %s %.17g", core::kMotorNames[i], rates[i]);
      }
      std::printf("\n");
    } else if (word == "source") {
      std::cin >> word;
      params.odometry_source = word == "velocity" ? core::OdometrySource::kVelocity : core::OdometrySource::kPosition;
      const char * error = nullptr;
      if (!core::make_config(params, config, &error)) {
        std::printf("error %s\n", error);
        return 1;
      }
      c = core::Core(config);
      started = false;
    } else if (word == "t") {
      double now = 0.0;
      std::cin >> now;
      for (std::size_t i = 0; i < core::kNumWheels; ++i) {
        std::cin >> s.position[i];
      }
      for (std::size_t i = 0; i < core::kNumWheels; ++i) {
        std::cin >> s.velocity[i];
      }
      if (!started) {
        c.reset(now, s);
        started = true;
      } else {
        c.update(now, s, core::Inputs{}, out);
      }
    } else if (word == "end") {
      const core::Pose2d & p = c.pose_odometry().pose();
      std::printf("pose %.17g %.17g %.17g\n", p.x, p.y, p.yaw);
    } else {
      std::printf("error unknown word %s\n", word.c_str());
      return 1;
    }
  }
  return 0;
}
