// Random events of the property harness: valid Params (every tunable the core has, with the
// values that matter: limits of 0, tiny posture durations that force stretching, targets at the
// URDF limits, small EMA windows so that the supervisor decides within a sequence, every
// critical strategy, the filter on and off), per-sequence profiles (how often each kind of event
// happens), measurements (temperatures and voltages normal / warm / hot / non-finite), service
// requests alone and combined, twists, deadline misses, heartbeats with long gaps, and the named
// JointsCommand messages of ~/joints_reference and ~/direct_wheels_cmd, merged with the core's
// merge functions and checked against a re-implementation of their semantics.
#ifndef MULINEX_PROPERTIES__EVENTS_HPP_
#define MULINEX_PROPERTIES__EVENTS_HPP_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "common.hpp"
#include "model.hpp"

namespace MULINEX_NAMESPACE::core::props
{
/// An "interesting" double: mostly in [-scale, scale], sometimes at +-scale exactly, zero,
/// negative zero, huge, the largest double, subnormal, NaN or +-infinity.
inline double wild(Rng & r, double scale)
{
  const std::uint64_t k = r.below(100);
  const double sign = r.chance(0.5) ? 1.0 : -1.0;
  if (k < 68) {
    return r.uniform(-scale, scale);
  }
  if (k < 76) {
    return sign * scale;
  }
  if (k < 80) {
    return r.chance(0.5) ? 0.0 : -0.0;
  }
  if (k < 84) {
    return sign * r.uniform(10.0, 1000.0) * std::max(scale, 1.0);
  }
  if (k < 87) {
    return sign * std::pow(10.0, r.uniform(6.0, 300.0));
  }
  if (k < 89) {
    return sign * kMax;
  }
  if (k < 90) {
    return sign * std::numeric_limits<double>::denorm_min();
  }
  if (k < 95) {
    return kNaN;
  }
  return sign * kInf;
}

inline bool same(double a, double b)
{
  return a == b || (std::isnan(a) && std::isnan(b));
}

/// How often each kind of event happens in one sequence.
struct Profile
{
  std::uint64_t cycles = 0;
  double base_dt = kControlPeriod;
  double p_request = 0.0;
  double p_twist = 0.0;
  double p_miss = 0.0;
  double p_reference = 0.0;
  double p_wheel_command = 0.0;
  double p_config = 0.0;
  double p_clock = 0.0;
  double p_bad = 0.0;
  double p_follow = 0.0;   // measured positions track the commands
  int heartbeat_kind = 0;  // 0 never, 1 every cycle, 2 every `heartbeat_period`, 3 bursts
  std::uint64_t heartbeat_period = 1;
  double p_heartbeat_gap = 0.0;  // bursts: chance per cycle that the sender stops / resumes
  bool heartbeat_on = true;      // bursts: the sender is alive
  double p_level = 0.0;          // chance per cycle that the temperature / voltage level changes
  int temperature_level = 0;     // 0 cool, 1 in the hysteresis band, 2 warm, 3 hot
  int voltage_level = 0;         // 0 charged, 1 in the hysteresis band, 2 low
  bool all_motors = false;       // the level applies to every motor, else to one
  std::size_t hot_motor = 0;
};

/// What the draws produced, for the summary.
struct Drawn
{
  std::uint64_t twists = 0;
  std::uint64_t references_merged = 0;
  std::uint64_t wheel_commands_merged = 0;
  std::uint64_t unknown_names = 0;
  std::uint64_t configs = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t heartbeat_gaps = 0;
  std::uint64_t bad_measurements = 0;
  std::uint64_t clock_back = 0;
  std::uint64_t clock_jump = 0;
  std::uint64_t requests = 0;
};

template <class T>
class Events
{
public:
  using ConfigT = typename T::Config;
  using ParamsT = typename T::Params;
  using StateT = typename T::State;
  using InputsT = typename T::Inputs;
  using CommandsT = typename T::Commands;

  Drawn drawn{};

