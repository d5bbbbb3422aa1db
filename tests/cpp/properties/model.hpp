// The independent model the property harness checks a generated core against: the whole
// diagram (modes INACTIVE / ACTIVE / TRANSITION x wheel modes IK / direct x safety states
// NORMAL / WARNING / CRITICAL / DAMPING / STOPPED) and the commands each state writes, written
// from the specification (issue 13: omni_controller's behaviour, with the differences the
// generated README lists), never by calling the core's own functions. It reads only the robot's
// data (limits, the posture table, the IK matrix of the Config it was given) and the inputs.
//
// One step() per update(), in the order the specification gives: new parameters (deferred while
// a trajectory runs), the safety supervisor's sample, the service requests (emergency wins), the
// twist and its deadline misses, the direct wheel command, the joint reference, then the writer
// of the cycle (the safety override, else the mode's).
#ifndef MULINEX_PROPERTIES__MODEL_HPP_
#define MULINEX_PROPERTIES__MODEL_HPP_

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "common.hpp"

namespace MULINEX_NAMESPACE::core::props
{
inline double limit(double x, double lo, double hi)
{
  return x < lo ? lo : (x > hi ? hi : x);
}

/// A smooth joint trajectory through knots (zero velocity at each), stretched so that no joint
/// exceeds its URDF velocity limit: peak blend rate x travel / duration <= limit.
template <std::size_t J, std::size_t S>
struct ModelTrajectory
{
  using Positions = std::array<double, J>;
  double start = 0.0;
  double total = 0.0;
  bool cosine = true;
  std::size_t segments = 0;
  std::array<Positions, S + 1> knots{};
  std::array<double, S> requested{};
  std::array<double, S> duration{};

  static double peak(bool cos) { return cos ? 0.5 * std::acos(-1.0) : 15.0 / 8.0; }

  void begin(double now, bool cos, std::size_t n)
  {
    start = now;
    cosine = cos;
    segments = n;
    total = 0.0;
    for (std::size_t k = 0; k < segments; ++k) {
      double needed = 0.0;
      for (std::size_t j = 0; j < J; ++j) {
        const double vmax = kVelocityLimit[j];
        if (std::isfinite(vmax) && vmax > 0.0) {
          needed = std::max(needed, peak(cosine) * std::abs(knots[k + 1][j] - knots[k][j]) / vmax);
        }
      }
      duration[k] = std::max(requested[k], needed);
      total += duration[k];
    }
  }

  bool stretched() const
  {
    for (std::size_t k = 0; k < segments; ++k) {
      if (duration[k] > requested[k]) {
        return true;
      }
    }
    return false;
  }

  /// Positions and rates at `now`; true at (and after) the end: exactly the last knot, rate 0.
  bool sample(double now, Positions & q, Positions & rate) const
  {
    const double elapsed = std::max(0.0, now - start);
    if (elapsed >= total) {
      q = knots[segments];
      rate.fill(0.0);
      return true;
    }
    std::size_t k = 0;
    double from = 0.0;
    while (k + 1 < segments && elapsed >= from + duration[k]) {
      from += duration[k];
      ++k;
    }
    const double s = limit((elapsed - from) / duration[k], 0.0, 1.0);
    const double pi = std::acos(-1.0);
    const double b = cosine ? (1.0 - std::cos(pi * s)) / 2.0
                            : 10.0 * s * s * s - 15.0 * s * s * s * s + 6.0 * s * s * s * s * s;
    const double db =
      cosine ? pi / 2.0 * std::sin(pi * s) : 30.0 * s * s - 60.0 * s * s * s + 30.0 * s * s * s * s;
    for (std::size_t j = 0; j < J; ++j) {
      const double delta = knots[k + 1][j] - knots[k][j];
      q[j] = limit(knots[k][j] + b * delta, kLowerLimit[j], kUpperLimit[j]);
      rate[j] = limit(db * delta / duration[k], -kVelocityLimit[j], kVelocityLimit[j]);
    }
    return false;
  }
};

template <class T>
class Model
{
public:
  using ConfigT = typename T::Config;
  using StateT = typename T::State;
  using InputsT = typename T::Inputs;
  using CommandsT = typename T::Commands;
  static constexpr std::size_t S = kMaxSegments;
  using Joints = std::array<double, J>;
  using Trajectory = ModelTrajectory<J, S>;

  /// Who wrote this cycle's commands.
  enum class Writer : std::uint8_t
  {
    kReleased,       // INACTIVE (or STOPPED): every motor released
    kActive,         // ACTIVE: wheels by the wheel mode, joints by the references
    kTransition,     // TRANSITION on its way
    kTransitionEnd,  // the last TRANSITION cycle: exactly the target, the end gains, -> ACTIVE
    kStrategy,       // the safety strategy (damping / default_config), INACTIVE
  };