  // -------------------------------------------------------------------------------------------
  // Parameters: valid for make_config (the few it refuses are drawn again).
  ParamsT random_params(Rng & r) const
  {
    ParamsT p{};
    p.input_frequency = r.pick(std::array<double, 6>{{100.0, 100.0, 50.0, 500.0, 1.0, 1000.0}});
    if (r.chance(0.5)) {
      p.input_frequency = r.uniform(0.5, 2000.0);
    }
    p.deadline_misses_to_inactive =
      r.pick(std::array<std::uint32_t, 6>{{1U, 2U, 3U, 10U, 25U, 1000U}});
    if (r.chance(0.3)) {
      p.deadline_misses_to_inactive = static_cast<std::uint32_t>(1 + r.below(60));
    }
    if constexpr (T::kIk) {
      p.on_stream_loss = r.chance(0.5) ? StreamLoss::kStop : StreamLoss::kInactive;
    }
    randomize_wheels(p, r);
    randomize_timeouts(p, r);
    randomize_postures(p, r);
    randomize_safety(p, r);
    return p;
  }

  bool random_config(Rng & r, ConfigT & out) const
  {
    for (int attempt = 0; attempt < 20; ++attempt) {
      ConfigT c{};
      const char * error = nullptr;
      if (make_config(random_params(r), c, &error)) {
        out = c;
        return true;
      }
    }
    return false;
  }

  static double timeout(Rng & r, double d)
  {
    const std::uint64_t k = r.below(10);
    return k < 3 ? d : (k < 6 ? r.uniform(0.001, 0.05) : r.uniform(0.05, 2.0));
  }

  template <class Q>
  static void randomize_timeouts(Q & p, Rng & r)
  {
    if constexpr (features::kWheels) {
      p.wheels_reference_timeout = timeout(r, p.wheels_reference_timeout);
      p.wheel_saturation = r.chance(0.3) ? WheelSaturation::kClampWheels : WheelSaturation::kScaleTwist;
      p.saturation_margin = r.chance(0.5) ? 0.0 : r.uniform(0.0, 0.5);
    }
    if constexpr (features::kJoints) {
      p.joints_reference_timeout = timeout(r, p.joints_reference_timeout);
    }
    if constexpr (features::kSim) {
      p.sim_kp = r.chance(0.1) ? 0.0 : r.uniform(0.0, 500.0);
      p.sim_kd = r.chance(0.1) ? 0.0 : r.uniform(0.0, 50.0);
    }
    (void)p;
    (void)r;
  }

  template <class Q>
  static void randomize_wheels(Q & p, Rng & r)
  {
    if constexpr (T::kIk) {
      p.wheel_rad = r.uniform(0.01, 0.4);
      const auto draw_limit = [&r](double d) {
        const std::uint64_t k = r.below(10);
        return k == 0 ? 0.0 : (k == 1 ? d : r.uniform(0.01, 8.0));  // 0: the axis disabled
      };
      p.twist_limit_x = draw_limit(p.twist_limit_x);
      if constexpr (features::kLateral) {
        p.twist_limit_y = draw_limit(p.twist_limit_y);
      } else if (r.chance(0.2)) {
        p.twist_limit_y = r.uniform(0.0, 3.0);  // differential: vy has no effect on the wheels
      }
      p.twist_limit_z = draw_limit(p.twist_limit_z);
      p.lpf_enabled = r.chance(0.5);
      p.lpf_cutoff_freq = r.pick(
        std::array<double, 5>{
          {p.lpf_cutoff_freq, r.uniform(0.05, 5.0), r.uniform(5.0, 200.0), 1e6, 1e-3}});
      p.wheel_mode_direct = r.chance(0.3);
      if constexpr (features::kMotionLimits) {  // 0: not limited
        const auto bound = [&r](double lo, double hi) { return r.chance(0.3) ? 0.0 : r.uniform(lo, hi); };
        p.accel_limit_x = bound(0.2, 20.0);
        p.decel_limit_x = bound(0.2, 40.0);
        p.jerk_limit_x = bound(1.0, 400.0);
        p.accel_limit_y = bound(0.2, 20.0);
        p.decel_limit_y = bound(0.2, 40.0);
        p.jerk_limit_y = bound(1.0, 400.0);
        p.accel_limit_z = bound(0.2, 40.0);
        p.decel_limit_z = bound(0.2, 80.0);
        p.jerk_limit_z = bound(1.0, 800.0);
      }
    }
    if constexpr (features::kDriveshaft) {
      p.driveshaft_x = r.uniform(0.02, 1.5);
      p.driveshaft_y = r.uniform(0.02, 1.5);
      p.mecanum_angle = r.chance(0.6) ? 135.0 : r.uniform(10.0, 170.0);
    }
    if constexpr (features::kTrackWidth) {
      p.track_width = r.uniform(0.05, 3.0);
    }
    (void)p;
    (void)r;
  }

  /// A position of joint j: at either limit, or within them.
  static double joint_target(Rng & r, std::size_t j)
  {
    const std::uint64_t k = r.below(10);
    const double lo = std::max(kLowerLimit[j], -10.0);
    const double hi = std::min(kUpperLimit[j], 10.0);
    return k == 0 ? kLowerLimit[j] : (k == 1 ? kUpperLimit[j] : r.uniform(lo, hi));
  }

  /// Durations from tiny (stretched for the velocity limits) to long, targets at and within the
  /// limits (entries a segment does not move: anything, even NaN: unused), end gains in [0, 1].
  template <class Q>
  static void randomize_postures(Q & p, Rng & r)
  {
    if constexpr (T::kPostures) {
      for (std::size_t i = 0; i < P; ++i) {
        auto & q = p.postures[i];
        for (std::size_t k = 0; k < kPostures[i].segments; ++k) {
          const std::uint64_t d = r.below(10);
          q.duration[k] =
            d < 3 ? r.uniform(1e-4, 0.01)
                  : (d < 7 ? r.uniform(0.01, 0.3) : (d < 9 ? r.uniform(0.3, 6.0) : q.duration[k]));
          for (std::size_t j = 0; j < J; ++j) {
            q.target[k][j] = kPostures[i].moves[k][j]
                               ? joint_target(r, j)
                               : (r.chance(0.5) ? kNaN : r.uniform(-1e3, 1e3));
          }
        }
        const auto gain = [&r]() {
          const std::uint64_t k = r.below(4);
          return k == 0 ? 0.0 : (k == 1 ? 1.0 : r.uniform());
        };
        q.end_kp_scale = gain();
        q.end_kd_scale = gain();
      }
    }
    (void)p;
    (void)r;
  }

  template <class Q>
  static void randomize_safety(Q & p, Rng & r)
  {
    if constexpr (T::kSafety) {
      auto & s = p.safety;
      s.enabled = r.chance(0.85);
      s.temp_warning_threshold = r.uniform(30.0, 70.0);
      s.temp_critical_threshold = s.temp_warning_threshold + r.uniform(0.5, 20.0);
      s.temp_recovery_hysteresis = r.chance(0.1) ? 0.0 : r.uniform(0.0, 10.0);
      s.battery_min_voltage = r.uniform(10.0, 30.0);
      s.volt_recovery_hysteresis = r.chance(0.1) ? 0.0 : r.uniform(0.0, 3.0);
      s.ema_window_samples = r.pick(std::array<std::int64_t, 9>{{1, 1, 2, 3, 5, 8, 20, 50, 5000}});
      s.critical_strategy = r.pick(
        std::array<CriticalStrategy, 3>{
          {CriticalStrategy::kStop, CriticalStrategy::kDamping, CriticalStrategy::kDefaultConfig}});
      s.damping_duration = r.pick(
        std::array<double, 5>{
          {1e-3, r.uniform(0.005, 0.1), r.uniform(0.1, 1.0), 3.0, r.uniform(1e-5, 1e-3)}});
      s.heartbeat_timeout = r.pick(
        std::array<double, 5>{
          {0.0, r.uniform(0.005, 0.05), r.uniform(0.05, 0.5), 1.0, r.uniform(0.002, 0.02)}});
      if constexpr (T::kStrategyJoints) {
        for (std::size_t j = 0; j < J; ++j) {
          s.default_config[j] = joint_target(r, j);
        }
      }
    }
    (void)p;
    (void)r;
  }