  /// What happened in one cycle: the causes the transition rules check.
  struct Cause
  {
    bool config_applied = false;
    bool config_deferred = false;
    bool safety_switched_off = false;
    bool emergency = false;
    bool emergency_abort = false;  // the strategy (CRITICAL or DAMPING) was aborted: STOPPED
    bool activate = false;
    bool wheel_switch = false;
    std::size_t posture = P;  // the posture started this cycle (P: none)
    bool deadline = false;    // consecutive misses reached the threshold in ACTIVE, IK mode
    bool stream_stop = false;  // on_stream_loss stop: a stream loss braked the twist to zero
    bool ramp_ended = false;  // motion limits: the ramp down after a lost stream reached rest
    bool transition_done = false;
    bool critical = false;  // the supervisor tripped this cycle
    bool critical_temperature = false;
    bool critical_voltage = false;
    bool critical_heartbeat = false;
    bool strategy_started = false;
    bool strategy_done = false;
    bool recovered = false;  // STOPPED -> NORMAL
    bool filter_stepped = false;
    bool stale_twist = false;
    bool stale_wheel_command = false;
    bool stale_reference = false;
    bool posture_evaluated = false;  // J(q) re-evaluated (a joint moved beyond the threshold)
    bool posture_fallback = false;   // at the commanded posture: a joint position was not finite
    bool ill_conditioned = false;    // the J in use is refused: the wheels stop
  };

  // ---- the model's state (read by the harness' checks)
  Mode mode = Mode::kInactive;
  WheelMode wheel_mode = WheelMode::kIk;
  SafetyState safety = SafetyState::kNormal;  // after the cycle
  SafetyState shown = SafetyState::kNormal;   // what the core reports: CRITICAL for its cycle
  Writer writer = Writer::kReleased;
  CommandsT expect{};  // the commands the writer of this cycle should produce
  ConfigT config{};
  bool has_pending = false;
  ConfigT pending{};

  std::array<double, M> position{};  // the last valid measurements
  std::array<double, M> velocity{};
  std::array<double, M> temperature{};
  std::array<double, D> voltage{};

  std::array<double, 3> twist{};    // held, clamped
  std::array<double, 3> applied{};  // after the low-pass filter (what the IK used)
  std::array<double, 3> filtered{};
  bool filter_started = false;
  // wheels.motion_limits (issue 27): the limited twist, its last rates, the limiter's clock and
  // the ramp down after a lost stream
  std::array<double, 3> limited{};
  std::array<double, 3> limited_rate{};
  bool limiter_started = false;
  double limiter_time = 0.0;
  bool ramping_down = false;
  double filter_time = 0.0;
  double last_twist_time = -kInf;

  std::array<double, W> wheel_velocity{};
  std::array<double, W> wheel_kp{};
  std::array<double, W> wheel_kd{};
  std::uint64_t applied_wheel_command = 0;
  bool wheel_command_received = false;
  double last_wheel_command_time = 0.0;

  Joints ref_position{}, ref_velocity{}, ref_effort{}, ref_kp{}, ref_kd{};
  std::uint64_t applied_reference = 0;
  bool reference_received = false;
  double last_reference_time = 0.0;

  std::size_t posture = 0;
  Trajectory transition{};
  std::array<double, W> wheel_lock{};
  Joints last_sample{};  // the trajectory's position and rate this cycle
  Joints last_rate{};

  std::int64_t samples = 0;
  std::array<double, M> ema_temperature{};
  std::array<double, D> ema_voltage{};
  bool heartbeat_received = false;
  double last_heartbeat = 0.0;
  double max_temperature = 0.0;
  double min_voltage = kInf;
  CriticalStrategy strategy = CriticalStrategy::kStop;
  Joints strategy_from{};
  double strategy_start = 0.0;
  double strategy_duration = 1.0;
  Trajectory to_default{};
  double strategy_kp = 1.0;

  // counters, as the core keeps them
  std::uint64_t rejected_twists = 0;
  std::uint64_t total_misses = 0;
  std::uint64_t consecutive_misses = 0;  // saturates at 2^32 - 1, as the core's 32-bit counter
  std::uint64_t stale_cycles = 0;
  std::uint64_t stream_losses = 0;  // on_stream_loss stop: losses braked (once per gap)
  std::uint64_t wheel_command_timeouts = 0;
  std::uint64_t reference_timeouts = 0;
  std::uint64_t transitions = 0;
  std::uint64_t safety_trips = 0;
  std::uint64_t invalid_values = 0;
  std::uint64_t posture_evaluations = 0;
  std::uint64_t posture_fallbacks = 0;
  std::uint64_t ill_conditioned_cycles = 0;

  // wheels.kinematics: posture. J(q) itself comes from the generated function (checked against
  // CasADi by the generated GoogleTests); the model owns when it is evaluated and at which q.
  PostureKinematics posture_kin{};
  Joints evaluated_q{};
  double evaluated_radius = 0.0;
  Joints commanded_legs{};
  bool legs_invalid = false;

  // ---------------------------------------------------------------------------------------------
  /// on_activate (Core::reset): INACTIVE, everything forgotten but the parameters.
  void reset(const ConfigT & c, const StateT & s)
  {
    *this = Model{};
    config = c;
    sanitize(s, false);
    if constexpr (T::kWheelModes) {
      wheel_mode = c.params.wheel_mode_direct ? WheelMode::kDirect : WheelMode::kIk;
    } else if constexpr (W > 0) {
      wheel_mode = WheelMode::kDirect;  // wheels without an IK are always driven directly
    }
    wheel_kd.fill(1.0);
    hold_measured();
    if constexpr (T::kPostureKinematics) {
      posture_kin = PostureKinematics{};
      posture_kin.kin = config.kinematics;
      posture_kin.conditioned = true;
      commanded_legs = ref_position;
      evaluated_q = ref_position;
      evaluated_radius = config.params.wheel_rad;
      legs_invalid = false;
      (void)evaluate_posture_kinematics(ref_position, config.params.wheel_rad, posture_kin);
    }
    write_released();
  }