  // -------------------------------------------------------------------------------------------
  Profile random_profile(Rng & r) const
  {
    Profile f;
    f.cycles = 20 + r.below(181);
    f.base_dt =
      r.pick(std::array<double, 7>{{kControlPeriod, kControlPeriod, 0.01, 0.01, 0.05, 0.25, 1.0}});
    f.p_request = r.pick(std::array<double, 4>{{0.01, 0.04, 0.1, 0.3}});
    f.p_twist = r.pick(std::array<double, 5>{{0.0, 0.02, 0.3, 0.9, 1.0}});
    f.p_miss = r.pick(std::array<double, 4>{{0.0, 0.0, 0.05, 0.3}});
    f.p_reference = r.pick(std::array<double, 4>{{0.0, 0.05, 0.3, 0.8}});
    f.p_wheel_command = r.pick(std::array<double, 4>{{0.0, 0.05, 0.3, 0.8}});
    f.p_config = r.pick(std::array<double, 4>{{0.0, 0.0, 0.01, 0.08}});
    f.p_clock = r.pick(std::array<double, 3>{{0.0, 0.01, 0.08}});
    f.p_bad = r.pick(std::array<double, 3>{{0.0, 0.01, 0.1}});
    f.p_follow = r.uniform();
    f.heartbeat_kind = static_cast<int>(r.below(4));
    f.heartbeat_period = 1 + r.below(60);
    f.p_heartbeat_gap = r.pick(std::array<double, 3>{{0.01, 0.05, 0.2}});
    f.p_level = r.pick(std::array<double, 4>{{0.0, 0.01, 0.05, 0.2}});
    f.temperature_level = r.chance(0.5) ? 0 : static_cast<int>(r.below(4));
    f.voltage_level = r.chance(0.6) ? 0 : static_cast<int>(r.below(3));
    f.all_motors = r.chance(0.1);
    f.hot_motor = static_cast<std::size_t>(r.below(M));
    return f;
  }

  // -------------------------------------------------------------------------------------------
  // Time: the period, 0, small and huge backward jumps, huge forward jumps.
  double time_step(Rng & r, const Profile & f)
  {
    if (!r.chance(f.p_clock)) {
      return f.base_dt;
    }
    switch (r.below(5)) {
      case 0:
        return 0.0;
      case 1:
        ++drawn.clock_back;
        return -r.uniform(0.0, 5.0 * f.base_dt);
      case 2:
        ++drawn.clock_back;
        return -r.uniform(1.0, 1.0e6);
      case 3:
        ++drawn.clock_jump;
        return r.uniform(5.0, 1.0e6);
      default:
        return r.uniform(0.0, 20.0 * f.base_dt);
    }
  }

  static double joint_lo(std::size_t motor)
  {
    return motor < W ? -kInf : std::max(kLowerLimit[motor - W], -10.0);
  }
  static double joint_hi(std::size_t motor)
  {
    return motor < W ? kInf : std::min(kUpperLimit[motor - W], 10.0);
  }

  static double bad_position(Rng & r, std::size_t i)
  {
    const std::uint64_t k = r.below(8);
    if (i >= W) {
      if (k == 0) {
        return joint_lo(i);  // at the limits exactly
      }
      if (k == 1) {
        return joint_hi(i);
      }
      if (k == 2) {
        return joint_lo(i) - r.uniform(0.0, 3.0);  // beyond them
      }
      if (k == 3) {
        return joint_hi(i) + r.uniform(0.0, 3.0);
      }
    } else if (k < 4) {
      return r.uniform(-1e7, 1e7);  // wheels turn without limits
    }
    // moteus reports float32: the largest finite garbage is ~3.4e38
    return r.pick(std::array<double, 6>{{kNaN, kInf, -kInf, 3.4e38, -3.4e38, kNaN}});
  }