  Cause step(double now, const StateT & s, const InputsT & in)
  {
    Cause cause{};
    sanitize(s, true);
    apply_config(in, cause);
    track_posture(cause);
    bool tripped = false;
    if constexpr (T::kSafety) {
      if (config.params.safety.enabled) {
        tripped = supervise(now, in, cause);
      }
    }
    apply_requests(now, in.requests, cause);
    apply_twist(now, in, cause);
    apply_wheel_command(now, in);
    apply_reference(now, in);
    if (!write_safety(now, cause)) {
      write_mode(now, cause);
    }
    if (ramping_down && mode == Mode::kActive && limited == std::array<double, 3>{}) {
      mode = Mode::kInactive;  // the ramp after a lost stream reached rest: released at once
      cause.ramp_ended = true;
      write_released();
    }
    if constexpr (T::kPostureKinematics) {  // what the joints were commanded to (not released)
      if (writer != Writer::kReleased) {
        for (std::size_t j = 0; j < J; ++j) {
          commanded_legs[j] = expect.position[W + j];
        }
      }
    }
    shown = tripped ? SafetyState::kCritical : safety;
    return cause;
  }

  /// J at the measured joints (the last commanded ones when a joint position of this cycle
  /// was not finite), re-evaluated only when a joint moved by more than kPostureThreshold or
  /// the radius changed; every cycle on a refused J counts.
  void track_posture(Cause & cause)
  {
    if constexpr (T::kPostureKinematics) {
      Joints q{};
      for (std::size_t j = 0; j < J; ++j) {
        q[j] = legs_invalid ? commanded_legs[j] : position[W + j];
      }
      posture_fallbacks += legs_invalid ? 1U : 0U;
      cause.posture_fallback = legs_invalid;
      legs_invalid = false;
      bool moved = false;
      for (std::size_t j = 0; j < J; ++j) {
        moved = moved || !(std::abs(q[j] - evaluated_q[j]) <= kPostureThreshold);
      }
      if (moved || config.params.wheel_rad != evaluated_radius) {
        evaluated_q = q;
        evaluated_radius = config.params.wheel_rad;
        ++posture_evaluations;
        cause.posture_evaluated = true;
        (void)evaluate_posture_kinematics(q, config.params.wheel_rad, posture_kin);
      }
      ill_conditioned_cycles += posture_kin.conditioned ? 0U : 1U;
      cause.ill_conditioned = !posture_kin.conditioned;
    } else {
      (void)cause;
    }
  }

  bool safety_enabled() const
  {
    if constexpr (T::kSafety) {
      return config.params.safety.enabled;
    } else {
      return false;
    }
  }

  /// The IK the wheels use: J(q) at the last evaluated posture, or the parameters' geometry.
  const auto & kinematics() const
  {
    if constexpr (T::kPostureKinematics) {
      return posture_kin.kin;
    } else {
      return config.kinematics;
    }
  }

  bool lpf_enabled() const
  {
    if constexpr (T::kIk) {
      return config.params.lpf_enabled;
    } else {
      return false;
    }
  }

  std::array<double, 3> twist_limits() const
  {
    if constexpr (T::kIk) {
      const auto & p = config.params;
      return {{p.twist_limit_x, p.twist_limit_y, p.twist_limit_z}};
    } else {
      return {};
    }
  }

  /// The posture's end gains of the running (or last) transition.
  std::array<double, 2> end_gains() const
  {
    if constexpr (T::kPostures) {
      const auto & q = config.params.postures[posture];
      return {{q.end_kp_scale, q.end_kd_scale}};
    } else {
      return {{1.0, 1.0}};
    }
  }

  bool lock_wheels() const
  {
    if constexpr (T::kPostures) {
      return kPostures[posture].lock_wheels;
    } else {
      return false;
    }
  }

private:
  static std::array<double, 3> clamp3(
    const std::array<double, 3> & x, const std::array<double, 3> & l)
  {
    return {{limit(x[0], -l[0], l[0]), limit(x[1], -l[1], l[1]), limit(x[2], -l[2], l[2])}};
  }

  template <std::size_t N>
  void keep(const std::array<double, N> & in, std::array<double, N> & last, bool count)
  {
    for (std::size_t i = 0; i < N; ++i) {
      if (std::isfinite(in[i])) {
        last[i] = in[i];
      } else if (count) {
        ++invalid_values;
      }
    }
  }

  /// Non-finite measurements keep the last valid value and are counted (the harness draws
  /// non-finite values only in position, velocity, effort, temperature and voltage).
  void sanitize(const StateT & s, bool count)
  {
    if constexpr (T::kPostureKinematics) {
      for (std::size_t j = 0; j < J; ++j) {
        legs_invalid = legs_invalid || !std::isfinite(s.position[W + j]);
      }
    }
    keep(s.position, position, count);
    keep(s.velocity, velocity, count);
    std::array<double, M> effort{};
    keep(s.effort, effort, count);
    if constexpr (T::kTemperature) {
      keep(s.temperature, temperature, count);
    }
    if constexpr (T::kVoltage) {
      keep(s.distributor_voltage, voltage, count);
    }
  }

  double measured_joint(std::size_t j) const
  {
    return limit(position[W + j], kLowerLimit[j], kUpperLimit[j]);
  }

  void hold_measured()
  {
    for (std::size_t j = 0; j < J; ++j) {
      ref_position[j] = measured_joint(j);
      ref_velocity[j] = 0.0;
      ref_effort[j] = 0.0;
      ref_kp[j] = 1.0;
      ref_kd[j] = 1.0;
    }
  }

  void reset_safety()
  {
    safety = SafetyState::kNormal;
    samples = 0;
    heartbeat_received = false;
    last_heartbeat = 0.0;
    max_temperature = 0.0;
    min_voltage = kInf;
    ema_temperature.fill(0.0);
    ema_voltage.fill(0.0);
  }

  // ---- 1. parameters: at once, except while a trajectory (posture or strategy) runs
  void apply_config(const InputsT & in, Cause & cause)
  {
    if (in.config != nullptr) {
      pending = *in.config;
      has_pending = true;
    }
    if (!has_pending) {
      return;
    }
    if (mode == Mode::kTransition || safety == SafetyState::kDamping) {
      cause.config_deferred = true;
      return;
    }
    config = pending;
    has_pending = false;
    cause.config_applied = true;
    if constexpr (T::kIk) {  // the held twist and the filter obey the new limits at once
      twist = clamp3(twist, twist_limits());
      filtered = clamp3(filtered, twist_limits());
      const auto clamped = clamp3(limited, twist_limits());  // motion limits: the output too,
      for (std::size_t k = 0; k < 3; ++k) {                   // a clamped axis from rest
        limited_rate[k] = clamped[k] != limited[k] ? 0.0 : limited_rate[k];
      }
      limited = clamped;
      if (!config.params.lpf_enabled) {
        filter_started = false;
      }
    }
    if constexpr (T::kSafety) {
      if (!config.params.safety.enabled) {
        reset_safety();
        shown = SafetyState::kNormal;
        cause.safety_switched_off = true;
      }
    }
  }

  // ---- 2. the safety supervisor: EMA of the temperatures and voltages, heartbeat age
  bool supervise(double now, const InputsT & in, Cause & cause)
  {
    if constexpr (T::kSafety) {
      const auto & p = config.params.safety;
      if constexpr (T::kHeartbeat) {
        if (in.heartbeats > 0U) {
          heartbeat_received = true;
          last_heartbeat = now;
        }
      }
      const double alpha = 2.0 / (static_cast<double>(p.ema_window_samples) + 1.0);
      for (std::size_t i = 0; i < M; ++i) {
        ema_temperature[i] = samples == 0
                               ? temperature[i]
                               : alpha * temperature[i] + (1.0 - alpha) * ema_temperature[i];
      }
      for (std::size_t i = 0; i < D; ++i) {
        ema_voltage[i] =
          samples == 0 ? voltage[i] : alpha * voltage[i] + (1.0 - alpha) * ema_voltage[i];
      }
      samples += samples < std::numeric_limits<std::int64_t>::max() ? 1 : 0;
      max_temperature = 0.0;  // non-positive readings (no sensor) are ignored
      for (double t : ema_temperature) {
        max_temperature = t > max_temperature ? t : max_temperature;
      }
      min_voltage = kInf;
      for (double v : ema_voltage) {
        min_voltage = v < min_voltage ? v : min_voltage;
      }
      if (samples <= p.ema_window_samples) {
        return false;  // warm-up
      }
      const double age = now - last_heartbeat;
      const bool lost =
        p.heartbeat_timeout > 0.0 && heartbeat_received && age > p.heartbeat_timeout;
      const bool hot = max_temperature > p.temp_critical_threshold;
      const bool low = min_voltage < p.battery_min_voltage;
      const bool cool = max_temperature < p.temp_warning_threshold - p.temp_recovery_hysteresis;
      if (
        (safety == SafetyState::kNormal || safety == SafetyState::kWarning) &&
        (hot || low || lost)) {
        safety = SafetyState::kCritical;
        ++safety_trips;
        cause.critical = true;
        cause.critical_temperature = hot;
        cause.critical_voltage = low;
        cause.critical_heartbeat = lost;
        return true;
      }
      if (safety == SafetyState::kNormal && max_temperature > p.temp_warning_threshold) {
        safety = SafetyState::kWarning;
      } else if (safety == SafetyState::kWarning && cool) {
        safety = SafetyState::kNormal;
      } else if (
        safety == SafetyState::kStopped && cool &&
        min_voltage > p.battery_min_voltage + p.volt_recovery_hysteresis && !lost) {
        safety = SafetyState::kNormal;
        cause.recovered = true;
      }
      return false;
    } else {
      (void)now;
      (void)in;
      (void)cause;
      return false;
    }
  }