  void initial_state(Rng & r, StateT & state) const
  {
    for (std::size_t i = 0; i < M; ++i) {
      state.position[i] =
        i < W ? r.uniform(-100.0, 100.0) : r.uniform(joint_lo(i) - 0.3, joint_hi(i) + 0.3);
    }
    if (r.chance(0.1)) {
      state.position[static_cast<std::size_t>(r.below(M))] = kNaN;
    }
  }

  /// One cycle's measurements: positions that follow the commands (or drift), velocities,
  /// efforts, motor temperatures and distributor voltages at the profile's levels.
  void measure(Rng & r, Profile & f, const Model<T> & m, const CommandsT & out, StateT & state)
  {
    for (std::size_t i = 0; i < M; ++i) {
      double & q = state.position[i];
      if (!std::isfinite(q) || std::abs(q) > 1e30) {
        q = i < W ? 0.0 : 0.5 * (joint_lo(i) + joint_hi(i));
      }
      if (r.chance(f.p_follow) && m.mode != Mode::kInactive && std::isfinite(out.position[i])) {
        q = out.position[i] + r.uniform(-0.01, 0.01);
      } else {
        q += r.uniform(-0.05, 0.05);
      }
      state.velocity[i] = r.uniform(-30.0, 30.0);
      state.effort[i] = r.uniform(-25.0, 25.0);
      if (r.chance(f.p_bad)) {
        ++drawn.bad_measurements;
        state.position[i] = bad_position(r, i);
      }
      if (r.chance(f.p_bad)) {
        state.velocity[i] = r.pick(std::array<double, 5>{{kNaN, kInf, -kInf, 1e38, -1e38}});
      }
      if (r.chance(f.p_bad)) {
        state.effort[i] = r.pick(std::array<double, 5>{{kNaN, kInf, -kInf, 3e38, -3e38}});
      }
    }
    if (r.chance(f.p_level)) {
      f.temperature_level = static_cast<int>(r.below(4));
    }
    if (r.chance(f.p_level)) {
      f.voltage_level = static_cast<int>(r.below(3));
    }
    measure_safety(r, f, m, state);
  }

  template <class St>
  void measure_safety(Rng & r, const Profile & f, const Model<T> & m, St & state)
  {
    double warn = 50.0, crit = 57.0, hyst = 5.0, vmin = 24.0, vhyst = 1.0;
    if constexpr (T::kSafety) {
      const auto & s = m.config.params.safety;
      warn = s.temp_warning_threshold;
      crit = s.temp_critical_threshold;
      hyst = s.temp_recovery_hysteresis;
      vmin = s.battery_min_voltage;
      vhyst = s.volt_recovery_hysteresis;
    }
    (void)m;
    const auto garbage = [&r]() {
      return r.pick(std::array<double, 5>{{kNaN, kInf, -kInf, 3.4e38, -3.4e38}});
    };
    if constexpr (T::kTemperature) {
      for (std::size_t i = 0; i < M; ++i) {
        const int level = (f.all_motors || i == f.hot_motor) ? f.temperature_level : 0;
        double t = 0.0;
        switch (level) {
          case 1:
            t = r.uniform(warn - hyst, warn);
            break;
          case 2:
            t = r.uniform(warn, crit);
            break;
          case 3:
            t = crit + r.uniform(0.01, 40.0);
            break;
          default:
            t = r.uniform(warn - hyst - 30.0, warn - hyst - 0.01);  // may be <= 0: no sensor
            break;
        }
        state.temperature[i] = r.chance(f.p_bad * 0.3) ? garbage() : t;
      }
    }
    if constexpr (T::kVoltage) {
      for (std::size_t i = 0; i < D; ++i) {
        double v = vmin + vhyst + r.uniform(0.01, 10.0);
        if (f.voltage_level == 1) {
          v = r.uniform(vmin, vmin + vhyst);
        } else if (f.voltage_level == 2) {
          v = vmin - r.uniform(0.01, 10.0);
        }
        state.distributor_voltage[i] = r.chance(f.p_bad * 0.3) ? garbage() : v;
      }
    }
    (void)r;
    (void)f;
    (void)state;
    (void)garbage;
    (void)warn;
    (void)crit;
    (void)hyst;
    (void)vmin;
    (void)vhyst;
  }