  // ---- 3. service requests: emergency wins over everything else in the same cycle
  void apply_requests(double now, std::uint32_t requests, Cause & cause)
  {
    if ((requests & kRequestEmergency) != 0U) {
      cause.emergency = true;
      if (safety == SafetyState::kCritical || safety == SafetyState::kDamping) {
        safety = SafetyState::kStopped;  // the operator's stop ends the strategy: released now
        cause.emergency_abort = true;
      }
      mode = Mode::kInactive;
      return;
    }
    if constexpr (T::kWheelModes) {
      if ((requests & (kRequestWheelModeIk | kRequestWheelModeDirect)) != 0U) {
        cause.wheel_switch = true;
        wheel_mode =
          (requests & kRequestWheelModeDirect) != 0U ? WheelMode::kDirect : WheelMode::kIk;
        consecutive_misses = 0;
        twist = {};
        filter_started = false;
        reset_limiter();
        wheel_velocity.fill(0.0);
      }
    }
    if (
      (requests & kRequestActivate) != 0U && mode == Mode::kInactive &&
      safety == SafetyState::kNormal) {
      cause.activate = true;
      enter_active();
      hold_measured();
    }
    const bool held = safety == SafetyState::kCritical || safety == SafetyState::kDamping ||
                      safety == SafetyState::kStopped;
    for (std::size_t i = 0; i < P; ++i) {
      if ((requests & posture_request(i)) != 0U && mode != Mode::kTransition && !held) {
        cause.posture = i;
        start_transition(now, i);
      }
    }
  }

  void enter_active()
  {
    mode = Mode::kActive;
    twist = {};
    last_twist_time = -kInf;
    consecutive_misses = 0;
    filter_started = false;
    reset_limiter();
    wheel_velocity.fill(0.0);
  }

  /// The motion limits start again at rest, their clock unknown.
  void reset_limiter()
  {
    limited = {};
    limited_rate = {};
    limiter_started = false;
    ramping_down = false;
  }

  /// (acceleration, deceleration, jerk) of axis k; 0 = not limited.
  std::array<double, 3> axis_bounds(std::size_t k) const
  {
    if constexpr (T::kMotionLimits) {
      const auto & p = config.params;
      const std::array<std::array<double, 3>, 3> b{{
        {{p.accel_limit_x, p.decel_limit_x, p.jerk_limit_x}},
        {{p.accel_limit_y, p.decel_limit_y, p.jerk_limit_y}},
        {{p.accel_limit_z, p.decel_limit_z, p.jerk_limit_z}}}};
      return b[k];
    } else {
      (void)k;
      return {};
    }
  }

  /// The specification (core/motion_limits.hpp's header, issue 27): the step of one axis over
  /// h. The rate bound is the deceleration (else the acceleration) when the step starts from
  /// v and moves towards 0, the acceleration otherwise; with a jerk bound the rate moves by at
  /// most jerk h, towards the largest rate from which a ramp down at the jerk bound stops on
  /// the target (a h + a^2 / (2 jerk) <= |e|), and a reversal reaches 0 with a rate the
  /// acceleration bound allows on the other side.
  void limit_one(std::size_t k, double target, double h)
  {
    const auto b = axis_bounds(k);
    const double inf = kInf;
    double & v = limited[k];
    double & a = limited_rate[k];
    if (!(h > 0.0)) {
      return;
    }
    const double braking = (b[1] > 0.0 ? b[1] : b[0]) > 0.0 ? (b[1] > 0.0 ? b[1] : b[0]) : inf;
    const double away = b[0] > 0.0 ? b[0] : inf;
    const double up = v < 0.0 ? braking : away;
    const double down = v > 0.0 ? braking : away;
    const double e = target - v;
    double want = e / h;
    if (b[2] > 0.0) {
      const double jerk = b[2];
      // largest a >= 0 with a h + (a^2 - end^2) / (2 jerk) <= distance
      const auto reach = [jerk, h](double distance, double end) {
        const double c = 2.0 * jerk * distance + end * end;
        const double jh = jerk * h;
        return c / (jh + std::sqrt(jh * jh + c));
      };
      double best = reach(std::abs(e), 0.0);
      if (target * v < 0.0 && away < inf) {
        best = std::min(best, std::max(away, reach(std::abs(v), away)));
      }
      want = std::copysign(std::min(best, std::abs(e) / h), e);
      want = limit(want, a - jerk * h, a + jerk * h);
    }
    const double rate = limit(want, -down, up);
    v = rate == e / h ? target : v + rate * h;
    a = rate;
  }

  /// The limited twist at `now`; `stop` (a timeout or a lost stream): an axis without a
  /// deceleration bound stops at once.
  void limit_twist(double now, bool stop)
  {
    if (!std::isfinite(now)) {
      return;
    }
    const double h = limiter_started ? std::min(now - limiter_time, kMaxLimitPeriod) : 0.0;
    limiter_started = true;
    limiter_time = now;
    for (std::size_t k = 0; k < 3; ++k) {
      const auto b = axis_bounds(k);
      const bool bounded = b[0] > 0.0 || b[1] > 0.0 || b[2] > 0.0;
      if (!bounded || (stop && !(b[1] > 0.0))) {
        limited[k] = twist[k];
        limited_rate[k] = 0.0;
      } else {
        limit_one(k, twist[k], h);
      }
    }
    const auto lim = twist_limits();  // a ramp planned for higher twist limits ends at them
    for (std::size_t k = 0; k < 3; ++k) {
      const double clamped = limit(limited[k], -lim[k], lim[k]);
      limited_rate[k] = clamped != limited[k] ? 0.0 : limited_rate[k];
      limited[k] = clamped;
    }
  }

  void start_transition(double now, std::size_t index)
  {
    if constexpr (T::kPostures) {
      const auto & shape = kPostures[index];
      const auto & q = config.params.postures[index];
      for (std::size_t j = 0; j < J; ++j) {  // ACTIVE: the last command; INACTIVE: measured
        transition.knots[0][j] = mode == Mode::kActive
                                   ? limit(ref_position[j], kLowerLimit[j], kUpperLimit[j])
                                   : measured_joint(j);
      }
      for (std::size_t k = 0; k < shape.segments; ++k) {
        transition.requested[k] = q.duration[k];
        for (std::size_t j = 0; j < J; ++j) {
          transition.knots[k + 1][j] = shape.moves[k][j] ? q.target[k][j] : transition.knots[k][j];
        }
      }
      transition.begin(now, is_cosine(shape.profile), shape.segments);
      posture = index;
      mode = Mode::kTransition;
      for (std::size_t i = 0; i < W; ++i) {
        wheel_lock[i] = position[i];
      }
    } else {
      (void)now;
      (void)index;
    }
  }

  // ---- 4. twist and deadline misses
  void apply_twist(double now, const InputsT & in, Cause & cause)
  {
    if constexpr (T::kIk) {
      if (in.has_twist && !ramping_down) {  // during the ramp after a lost stream: ignored
        const std::array<double, 3> t{{in.twist.vx, in.twist.vy, in.twist.wz}};
        if (std::isfinite(t[0]) && std::isfinite(t[1]) && std::isfinite(t[2])) {
          twist = clamp3(t, twist_limits());
          last_twist_time = now;
          consecutive_misses = 0;
        } else {
          ++rejected_twists;
        }
      }
      if (in.deadline_misses > 0U) {
        total_misses += in.deadline_misses;
        const std::uint64_t before = consecutive_misses;
        consecutive_misses = std::min<std::uint64_t>(
          consecutive_misses + in.deadline_misses, std::numeric_limits<std::uint32_t>::max());
        const std::uint64_t budget = config.params.deadline_misses_to_inactive;
        if (consecutive_misses >= budget) {
          if (config.params.on_stream_loss == StreamLoss::kInactive) {
            // Only a driving robot stops: not in a transition, not in the direct wheel mode.
            if (mode == Mode::kActive && wheel_mode == WheelMode::kIk) {
              cause.deadline = true;
              bool ramps = ramping_down;
              for (std::size_t k = 0; k < 3 && T::kMotionLimits; ++k) {
                ramps = ramps || (axis_bounds(k)[1] > 0.0 && limited[k] != 0.0);
              }
              if (ramps) {  // ramp down with the deceleration, ACTIVE until at rest
                ramping_down = true;
                twist = {};
              } else {
                mode = Mode::kInactive;
              }
            }
          } else {
            // stop (ros2_controllers): the twist and the filter drop to rest, in any mode;
            // the next valid twist drives again. One loss per gap.
            if (before < budget) {
              ++stream_losses;
              cause.stream_stop = mode == Mode::kActive && wheel_mode == WheelMode::kIk;
            }
            twist = {};
            last_twist_time = -kInf;
            filter_started = false;
          }
        }
      }
    } else {
      (void)now;
      (void)in;
      (void)cause;
    }
  }

  // ---- 5. direct wheel commands: stamped in every mode, applied in ACTIVE only
  void apply_wheel_command(double now, const InputsT & in)
  {
    if constexpr (T::kWheelCommands) {
      if (in.wheel_command == nullptr || in.wheel_command->sequence == applied_wheel_command) {
        return;
      }
      const auto & u = *in.wheel_command;
      applied_wheel_command = u.sequence;
      wheel_command_received = true;
      last_wheel_command_time = now;
      if (mode != Mode::kActive) {
        return;
      }
      for (std::size_t i = 0; i < W; ++i) {
        if ((u.fields[i] & kWheelVelocity) != 0U) {
          wheel_velocity[i] = u.values.velocity[i];
        }
        if ((u.fields[i] & kWheelKpScale) != 0U) {
          wheel_kp[i] = u.values.kp_scale[i];
        }
        if ((u.fields[i] & kWheelKdScale) != 0U) {
          wheel_kd[i] = u.values.kd_scale[i];
        }
      }
    } else {
      (void)now;
      (void)in;
    }
  }

  // ---- 6. joint references: ignored (not even stamped) in TRANSITION, applied in ACTIVE
  void apply_reference(double now, const InputsT & in)
  {
    if constexpr (T::kJoints) {
      if (in.reference == nullptr || in.reference->sequence == applied_reference) {
        return;
      }
      const auto & u = *in.reference;
      applied_reference = u.sequence;
      if (mode == Mode::kTransition) {
        return;
      }
      reference_received = true;
      last_reference_time = now;
      if (mode != Mode::kActive) {
        return;  // INACTIVE: activation snaps to the measured positions
      }
      for (std::size_t j = 0; j < J; ++j) {
        const unsigned f = u.fields[j];
        ref_position[j] = (f & kRefPosition) != 0U ? u.values.position[j] : ref_position[j];
        ref_velocity[j] = (f & kRefVelocity) != 0U ? u.values.velocity[j] : ref_velocity[j];
        ref_effort[j] = (f & kRefEffort) != 0U ? u.values.effort[j] : ref_effort[j];
        ref_kp[j] = (f & kRefKpScale) != 0U ? u.values.kp_scale[j] : ref_kp[j];
        ref_kd[j] = (f & kRefKdScale) != 0U ? u.values.kd_scale[j] : ref_kd[j];
      }
    } else {
      (void)now;
      (void)in;
    }
  }