  // -------------------------------------------------------------------------------------------
  /// The request bits of one cycle: one service alone, or several in one control period, now
  /// and then with bits no service sets (ignored).
  std::uint32_t requests(Rng & r, const Profile & f, std::uint64_t cycle)
  {
    std::uint32_t bits = 0;
    if (cycle == 0 && r.chance(0.5)) {
      bits = kRequestActivate;
    } else if (cycle <= 1 && P > 0 && r.chance(0.25)) {
      bits = posture_request(static_cast<std::size_t>(r.below(P)));
    } else if (r.chance(f.p_request)) {
      const std::uint64_t k = r.below(10);
      const std::size_t n = k < 6 ? 1 : (k < 9 ? 2 + static_cast<std::size_t>(r.below(2)) : 5);
      for (std::size_t i = 0; i < n; ++i) {
        bits |= one_request(r);
      }
    }
    if (r.chance(0.002)) {
      bits |= 0xF0U | (0xFFFFFFFFU << std::min<std::size_t>(8 + P, 31));  // unknown: ignored
    }
    drawn.requests += bits != 0U ? 1U : 0U;
    return bits;
  }

  static std::uint32_t one_request(Rng & r)
  {
    const std::uint64_t kinds = 2 + (T::kWheelModes ? 2 : 0) + P;
    const std::uint64_t k = r.below(kinds + 1);  // activate twice as often
    if (k <= 1) {
      return k == 0 ? kRequestActivate : kRequestEmergency;
    }
    if (k == 2) {
      return kRequestActivate;
    }
    if (T::kWheelModes && k <= 4) {
      return k == 3 ? kRequestWheelModeIk : kRequestWheelModeDirect;
    }
    return posture_request(static_cast<std::size_t>(k - (T::kWheelModes ? 5 : 3)));
  }

  template <class In>
  void twist_and_misses(Rng & r, const Profile & f, const Model<T> & m, In & in)
  {
    if constexpr (T::kIk) {
      if (r.chance(f.p_twist)) {
        in.has_twist = true;
        const auto lim = m.twist_limits();
        in.twist.vx = wild(r, 1.5 * std::max(lim[0], 0.1));
        in.twist.vy = wild(r, 1.5 * std::max(lim[1], 0.1));
        in.twist.wz = wild(r, 1.5 * std::max(lim[2], 0.1));
        ++drawn.twists;
      }
      if (r.chance(f.p_miss)) {
        const std::uint64_t k = r.below(20);
        const std::uint32_t threshold = m.config.params.deadline_misses_to_inactive;
        std::uint64_t n = 1;
        if (k >= 12 && k < 17) {
          n = 1 + r.below(static_cast<std::uint64_t>(threshold) + 3);
        } else if (k >= 17) {
          n = 100 + r.below(1000000);
        }
        if (r.chance(0.1)) {
          n = 0xFFFFFFFFULL - r.below(4);  // near 2^32: the 32-bit counter saturates
        }
        in.deadline_misses = static_cast<std::uint32_t>(n);
      }
    }
    (void)r;
    (void)f;
    (void)m;
    (void)in;
  }