  // ---- 7. the writers
  void write_released()
  {
    writer = Writer::kReleased;
    for (std::size_t i = 0; i < M; ++i) {
      expect.position[i] = 0.0;
      expect.velocity[i] = 0.0;
      expect.effort[i] = 0.0;
      expect.kp_scale[i] = 0.0;
      expect.kd_scale[i] = 1.0;
    }
  }

  void write_wheels_held(bool locked)
  {
    for (std::size_t i = 0; i < W; ++i) {
      expect.position[i] = locked ? wheel_lock[i] : position[i];
      expect.velocity[i] = 0.0;
      expect.effort[i] = 0.0;
      expect.kp_scale[i] = locked ? 1.0 : 0.0;
      expect.kd_scale[i] = 1.0;
    }
  }

  /// CRITICAL forces INACTIVE and starts the strategy (released at once for `stop`, or on a
  /// robot without joints); DAMPING runs it; STOPPED releases. False: the mode writes.
  bool write_safety(double now, Cause & cause)
  {
    if constexpr (T::kSafety) {
      if (
        !config.params.safety.enabled || safety == SafetyState::kNormal ||
        safety == SafetyState::kWarning) {
        return false;
      }
      mode = Mode::kInactive;
      const auto & p = config.params.safety;
      if (safety == SafetyState::kCritical) {
        if (J > 0 && p.critical_strategy != CriticalStrategy::kStop) {
          start_strategy(now);
          cause.strategy_started = true;
          safety = SafetyState::kDamping;
        } else {
          safety = SafetyState::kStopped;
        }
      }
      if (safety == SafetyState::kDamping) {
        write_strategy(now, cause);
      } else {
        write_released();
      }
      return true;
    } else {
      (void)now;
      (void)cause;
      return false;
    }
  }

  void start_strategy(double now)
  {
    if constexpr (T::kStrategyJoints) {
      const auto & p = config.params.safety;
      strategy = p.critical_strategy;
      strategy_start = now;
      strategy_duration = p.damping_duration;
      for (std::size_t j = 0; j < J; ++j) {
        strategy_from[j] = measured_joint(j);
      }
      to_default.knots[0] = strategy_from;
      to_default.knots[1] = p.default_config;
      to_default.requested[0] = p.damping_duration;
      to_default.begin(now, true, 1);
    } else {
      (void)now;
    }
  }

  void write_strategy(double now, Cause & cause)
  {
    writer = Writer::kStrategy;
    write_wheels_held(false);
    bool done = false;
    if (strategy == CriticalStrategy::kDefaultConfig) {
      done = to_default.sample(now, last_sample, last_rate);
      strategy_kp = 1.0;
    } else {  // damping: hold where the joints were while kp_scale fades 1 -> 0 (cosine)
      const double s = limit(std::max(0.0, now - strategy_start) / strategy_duration, 0.0, 1.0);
      last_sample = strategy_from;
      last_rate.fill(0.0);
      strategy_kp = (1.0 + std::cos(std::acos(-1.0) * s)) / 2.0;
      done = s >= 1.0;
    }
    for (std::size_t j = 0; j < J; ++j) {
      expect.position[W + j] = last_sample[j];
      expect.velocity[W + j] = last_rate[j];
      expect.effort[W + j] = 0.0;
      expect.kp_scale[W + j] = strategy_kp;
      expect.kd_scale[W + j] = 1.0;
    }
    if (done) {
      safety = SafetyState::kStopped;
      cause.strategy_done = true;
    }
  }

  void write_mode(double now, Cause & cause)
  {
    if (mode == Mode::kActive) {
      write_active(now, cause);
    } else if (mode == Mode::kTransition) {
      write_transition(now, cause);
    } else {
      write_released();
    }
  }

  void write_active(double now, Cause & cause)
  {
    writer = Writer::kActive;
    if (W > 0 && wheel_mode == WheelMode::kIk) {
      write_ik_wheels(now, cause);
    } else if constexpr (W > 0) {
      write_direct_wheels(now, cause);
    }
    if constexpr (T::kJoints) {
      if (
        reference_received &&
        !(now - last_reference_time <= config.params.joints_reference_timeout)) {
        ref_velocity.fill(0.0);  // hold the last position: no feed-forward
        ref_effort.fill(0.0);
        ++reference_timeouts;
        cause.stale_reference = true;
      }
    }
    for (std::size_t j = 0; j < J; ++j) {
      expect.position[W + j] = limit(ref_position[j], kLowerLimit[j], kUpperLimit[j]);
      expect.velocity[W + j] = limit(ref_velocity[j], -kVelocityLimit[j], kVelocityLimit[j]);
      expect.effort[W + j] = limit(ref_effort[j], -kEffortLimit[j], kEffortLimit[j]);
      expect.kp_scale[W + j] = limit(ref_kp[j], 0.0, 1.0);
      expect.kd_scale[W + j] = limit(ref_kd[j], 0.0, 1.0);
    }
  }

  void write_ik_wheels(double now, Cause & cause)
  {
    if constexpr (T::kIk) {
      const double age = now - last_twist_time;  // from the future (clock back) is stale too
      if (!(age >= 0.0 && age <= config.params.wheels_reference_timeout)) {
        twist = {};
        ++stale_cycles;
        cause.stale_twist = true;
      }
      applied = twist;
      if constexpr (T::kMotionLimits) {
        limit_twist(now, cause.stale_twist || ramping_down);
        applied = limited;
      }
      if (config.params.lpf_enabled) {
        cause.filter_stepped = true;
        const double dt = now - filter_time;
        filter_time = now;
        if (!filter_started || dt <= 0.0 || dt > 1.0) {  // (re)start from the input itself
          filter_started = true;
          filtered = applied;
        } else {
          const double wc = 2.0 * std::acos(-1.0) * config.params.lpf_cutoff_freq;
          const double a = limit(dt * wc / (1.0 + dt * wc), 0.0, 1.0);
          for (std::size_t k = 0; k < 3; ++k) {
            filtered[k] = a * applied[k] + (1.0 - a) * filtered[k];
          }
        }
        applied = filtered;
      }
      const auto & ik = kinematics().ik;
      const bool stopped = !posture_kin.conditioned;  // J(q) refused: the wheels stop
      std::array<double, W> rates{};
      for (std::size_t i = 0; i < W; ++i) {
        rates[i] = ik[i][0] * applied[0] + ik[i][1] * applied[1] + ik[i][2] * applied[2];
      }
      saturate_wheels(rates);
      for (std::size_t i = 0; i < W; ++i) {
        expect.position[i] = position[i];
        expect.velocity[i] = stopped ? 0.0 : rates[i];
        expect.effort[i] = 0.0;
        expect.kp_scale[i] = 0.0;
        expect.kd_scale[i] = 1.0;
      }
    } else {
      (void)now;
      (void)cause;
    }
  }

  /// The wheel saturation (issue 27): w_max,i = kWheelSaturationLimit[i] (1 - margin); beyond
  /// it, scale_twist multiplies every wheel by s = min_i w_max,i / |w_i| (the wheel that sets s
  /// lands on its limit), clamp_wheels clamps each wheel on its own.
  template <class Rates>
  void saturate_wheels(Rates & w) const
  {
    if constexpr (T::kWheelCommands) {
      const auto & p = config.params;
      std::array<double, W> lim{};
      for (std::size_t i = 0; i < W; ++i) {
        lim[i] = kWheelSaturationLimit[i] * (1.0 - p.saturation_margin);
      }
      if (p.wheel_saturation == WheelSaturation::kClampWheels) {
        for (std::size_t i = 0; i < W; ++i) {
          w[i] = limit(w[i], -lim[i], lim[i]);
        }
        return;
      }
      double s = 1.0;
      std::size_t sets = W;
      for (std::size_t i = 0; i < W; ++i) {
        if (std::abs(w[i]) > lim[i] && lim[i] / std::abs(w[i]) < s) {
          s = lim[i] / std::abs(w[i]);
          sets = i;
        }
      }
      for (std::size_t i = 0; i < W; ++i) {
        w[i] = limit(i == sets ? std::copysign(lim[i], w[i]) : s * w[i], -lim[i], lim[i]);
      }
    } else {
      (void)w;
    }
  }

  void write_direct_wheels(double now, Cause & cause)
  {
    if constexpr (T::kWheelCommands) {
      if (
        wheel_command_received &&
        !(now - last_wheel_command_time <= config.params.wheels_reference_timeout)) {
        wheel_velocity.fill(0.0);  // the gains are kept
        ++wheel_command_timeouts;
        cause.stale_wheel_command = true;
      }
      std::array<double, W> commanded = wheel_velocity;
      saturate_wheels(commanded);
      for (std::size_t i = 0; i < W; ++i) {
        expect.position[i] = position[i];
        expect.velocity[i] = commanded[i];
        expect.effort[i] = 0.0;
        expect.kp_scale[i] = limit(wheel_kp[i], 0.0, 1.0);
        expect.kd_scale[i] = limit(wheel_kd[i], 0.0, 1.0);
      }
    } else {
      (void)now;
      (void)cause;
    }
  }

  void write_transition(double now, Cause & cause)
  {
    const bool done = transition.sample(now, last_sample, last_rate);
    writer = done ? Writer::kTransitionEnd : Writer::kTransition;
    write_wheels_held(lock_wheels());
    const std::array<double, 2> gains = end_gains();
    for (std::size_t j = 0; j < J; ++j) {
      expect.position[W + j] = last_sample[j];
      expect.velocity[W + j] = last_rate[j];
      expect.effort[W + j] = 0.0;
      expect.kp_scale[W + j] = done ? gains[0] : 1.0;
      expect.kd_scale[W + j] = done ? gains[1] : 1.0;
    }
    if (done) {  // ACTIVE, holding the posture with its end gains
      cause.transition_done = true;
      enter_active();
      ++transitions;
      for (std::size_t j = 0; j < J; ++j) {
        ref_position[j] = last_sample[j];
        ref_velocity[j] = 0.0;
        ref_effort[j] = 0.0;
        ref_kp[j] = gains[0];
        ref_kd[j] = gains[1];
      }
    }
  }
};

}  // namespace MULINEX_NAMESPACE::core::props

#endif  // MULINEX_PROPERTIES__MODEL_HPP_