  /// Heartbeats of this cycle: never, every cycle, periodic, or in bursts with long gaps.
  std::uint32_t heartbeats(Rng & r, Profile & f, std::uint64_t cycle)
  {
    std::uint32_t n = 0;
    switch (f.heartbeat_kind) {
      case 1:
        n = 1;
        break;
      case 2:
        n = cycle % f.heartbeat_period == 0 ? 1U : 0U;
        break;
      case 3:
        if (r.chance(f.p_heartbeat_gap)) {
          f.heartbeat_on = !f.heartbeat_on;
          drawn.heartbeat_gaps += f.heartbeat_on ? 0U : 1U;
        }
        n = f.heartbeat_on ? 1U : 0U;
        break;
      default:
        break;
    }
    if (n > 0 && r.chance(0.05)) {
      n = static_cast<std::uint32_t>(2 + r.below(1000));  // several since the last cycle
    }
    drawn.heartbeats += n > 0 ? 1U : 0U;
    return n;
  }

  // -------------------------------------------------------------------------------------------
  /// Random names for a JointsCommand addressed to motors [first, first + count): right ones,
  /// other motors' names, one letter off, and names that are no motor at all.
  static std::vector<std::string> names(Rng & r, std::size_t first, std::size_t count)
  {
    static const std::array<const char *, 8> kWrong{
      {"", "LF_HFE ", "lf_hfe", "joint", "LF_HFE_JOINT", "RH_KFE\n", "base_link", "NaN"}};
    std::vector<std::string> out;
    const std::size_t n = static_cast<std::size_t>(r.below(count + 4));
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t k = r.below(20);
      if (k < 14) {
        out.emplace_back(kMotorNames[first + static_cast<std::size_t>(r.below(count))]);
      } else if (k < 16 && count < M) {
        out.emplace_back(kMotorNames[static_cast<std::size_t>(r.below(M))]);  // maybe another's
      } else if (k < 18) {
        std::string s = kMotorNames[first + static_cast<std::size_t>(r.below(count))];
        s.back() = static_cast<char>(s.back() ^ 0x20);  // one letter off
        out.push_back(s);
      } else {
        out.emplace_back(r.pick(kWrong));
      }
    }
    return out;
  }

  /// An array of values for `n` names: as long, shorter, empty or longer.
  static std::vector<double> values(Rng & r, std::size_t n, double scale)
  {
    const std::uint64_t k = r.below(20);
    std::size_t size = n;
    if (k < 4) {
      size = static_cast<std::size_t>(r.below(n + 1));
    } else if (k < 6) {
      size = 0;
    } else if (k == 6) {
      size = n + 1 + static_cast<std::size_t>(r.below(3));
    }
    std::vector<double> a;
    for (std::size_t i = 0; i < size; ++i) {
      a.push_back(wild(r, scale));
    }
    return a;
  }

  /// Index of `name` among motors [first, first + count), or `count`.
  static std::size_t find(const std::string & name, std::size_t first, std::size_t count)
  {
    for (std::size_t j = 0; j < count; ++j) {
      const char * n = kMotorNames[first + j];
      if (name.size() == std::strlen(n) && std::memcmp(name.data(), n, name.size()) == 0) {
        return j;
      }
    }
    return count;
  }

  /// The named-merge semantics, re-implemented: `before` plus message (`names`, `values`) for
  /// motors [first, first + N): a name that is one of them takes each field whose array is long
  /// enough and whose value is finite (and sets its bit), other names are counted, the sequence
  /// goes up. True when the core's merge (`after`, `unknown`) did exactly that.
  template <class U, class V, std::size_t N, std::size_t K>
  bool merged_by_name(
    const U & before, const U & after, std::size_t unknown, const std::vector<std::string> & names,
    std::size_t first, const std::array<const std::vector<double> *, K> & values,
    const std::array<std::array<double, N> V::*, K> & into, const std::array<unsigned, K> & bits,
    std::string & why)
  {
    U expected = before;
    std::size_t expected_unknown = 0;
    for (std::size_t i = 0; i < names.size(); ++i) {
      const std::size_t j = find(names[i], first, N);
      if (j == N) {
        ++expected_unknown;
        continue;
      }
      for (std::size_t k = 0; k < K; ++k) {
        const std::vector<double> & a = *values[k];
        if (i < a.size() && std::isfinite(a[i])) {
          (expected.values.*into[k])[j] = a[i];
          expected.fields[j] = static_cast<std::uint8_t>(expected.fields[j] | bits[k]);
        }
      }
    }
    ++expected.sequence;
    drawn.unknown_names += unknown;
    bool ok = unknown == expected_unknown && after.sequence == expected.sequence;
    for (std::size_t j = 0; j < N; ++j) {
      ok = ok && after.fields[j] == expected.fields[j];
      for (std::size_t k = 0; k < K; ++k) {
        ok = ok && same((after.values.*into[k])[j], (expected.values.*into[k])[j]);
      }
    }
    if (!ok) {
      why = "unknown=" + std::to_string(unknown) + " (expected " +
            std::to_string(expected_unknown) +
            "), or a sequence/field/value differs from the named-merge semantics";
    }
    return ok;
  }

  /// A random ~/joints_reference message merged into `pending` with core::merge_reference;
  /// false (and `why` set) when the merge differs from the named-merge semantics.
  template <class R>
  bool merge_reference_message(Rng & r, R & pending, std::string & why)
  {
    if constexpr (T::kJoints) {
      const std::vector<std::string> n = names(r, W, J);
      const std::vector<double> position = values(r, n.size(), 3.0);
      const std::vector<double> velocity = values(r, n.size(), 30.0);
      const std::vector<double> effort = values(r, n.size(), 30.0);
      const std::vector<double> kp = values(r, n.size(), 1.5);
      const std::vector<double> kd = values(r, n.size(), 1.5);
      const R before = pending;
      const std::size_t unknown = merge_reference(pending, n, position, velocity, effort, kp, kd);
      ++drawn.references_merged;
      using V = decltype(pending.values);
      return merged_by_name(
        before, pending, unknown, n, W,
        std::array<const std::vector<double> *, 5>{{&position, &velocity, &effort, &kp, &kd}},
        std::array<std::array<double, J> V::*, 5>{
          {&V::position, &V::velocity, &V::effort, &V::kp_scale, &V::kd_scale}},
        std::array<unsigned, 5>{{kRefPosition, kRefVelocity, kRefEffort, kRefKpScale, kRefKdScale}},
        why);
    } else {
      (void)r;
      (void)pending;
      (void)why;
      return true;
    }
  }

  /// A random ~/direct_wheels_cmd message merged with core::merge_wheel_command (velocity,
  /// kp_scale, kd_scale by wheel name); false (and `why`) when it differs from the semantics.
  template <class C>
  bool merge_wheel_message(Rng & r, C & pending, std::string & why)
  {
    if constexpr (T::kWheelCommands) {
      const std::vector<std::string> n = names(r, 0, W);
      const std::vector<double> velocity = values(r, n.size(), 40.0);
      const std::vector<double> kp = values(r, n.size(), 1.5);
      const std::vector<double> kd = values(r, n.size(), 1.5);
      const C before = pending;
      const std::size_t unknown = merge_wheel_command(pending, n, velocity, kp, kd);
      ++drawn.wheel_commands_merged;
      using V = decltype(pending.values);
      return merged_by_name(
        before, pending, unknown, n, 0,
        std::array<const std::vector<double> *, 3>{{&velocity, &kp, &kd}},
        std::array<std::array<double, W> V::*, 3>{{&V::velocity, &V::kp_scale, &V::kd_scale}},
        std::array<unsigned, 3>{{kWheelVelocity, kWheelKpScale, kWheelKdScale}}, why);
    } else {
      (void)r;
      (void)pending;
      (void)why;
      return true;
    }
  }
};

}  // namespace MULINEX_NAMESPACE::core::props

#endif  // MULINEX_PROPERTIES__EVENTS_HPP_
