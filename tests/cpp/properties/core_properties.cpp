// Property test of one generated controller core (<robot>_controller/core.hpp).
//
// One generic harness, compiled once per robot (tests/cpp/properties/CMakeLists.txt passes
// MULINEX_NAMESPACE, MULINEX_CORE_HEADER and MULINEX_ROBOT); what the robot has (twist/IK, wheel
// modes, joints, postures, safety supervisor, sim mode) is detected from the core's types
// (common.hpp). It draws seeded random event sequences (events.hpp: service requests alone and
// combined, postures, wheel-mode switches, twists and direct wheel commands with NaN/Inf/huge
// values, named joint references, deadline misses, heartbeats with long gaps, temperatures and
// voltages from normal to hot, clock jumps, non-finite measurements, new Configs), runs them
// through Core::update() and checks the invariants below after EVERY cycle, against an
// independent model of the whole diagram (model.hpp). Invariants (the names failures print):
//
//   inactive_released         INACTIVE (and no safety strategy writing) => every motor velocity
//                             0, kp_scale 0, kd_scale 1, position and effort 0
//   stopped_released          safety STOPPED => INACTIVE and released (but the cycle that ends a
//                             strategy, which still writes its last sample)
//   emergency_stops           an emergency request => INACTIVE and released after that same
//                             update(), from any state; during DAMPING (or the CRITICAL cycle)
//                             it aborts the strategy: STOPPED
//   finite_commands           every command (and sim_effort) finite
//   gain_scales_range         kp_scale and kd_scale in [0, 1]
//   finite_pose               pose odometry: pose, twist and both covariances finite whatever
//                             was measured, yaw in [-pi, pi], variances >= 0, covariances
//                             symmetric
//   mirrored_pose_is_the_twist_integral   pose odometry, measurement mirroring the command
//                             (run_mirror): the pose is the commanded twist integrated
//   joint_position_limits     joint positions within [kLowerLimit, kUpperLimit], every mode
//   joint_velocity_limits     |joint velocity| <= kVelocityLimit, every mode
//   joint_effort_limits       |joint effort| (and |sim_effort|) <= kEffortLimit
//   wheel_rate_bound          IK mode: |wheel rate_i| <= sum_j |ik[i][j]| * twist_limit_j (filter
//                             included); every mode: |rate_i| <= kWheelSaturationLimit_i (1 -
//                             wheel_saturation_margin) <= kWheelVelocityLimit_i
//   transition_wheels_held    TRANSITION: wheels velocity 0, kd 1, kp 1 at the locked position
//                             (posture lock_wheels) or kp 0 at the measured one
//   trajectory_rate_limit     between two cycles of one trajectory (a posture transition or the
//                             default_config strategy), |dq| <= kVelocityLimit |dt|: stretched,
//                             not only its rate command clamped
//   transition_starts_where_it_stands   from ACTIVE at the last command, from INACTIVE at the
//                             measured positions (clamped), at rest
//   transition_follows_profile  the cosine / quintic segments of the model, kp = kd = 1
//   posture_ends_at_target    TRANSITION -> ACTIVE: exactly the target, velocity 0, the posture's
//                             end_kp_scale / end_kd_scale
//   strategy_follows_model    DAMPING (and its CRITICAL cycle): damping holds the measured
//                             positions while kp fades by the cosine law; default_config moves
//                             to its targets (stretched); wheels held at velocity 0
//   transition_diagram        every mode change has its cause: I->A activate (NORMAL); ->T a
//                             posture (not CRITICAL/DAMPING/STOPPED); T->A the trajectory time;
//                             A->I emergency, deadline (IK mode, on_stream_loss inactive; stop
//                             brakes to zero in ACTIVE), the end of the ramp down after it
//                             (motion limits with a deceleration) or CRITICAL; T->I emergency
//                             or CRITICAL (never the deadline)
//   model_mode, model_wheel_mode, model_safety_state   the core's state equals the model's
//   critical_forces_inactive  CRITICAL => INACTIVE that same cycle
//   safety_keeps_inactive     DAMPING or STOPPED => INACTIVE
//   activation_only_from_normal   INACTIVE -> ACTIVE only while the safety state is NORMAL
//   postures_refused_by_safety    -> TRANSITION only in NORMAL or WARNING
//   wheel_rates_follow_twist, stale_twist_stops_wheels, wheel_velocity_mode (ACTIVE, IK mode:
//                             the IK of the clamped, filtered twist; 0 when stale)
//   direct_wheels_follow_commands (ACTIVE, direct: the clamped commands; 0 after the timeout)
//   joint_commands_follow_reference (ACTIVE joints = the clamped references; velocity and effort
//                             0 after joints_reference_timeout)
//   sim_effort_law, config_applied_outside_motion, counters, merge_reference, merge_wheel_command
//
//   core_properties_<robot> [--seed N] [--sequences N] [--first K] [--trace] [--max-failures N]
//
// Sequence k of seed S is reproducible on its own: `--seed S --first k --sequences 1 --trace`.
// On failure it prints the invariant, the seed, the sequence index and the cycle, and exits 1.
#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common.hpp"
#include "events.hpp"
#include "model.hpp"

namespace MULINEX_NAMESPACE::core::props
{
std::uint64_t mix(std::uint64_t a, std::uint64_t b)
{
  Rng r(a ^ (b * 0xD1B54A32D192ED03ULL));
  r.next();
  return r.next();
}

std::uint64_t fnv1a(const char * s)
{
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (; *s != '\0'; ++s) {
    h = (h ^ static_cast<unsigned char>(*s)) * 0x100000001B3ULL;
  }
  return h;
}

constexpr std::array<const char *, 3> kModeNames{{"INACTIVE", "ACTIVE", "TRANSITION"}};
constexpr std::array<const char *, 3> kModeLetters{{"I", "A", "T"}};
constexpr std::array<const char *, 5> kSafetyNames{
  {"NORMAL", "WARNING", "CRITICAL", "DAMPING", "STOPPED"}};
constexpr std::array<const char *, 5> kSafetyLetters{{"N", "W", "C", "D", "S"}};

std::size_t index_of(Mode m)
{
  return m == Mode::kActive ? 1U : (m == Mode::kTransition ? 2U : 0U);
}
std::size_t index_of(SafetyState s)
{
  const auto i = static_cast<std::size_t>(s);
  return i < 5U ? i : 0U;
}
std::size_t index_of(WheelMode w)
{
  return w == WheelMode::kDirect ? 1U : 0U;
}
const char * name_of(Mode m)
{
  return kModeNames[index_of(m)];
}
const char * name_of(SafetyState s)
{
  return kSafetyNames[index_of(s)];
}
const char * name_of(WheelMode w)
{
  return w == WheelMode::kDirect ? "direct" : "ik";
}

struct Options
{
  std::uint64_t seed = 1;
  std::uint64_t sequences = 25000;
  std::uint64_t first = 0;
  std::uint64_t max_failures = 10;
  bool trace = false;
};

struct Stats
{
  std::uint64_t sequences = 0;
  std::uint64_t cycles = 0;
  std::uint64_t failed_sequences = 0;
  std::uint64_t cycles_in[3] = {0, 0, 0};
  std::uint64_t transitions[3][3] = {};
  std::uint64_t wheel_cycles[2] = {0, 0};  // ACTIVE cycles per wheel mode
  std::uint64_t wheel_switches[2][2] = {};
  std::uint64_t safety_cycles[5] = {};
  std::uint64_t safety_edges[5][5] = {};
  std::uint64_t emergencies = 0;
  std::uint64_t emergency_in_transition = 0;
  std::uint64_t emergency_aborts = 0;
  std::uint64_t deadline_stops = 0;
  std::uint64_t stream_stops = 0;  // on_stream_loss stop: a driving robot braked by a loss
  std::uint64_t mirror_sequences = 0;  // mirrored measurements (pose odometry)
  std::uint64_t mirror_cycles = 0;
  double mirror_position_error = 0.0;  // the largest |pose - integral of the commanded twist|
  double mirror_yaw_error = 0.0;
  std::uint64_t critical_stops = 0;  // ACTIVE or TRANSITION -> INACTIVE by CRITICAL
  std::uint64_t postures_started = 0;
  std::uint64_t postures_completed = 0;
  std::uint64_t postures_stretched = 0;
  std::uint64_t strategies_done[3] = {0, 0, 0};  // damping, default_config, released at once
  std::uint64_t critical_temperature = 0;
  std::uint64_t critical_voltage = 0;
  std::uint64_t critical_heartbeat = 0;
  std::uint64_t recovered = 0;
  std::uint64_t safety_switched_off = 0;
  std::uint64_t stale_twist = 0;
  std::uint64_t stale_wheel_command = 0;
  std::uint64_t stale_reference = 0;
  std::uint64_t filter_steps = 0;
  std::uint64_t configs_deferred = 0;
  std::uint64_t posture_evaluations = 0;
  std::uint64_t posture_fallbacks = 0;
  std::uint64_t ill_conditioned = 0;
};

template <class T>
class Harness
{
  using CoreT = typename T::Core;
  using ConfigT = typename T::Config;
  using StateT = typename T::State;
  using InputsT = typename T::Inputs;
  using CommandsT = typename T::Commands;
  using ModelT = Model<T>;
  using Writer = typename ModelT::Writer;
  using Cause = typename ModelT::Cause;

  /// The state before a cycle, for the rules that look at the change.
  struct Before
  {
    Mode mode = Mode::kInactive;                // the core's
    SafetyState safety = SafetyState::kNormal;  // the model's internal state (DAMPING ...)
    SafetyState shown = SafetyState::kNormal;   // what the core reported
    WheelMode wheel_mode = WheelMode::kIk;
    typename ModelT::Writer writer = ModelT::Writer::kReleased;  // the model's
    double now = 0.0;
    CommandsT out{};
  };

public:
  explicit Harness(const Options & o) : opt_(o) {}

  int run()
  {
    const std::uint64_t robot = fnv1a(MULINEX_ROBOT);
    for (std::uint64_t k = opt_.first; k < opt_.first + opt_.sequences; ++k) {
      bool ok = run_sequence(k, mix(mix(opt_.seed, robot), k));
      if (ok && k % kMirrorEvery == 0) {
        ok = run_mirror(k, mix(mix(opt_.seed, robot ^ 0x6d6972726f72ULL), k));
      }
      if (!ok) {
        ++stats_.failed_sequences;
        if (stats_.failed_sequences >= opt_.max_failures) {
          std::printf("stopping after %" PRIu64 " failing sequences\n", stats_.failed_sequences);
          break;
        }
      }
      ++stats_.sequences;
    }
    print_stats();
    return stats_.failed_sequences == 0 ? 0 : 1;
  }

private:
  // -------------------------------------------------------------------------------------------
  // mirrored_pose_is_the_twist_integral: with the measurement mirroring the command (each
  // cycle the wheels report the velocities commanded the cycle before, their positions
  // advanced by them over the period), the pose is the commanded twist integrated: the
  // twist the wheels were sent (core.saturation().twist(): the IK's input scaled, or the FK of
  // the clamped rates, where a wheel would exceed its limit; vy dropped by a base without
  // lateral motion),
  // held over the next period, through the exponential map on SE(2) in long double. Tolerance
  // 1e-9 m and rad, from the arithmetic: at most 1,000 periods of >= 1 ms, positions below
  // 200 rad, so a rate from a position delta carries <= 3 eps 200 / 1e-3 = 1.3e-10 rad/s, under
  // 1e-13 m per period through the FK; a period lost or counted twice leaves >= 1e-6.
  static constexpr std::uint64_t kMirrorEvery = 10;
  static constexpr double kMirrorTol = 1e-9;

  bool run_mirror(std::uint64_t index, std::uint64_t seed)
  {
    if constexpr (T::kPoseOdometry && T::kIk) {
      Rng r(seed);
      index_ = index;
      cycle_ = 0;
      ConfigT config = CoreT::default_config();
      typename T::Params p = config.params;
      p.odometry_source = r.chance(0.5) ? OdometrySource::kPosition : OdometrySource::kVelocity;
      p.lpf_enabled = r.chance(0.5);
      if constexpr (T::kSafety) {
        p.safety.enabled = false;  // zero telemetry would read as an empty battery
      }
      const char * error = nullptr;
      if (!make_config(p, config, &error)) {
        violation("mirrored_pose_is_the_twist_integral", "make_config: %s", error);
        report_failure();
        return false;
      }
      double now = r.pick(std::array<double, 3>{{0.0, 12.5, 1.7e9}});
      StateT state{};
      CoreT core(config);
      core.reset(now, state);
      CommandsT out{};
      long double x = 0.0L, y = 0.0L, yaw = 0.0L;
      std::array<long double, 3> held{{0.0L, 0.0L, 0.0L}};  // the twist commanded last cycle
      const std::uint64_t cycles = 50 + r.below(950);
      const double lim[3] = {config.params.twist_limit_x, config.params.twist_limit_y, config.params.twist_limit_z};
      for (std::uint64_t c = 0; c < cycles; ++c) {
        cycle_ = c;
        const double dt = kControlPeriod * (r.chance(0.1) ? r.uniform(0.5, 3.0) : 1.0);
        const double before = now;
        now += dt;
        const double period = now - before;  // what the core measures
        for (std::size_t i = 0; i < M; ++i) {
          if (i < W) {
            state.velocity[i] = out.velocity[i];
            state.position[i] += out.velocity[i] * period;
          } else {
            state.position[i] = out.position[i];
            state.velocity[i] = out.velocity[i];
          }
        }
        InputsT in{};
        if (c == 0) {
          in.requests = kRequestActivate;
        }
        if (r.chance(0.2)) {
          in.has_twist = true;
          in.twist.vx = r.uniform(-lim[0], lim[0]);
          in.twist.vy = r.uniform(-lim[1], lim[1]);
          in.twist.wz = r.chance(0.1) ? 0.0 : r.uniform(-lim[2], lim[2]);
        }
        core.update(now, state, in, out);
        ++stats_.mirror_cycles;
        // the reference: the twist held over this period
        const long double th = held[2] * period;
        const long double ux = held[0] * period, uy = held[1] * period;
        long double s = 1.0L, k = 0.0L;
        if (std::fabs(th) < 1e-6L) {
          s = 1.0L - th * th / 6.0L;
          k = th / 2.0L - th * th * th / 24.0L;
        } else {
          s = std::sin(th) / th;
          k = (1.0L - std::cos(th)) / th;
        }
        const long double dx = s * ux - k * uy, dy = k * ux + s * uy;
        x += std::cos(yaw) * dx - std::sin(yaw) * dy;
        y += std::sin(yaw) * dx + std::cos(yaw) * dy;
        yaw += th;
        const auto & applied = core.saturation().twist();  // what the wheels were sent
        held = {{applied.vx, features::kLateral ? applied.vy : 0.0, applied.wz}};
        const auto & pose = core.pose_odometry().pose();
        const double de = std::hypot(static_cast<double>(pose.x - x), static_cast<double>(pose.y - y));
        const double dyaw = std::abs(std::remainder(static_cast<double>(pose.yaw - yaw), 2.0 * std::acos(-1.0)));
        stats_.mirror_position_error = std::max(stats_.mirror_position_error, de);
        stats_.mirror_yaw_error = std::max(stats_.mirror_yaw_error, dyaw);
        if (!(de <= kMirrorTol && dyaw <= kMirrorTol) || core.mode() != Mode::kActive ||
            core.counters().odometry_rejections != 0U) {
          violation(
            "mirrored_pose_is_the_twist_integral",
            "pose (%.17g, %.17g, %.17g), integral of the commanded twist (%.17g, %.17g, %.17g): "
            "%.3g m, %.3g rad; source %s, filter %s, mode %s, rejected periods %" PRIu64,
            pose.x, pose.y, pose.yaw, static_cast<double>(x), static_cast<double>(y),
            static_cast<double>(std::remainder(yaw, 2.0L * std::acos(-1.0L))), de, dyaw,
            p.odometry_source == OdometrySource::kPosition ? "position" : "velocity",
            p.lpf_enabled ? "on" : "off", name_of(core.mode()),
            static_cast<std::uint64_t>(core.counters().odometry_rejections));
          report_failure();
          return false;
        }
      }
      ++stats_.mirror_sequences;
      return true;
    } else {
      (void)index;
      (void)seed;
      return true;
    }
  }

  bool run_sequence(std::uint64_t index, std::uint64_t seed)
  {
    Rng r(seed);
    index_ = index;
    merge_failed_ = false;
    Profile f = events_.random_profile(r);
    ConfigT config = CoreT::default_config();
    if (r.chance(0.8)) {
      events_.random_config(r, config);
    }
    double now = r.pick(std::array<double, 4>{{0.0, 0.0, 12.5, 1.7e9}});
    StateT state{};
    events_.initial_state(r, state);
    model_.reset(config, state);  // its thresholds shape the first measurements
    events_.measure_safety(r, f, model_, state);
    CoreT core(config);
    core.reset(now, state);
    model_.reset(config, state);
    typename T::Reference pending_reference{};
    typename T::WheelCommand pending_wheels{};
    std::uint64_t passed_reference = 0;  // adapter: the last sequence handed to update()
    std::uint64_t passed_wheels = 0;
    CommandsT out{};
    Before before{};
    before.now = now;
    if constexpr (T::kWheelModes) {
      before.wheel_mode = core.wheel_mode();
    }

    for (std::uint64_t c = 0; c < f.cycles; ++c) {
      cycle_ = c;
      now += events_.time_step(r, f);
      events_.measure(r, f, model_, out, state);

      InputsT in{};
      in.requests = events_.requests(r, f, c);
      ConfigT new_config{};
      if (r.chance(f.p_config) && events_.random_config(r, new_config)) {
        in.config = &new_config;
        ++events_.drawn.configs;
      }
      events_.twist_and_misses(r, f, model_, in);
      if constexpr (T::kHeartbeat) {
        in.heartbeats = events_.heartbeats(r, f, c);
      }
      if constexpr (T::kJoints) {
        in.reference = messages(
          r, f.p_reference, 3, pending_reference, passed_reference, "merge_reference",
          &Events<T>::template merge_reference_message<typename T::Reference>);
      }
      if constexpr (T::kWheelCommands) {
        in.wheel_command = messages(
          r, f.p_wheel_command, 2, pending_wheels, passed_wheels, "merge_wheel_command",
          &Events<T>::template merge_wheel_message<typename T::WheelCommand>);
      }
      if (merge_failed_) {
        return false;
      }

      // ---- step the model, then the core
      before.safety = model_.safety;
      const Cause cause = model_.step(now, state, in);
      core.update(now, state, in, out);
      ++stats_.cycles;
      if (opt_.trace) {
        trace(now, state, in, core, out);
      }
      if (!check(before, cause, in, core, out, now)) {
        return false;
      }
      count(before, cause, core);
      before.mode = core.mode();
      before.shown = shown(core);
      if constexpr (T::kWheelModes) {
        before.wheel_mode = core.wheel_mode();
      }
      before.writer = model_.writer;
      before.now = now;
      before.out = out;
    }
    return true;
  }

  /// Up to `most` random messages merged into `pending` (after the adapter dropped the fields
  /// update() has already seen); the pending update handed to update() (or, now and then, not).
  template <class U, class Merge>
  const U * messages(
    Rng & r, double p, std::uint64_t most, U & pending, std::uint64_t & passed,
    const char * invariant, Merge merge)
  {
    const std::uint64_t n = r.chance(p) ? 1 + r.below(most) : 0;
    for (std::uint64_t k = 0; k < n && !merge_failed_; ++k) {
      if (passed == pending.sequence) {
        pending.fields.fill(0);
      }
      std::string why;
      if (!(events_.*merge)(r, pending, why)) {
        violation(invariant, "%s", why.c_str());
        report_failure();
        merge_failed_ = true;
      }
    }
    if (r.chance(0.05)) {
      return nullptr;
    }
    passed = pending.sequence;
    return &pending;
  }

  static SafetyState shown(const CoreT & core)
  {
    if constexpr (T::kSafety) {
      return core.safety_state();
    } else {
      (void)core;
      return SafetyState::kNormal;
    }
  }

  // -------------------------------------------------------------------------------------------
  // The invariants, every cycle.
  bool check(
    const Before & b, const Cause & cause, const InputsT & in, const CoreT & core,
    const CommandsT & out, double now)
  {
    failures_.clear();
    check_released(b, cause, in, core, out);
    check_ranges(core, out);
    check_transition(b, cause, core, out, now);
    check_strategy(b, out, now);
    check_active(cause, core, out);
    check_diagram(b, cause, in, core);
    check_config(core);
    check_counters(core);
    if (!failures_.empty()) {
      report_failure();
      return false;
    }
    return true;
  }

  static bool released(const CommandsT & out, std::size_t i)
  {
    return out.position[i] == 0.0 && out.velocity[i] == 0.0 && out.effort[i] == 0.0 &&
           out.kp_scale[i] == 0.0 && out.kd_scale[i] == 1.0;
  }

  /// The first motor that is not released, or M.
  static std::size_t not_released(const CommandsT & out)
  {
    for (std::size_t i = 0; i < M; ++i) {
      if (!released(out, i)) {
        return i;
      }
    }
    return M;
  }

  void motor_violation(const char * name, const char * what, const CommandsT & out, std::size_t i)
  {
    violation(
      name, "%s %s: position %.17g velocity %.17g effort %.17g kp_scale %.17g kd_scale %.17g", what,
      kMotorNames[i], out.position[i], out.velocity[i], out.effort[i], out.kp_scale[i],
      out.kd_scale[i]);
  }

  void check_released(
    const Before & b, const Cause & cause, const InputsT & in, const CoreT & core,
    const CommandsT & out)
  {
    const std::size_t held = not_released(out);
    const bool strategy = model_.writer == Writer::kStrategy;
    if (core.mode() == Mode::kInactive && !strategy && held < M) {
      motor_violation("inactive_released", "INACTIVE", out, held);
    }
    if (T::kSafety && shown(core) == SafetyState::kStopped) {
      if (core.mode() != Mode::kInactive) {
        violation("stopped_released", "STOPPED in %s", name_of(core.mode()));
      } else if (!cause.strategy_done && held < M) {
        motor_violation("stopped_released", "STOPPED", out, held);
      }
    }
    if ((in.requests & kRequestEmergency) != 0U) {
      if (core.mode() != Mode::kInactive) {
        violation(
          "emergency_stops", "emergency request (bits 0x%08" PRIx32 ") in %s left the core %s",
          in.requests, name_of(b.mode), name_of(core.mode()));
      } else if (held < M) {
        motor_violation(
          "emergency_stops",
          "after an emergency request (safety " + std::string(name_of(shown(core))) + ")", out,
          held);
      }
      if (b.safety == SafetyState::kDamping && shown(core) != SafetyState::kStopped) {
        violation(
          "emergency_stops", "emergency during DAMPING left the supervisor %s",
          name_of(shown(core)));
      }
    }
  }

  void motor_violation(
    const char * name, const std::string & what, const CommandsT & out, std::size_t i)
  {
    motor_violation(name, what.c_str(), out, i);
  }

  void check_ranges(const CoreT & core, const CommandsT & out)
  {
    for (std::size_t i = 0; i < M; ++i) {
      bool finite = std::isfinite(out.position[i]) && std::isfinite(out.velocity[i]) &&
                    std::isfinite(out.effort[i]) && std::isfinite(out.kp_scale[i]) &&
                    std::isfinite(out.kd_scale[i]);
      if constexpr (T::kSim) {
        finite = finite && std::isfinite(out.sim_effort[i]);
      }
      if (!finite) {
        motor_violation("finite_commands", "non-finite", out, i);
        break;
      }
    }
    for (std::size_t i = 0; i < M; ++i) {
      if (!(out.kp_scale[i] >= 0.0 && out.kp_scale[i] <= 1.0 && out.kd_scale[i] >= 0.0 &&
            out.kd_scale[i] <= 1.0)) {
        motor_violation("gain_scales_range", "scales", out, i);
        break;
      }
    }
    const Mode mode = core.mode();
    for (std::size_t j = 0; j < J; ++j) {
      const std::size_t i = W + j;
      if (!(out.position[i] >= kLowerLimit[j] && out.position[i] <= kUpperLimit[j])) {
        violation(
          "joint_position_limits", "%s in %s: position %.17g outside [%.17g, %.17g]",
          kMotorNames[i], name_of(mode), out.position[i], kLowerLimit[j], kUpperLimit[j]);
      }
      if (!(std::abs(out.velocity[i]) <= kVelocityLimit[j])) {
        violation(
          "joint_velocity_limits", "%s in %s: velocity %.17g beyond +-%.17g", kMotorNames[i],
          name_of(mode), out.velocity[i], kVelocityLimit[j]);
      }
      if (!(std::abs(out.effort[i]) <= kEffortLimit[j])) {
        violation(
          "joint_effort_limits", "%s: effort %.17g beyond +-%.17g", kMotorNames[i], out.effort[i],
          kEffortLimit[j]);
      }
    }
    check_sim(out);
    check_wheel_bound(core, out);
    check_pose(core);
  }

  void check_pose(const CoreT & core)
  {
    if constexpr (T::kPoseOdometry) {
      const auto & odom = core.pose_odometry();
      const auto & pose = odom.pose();
      const auto & twist = odom.twist();
      bool ok = std::isfinite(pose.x) && std::isfinite(pose.y) && std::abs(pose.yaw) <= 3.14159265358979323846 &&
                std::isfinite(twist.vx) && std::isfinite(twist.vy) && std::isfinite(twist.wz);
      for (std::size_t r = 0; r < 3; ++r) {
        ok = ok && odom.pose_covariance()[r][r] >= 0.0 && odom.twist_covariance()[r][r] >= 0.0;
        for (std::size_t q = 0; q < 3; ++q) {
          ok = ok && std::isfinite(odom.pose_covariance()[r][q]) && std::isfinite(odom.twist_covariance()[r][q]) &&
               odom.pose_covariance()[r][q] == odom.pose_covariance()[q][r] &&
               odom.twist_covariance()[r][q] == odom.twist_covariance()[q][r];
        }
      }
      if (!ok) {
        violation("finite_pose", "pose (%.17g, %.17g, %.17g), twist (%.17g, %.17g, %.17g), var x %.17g", pose.x, pose.y,
                  pose.yaw, twist.vx, twist.vy, twist.wz, odom.pose_covariance()[0][0]);
      }
    } else {
      (void)core;
    }
  }

  void check_sim(const CommandsT & out)
  {
    if constexpr (T::kSim) {
      const auto & p = model_.config.params;
      for (std::size_t i = 0; i < M; ++i) {
        const double e = out.kp_scale[i] * p.sim_kp * (out.position[i] - model_.position[i]) +
                         out.kd_scale[i] * p.sim_kd * (out.velocity[i] - model_.velocity[i]) +
                         out.effort[i];
        if (!(std::abs(out.sim_effort[i] - e) <= 1e-9 * (1.0 + std::abs(e)))) {
          violation(
            "sim_effort_law",
            "%s: sim_effort %.17g, kp kp_sim (q* - q) + kd kd_sim (v* - v) + "
            "effort = %.17g",
            kMotorNames[i], out.sim_effort[i], e);
        }
        if (i >= W && !(std::abs(out.sim_effort[i]) <= kEffortLimit[i - W])) {
          violation(
            "joint_effort_limits", "%s: sim_effort %.17g beyond +-%.17g", kMotorNames[i],
            out.sim_effort[i], kEffortLimit[i - W]);
        }
      }
    } else {
      (void)out;
    }
  }

  void check_wheel_bound(const CoreT & core, const CommandsT & out)
  {
    bool ik_mode = false;
    std::array<double, 3> lim{};
    if constexpr (T::kWheelModes) {
      ik_mode = core.wheel_mode() == WheelMode::kIk;
      const auto & p = core.config().params;
      lim = {{p.twist_limit_x, p.twist_limit_y, p.twist_limit_z}};
    }
    double margin = 0.0;  // wheel_saturation_margin (robots with wheels)
    if constexpr (T::kWheelCommands) {
      margin = core.config().params.saturation_margin;
    }
    for (std::size_t i = 0; i < W; ++i) {
      double bound = std::min(kWheelVelocityLimit[i], kWheelSaturationLimit[i] * (1.0 - margin));
      if constexpr (T::kWheelModes) {
        const auto & ik = model_.kinematics().ik;  // J(q) in posture mode
        if (ik_mode) {
          double twist_bound =
            std::abs(ik[i][0]) * lim[0] + std::abs(ik[i][1]) * lim[1] + std::abs(ik[i][2]) * lim[2];
          twist_bound += 1e-9 + 1e-15 * twist_bound;
          bound = std::min(bound, twist_bound);
        }
      }
      if (!(std::abs(out.velocity[i]) <= bound)) {
        violation(
          "wheel_rate_bound", "%s (%s mode, %s): |%.17g| > %.17g (twist limits %.17g %.17g %.17g)",
          kMotorNames[i], ik_mode ? "ik" : "direct", name_of(core.mode()), out.velocity[i], bound,
          lim[0], lim[1], lim[2]);
      }
    }
  }

  // ---- postures
  void check_transition(
    const Before & b, const Cause & cause, const CoreT & core, const CommandsT & out, double now)
  {
    if constexpr (T::kPostures) {
      const ModelT & m = model_;
      const bool transition = core.mode() == Mode::kTransition || cause.transition_done;
      if (transition) {
        const bool lock = m.lock_wheels();
        for (std::size_t i = 0; i < W; ++i) {
          const double at = lock ? m.wheel_lock[i] : m.position[i];
          if (!(out.velocity[i] == 0.0 && out.effort[i] == 0.0 && out.kd_scale[i] == 1.0 &&
                out.kp_scale[i] == (lock ? 1.0 : 0.0) && out.position[i] == at)) {
            motor_violation(
              "transition_wheels_held",
              std::string(lock ? "locked at " : "damped at the measured ") + std::to_string(at),
              out, i);
            break;
          }
        }
      }
      // Two cycles of one transition (the core can only leave TRANSITION to ACTIVE at its end).
      if (b.mode == Mode::kTransition && core.mode() != Mode::kInactive) {
        check_rate_limit(b, out, now, "posture transition");
      }
      if (b.mode != Mode::kTransition && core.mode() == Mode::kTransition) {
        for (std::size_t j = 0; j < J; ++j) {
          const std::size_t i = W + j;
          const double from = b.mode == Mode::kActive
                                ? b.out.position[i]
                                : limit(m.position[i], kLowerLimit[j], kUpperLimit[j]);
          if (!(out.position[i] == from && out.velocity[i] == 0.0)) {
            violation(
              "transition_starts_where_it_stands",
              "%s from %s: first position %.17g velocity %.17g, expected %.17g at rest",
              kMotorNames[i], name_of(b.mode), out.position[i], out.velocity[i], from);
            break;
          }
        }
      }
      if (m.writer == Writer::kTransition && core.mode() == Mode::kTransition) {
        for (std::size_t j = 0; j < J; ++j) {
          const std::size_t i = W + j;
          const double span = std::abs(m.transition.knots[0][j]) +
                              std::abs(m.transition.knots[m.transition.segments][j]);
          const double e = m.expect.velocity[i];
          if (!(std::abs(out.position[i] - m.expect.position[i]) <= 1e-9 * (1.0 + span) &&
                std::abs(out.velocity[i] - e) <= 1e-9 * (1.0 + std::abs(e) + span) &&
                out.kp_scale[i] == 1.0 && out.kd_scale[i] == 1.0 && out.effort[i] == 0.0)) {
            violation(
              "transition_follows_profile",
              "%s (posture %zu): position %.17g velocity %.17g kp %.17g kd %.17g; model %.17g "
              "%.17g",
              kMotorNames[i], m.posture, out.position[i], out.velocity[i], out.kp_scale[i],
              out.kd_scale[i], m.expect.position[i], e);
            break;
          }
        }
      }
      if (cause.transition_done) {
        const std::array<double, 2> gains = m.end_gains();
        for (std::size_t j = 0; j < J; ++j) {
          const std::size_t i = W + j;
          if (!(out.position[i] == m.transition.knots[m.transition.segments][j] &&
                out.velocity[i] == 0.0 && out.effort[i] == 0.0 && out.kp_scale[i] == gains[0] &&
                out.kd_scale[i] == gains[1])) {
            violation(
              "posture_ends_at_target",
              "%s (posture %zu): position %.17g velocity %.17g kp %.17g kd %.17g; target %.17g, "
              "end gains %.17g %.17g",
              kMotorNames[i], m.posture, out.position[i], out.velocity[i], out.kp_scale[i],
              out.kd_scale[i], m.transition.knots[m.transition.segments][j], gains[0], gains[1]);
            break;
          }
        }
      }
    } else {
      (void)b;
      (void)cause;
      (void)core;
      (void)out;
      (void)now;
    }
  }

  /// Two samples of one trajectory lie on it: |dq| <= vmax |d elapsed| <= vmax |dt|.
  void check_rate_limit(const Before & b, const CommandsT & out, double now, const char * what)
  {
    const double dt = std::abs(now - b.now);
    for (std::size_t j = 0; j < J; ++j) {
      const double dq = std::abs(out.position[W + j] - b.out.position[W + j]);
      if (!(dq <= kVelocityLimit[j] * dt * (1.0 + 1e-9) + 1e-12)) {
        violation(
          "trajectory_rate_limit",
          "%s: %s moved %.17g in %.17g s: %.17g rad/s beyond the URDF limit %.17g", what,
          kMotorNames[W + j], dq, dt, dq / dt, kVelocityLimit[j]);
        break;
      }
    }
  }

  // ---- the critical strategies
  void check_strategy(const Before & b, const CommandsT & out, double now)
  {
    const ModelT & m = model_;
    if (m.writer != Writer::kStrategy) {
      return;
    }
    if (b.writer == Writer::kStrategy) {  // the strategy started no earlier than last cycle
      check_rate_limit(b, out, now, "safety strategy");
    }
    for (std::size_t i = 0; i < W; ++i) {
      if (!(out.velocity[i] == 0.0 && out.effort[i] == 0.0 && out.kp_scale[i] == 0.0 &&
            out.kd_scale[i] == 1.0 && out.position[i] == m.position[i])) {
        motor_violation("strategy_follows_model", "wheel not held at velocity 0", out, i);
        break;
      }
    }
    for (std::size_t j = 0; j < J; ++j) {
      const std::size_t i = W + j;
      const double q = m.expect.position[i];
      const double v = m.expect.velocity[i];
      const double kp = m.expect.kp_scale[i];
      if (!(std::abs(out.position[i] - q) <= 1e-9 * (1.0 + std::abs(q)) &&
            std::abs(out.velocity[i] - v) <= 1e-9 * (1.0 + std::abs(v)) &&
            std::abs(out.kp_scale[i] - kp) <= 1e-12 && out.kd_scale[i] == 1.0 &&
            out.effort[i] == 0.0)) {
        violation(
          "strategy_follows_model",
          "%s (strategy %d): position %.17g velocity %.17g kp %.17g kd %.17g; model %.17g %.17g "
          "kp %.17g",
          kMotorNames[i], static_cast<int>(m.strategy), out.position[i], out.velocity[i],
          out.kp_scale[i], out.kd_scale[i], q, v, kp);
        break;
      }
    }
  }

  // ---- ACTIVE: wheels by the wheel mode, joints by the references
  void check_active(const Cause & cause, const CoreT & core, const CommandsT & out)
  {
    const ModelT & m = model_;
    if (!(m.writer == Writer::kActive && core.mode() == Mode::kActive)) {
      return;
    }
    if (W > 0 && m.wheel_mode == WheelMode::kIk) {
      check_ik_wheels(cause, core, out);
    } else {
      for (std::size_t i = 0; i < W; ++i) {
        if (!(out.velocity[i] == m.expect.velocity[i] && out.kp_scale[i] == m.expect.kp_scale[i] &&
              out.kd_scale[i] == m.expect.kd_scale[i] && out.effort[i] == 0.0 &&
              out.position[i] == m.position[i])) {
          violation(
            "direct_wheels_follow_commands",
            "%s: velocity %.17g kp %.17g kd %.17g position %.17g; model %.17g %.17g %.17g %.17g",
            kMotorNames[i], out.velocity[i], out.kp_scale[i], out.kd_scale[i], out.position[i],
            m.expect.velocity[i], m.expect.kp_scale[i], m.expect.kd_scale[i], m.position[i]);
          break;
        }
      }
    }
    for (std::size_t j = 0; j < J; ++j) {
      const std::size_t i = W + j;
      if (!(out.position[i] == m.expect.position[i] && out.velocity[i] == m.expect.velocity[i] &&
            out.effort[i] == m.expect.effort[i] && out.kp_scale[i] == m.expect.kp_scale[i] &&
            out.kd_scale[i] == m.expect.kd_scale[i])) {
        violation(
          "joint_commands_follow_reference",
          "%s: position %.17g (reference %.17g) velocity %.17g (%.17g) effort %.17g (%.17g) kp "
          "%.17g (%.17g) kd %.17g (%.17g)",
          kMotorNames[i], out.position[i], m.expect.position[i], out.velocity[i],
          m.expect.velocity[i], out.effort[i], m.expect.effort[i], out.kp_scale[i],
          m.expect.kp_scale[i], out.kd_scale[i], m.expect.kd_scale[i]);
        break;
      }
    }
  }

  void check_ik_wheels(const Cause & cause, const CoreT & core, const CommandsT & out)
  {
    if constexpr (T::kIk) {
      const ModelT & m = model_;
      const auto & held = core.twist();
      const auto & applied = core.applied_twist();
      const auto near = [](double a, double b) {
        return std::abs(a - b) <= 1e-12 * (1.0 + std::abs(b));
      };
      if (!(held.vx == m.twist[0] && held.vy == m.twist[1] && held.wz == m.twist[2] &&
            near(applied.vx, m.applied[0]) && near(applied.vy, m.applied[1]) &&
            near(applied.wz, m.applied[2]))) {
        violation(
          "wheel_rates_follow_twist",
          "held twist %.17g %.17g %.17g (model %.17g %.17g %.17g), applied %.17g %.17g %.17g "
          "(model %.17g %.17g %.17g, filter %s)",
          held.vx, held.vy, held.wz, m.twist[0], m.twist[1], m.twist[2], applied.vx, applied.vy,
          applied.wz, m.applied[0], m.applied[1], m.applied[2], m.lpf_enabled() ? "on" : "off");
      }
      for (std::size_t i = 0; i < W; ++i) {
        const double e = m.expect.velocity[i];
        // motion limits: a deceleration ramps the stop down (the model's applied twist says)
        const bool ramping = m.applied != std::array<double, 3>{};
        if (cause.stale_twist && !m.lpf_enabled() && !ramping && out.velocity[i] != 0.0) {
          violation(
            "stale_twist_stops_wheels", "%s: velocity %.17g without a fresh twist", kMotorNames[i],
            out.velocity[i]);
        } else if (!(std::abs(out.velocity[i] - e) <= 1e-9 * (1.0 + std::abs(e)))) {
          violation(
            "wheel_rates_follow_twist", "%s: velocity %.17g, IK of the applied twist %.17g",
            kMotorNames[i], out.velocity[i], e);
        }
        if (!(out.kp_scale[i] == 0.0 && out.kd_scale[i] == 1.0 && out.effort[i] == 0.0 &&
              out.position[i] == m.position[i])) {
          violation(
            "wheel_velocity_mode", "%s: position %.17g (measured %.17g) kp %.17g kd %.17g",
            kMotorNames[i], out.position[i], m.position[i], out.kp_scale[i], out.kd_scale[i]);
        }
      }
    } else {
      (void)cause;
      (void)core;
      (void)out;
    }
  }

  // ---- the diagram
  bool deadline_allows_stop(const InputsT & in, const CoreT & core) const
  {
    if constexpr (T::kIk) {
      return in.deadline_misses > 0U && core.wheel_mode() == WheelMode::kIk &&
             core.config().params.on_stream_loss == StreamLoss::kInactive &&
             core.counters().consecutive_deadline_misses >=
               core.config().params.deadline_misses_to_inactive;
    } else {
      (void)in;
      (void)core;
      return false;
    }
  }

  void check_diagram(const Before & b, const Cause & cause, const InputsT & in, const CoreT & core)
  {
    const ModelT & m = model_;
    const Mode mode = core.mode();
    const SafetyState safety = shown(core);
    const bool emergency = (in.requests & kRequestEmergency) != 0U;
    bool posture_bit = false;
    for (std::size_t i = 0; i < P; ++i) {
      posture_bit = posture_bit || (in.requests & posture_request(i)) != 0U;
    }
    if (b.mode != mode) {
      bool allowed = false;
      if (b.mode == Mode::kInactive && mode == Mode::kActive) {
        allowed = (in.requests & kRequestActivate) != 0U && !emergency;
      } else if (mode == Mode::kTransition) {
        allowed = posture_bit && !emergency;
      } else if (b.mode == Mode::kTransition && mode == Mode::kActive) {
        allowed = cause.transition_done;  // the model: the stretched trajectory time elapsed
      } else if (b.mode == Mode::kActive && mode == Mode::kInactive) {
        allowed = emergency || deadline_allows_stop(in, core) || cause.ramp_ended ||
                  safety == SafetyState::kCritical;
      } else if (b.mode == Mode::kTransition && mode == Mode::kInactive) {
        allowed = emergency || safety == SafetyState::kCritical;
      }
      if (!allowed) {
        violation(
          "transition_diagram", "%s -> %s with requests 0x%08" PRIx32 ", safety %s%s",
          name_of(b.mode), name_of(mode), in.requests, name_of(safety),
          extra_text(in, core).c_str());
      }
    }
    if (mode != m.mode) {
      violation(
        "model_mode", "core %s, model %s (was %s, requests 0x%08" PRIx32 ", safety %s%s)",
        name_of(mode), name_of(m.mode), name_of(b.mode), in.requests, name_of(safety),
        extra_text(in, core).c_str());
    }
    if constexpr (T::kWheelModes) {
      if (core.wheel_mode() != m.wheel_mode) {
        violation(
          "model_wheel_mode", "core %s, model %s (requests 0x%08" PRIx32 ")",
          name_of(core.wheel_mode()), name_of(m.wheel_mode), in.requests);
      }
    }
    if constexpr (T::kSafety) {
      if (safety != m.shown) {
        violation(
          "model_safety_state",
          "core %s, model %s (was %s; max temperature %.17g, min voltage %.17g, samples %" PRId64
          ", heartbeat %s)",
          name_of(safety), name_of(m.shown), name_of(b.shown), m.max_temperature, m.min_voltage,
          m.samples, m.heartbeat_received ? "received" : "never");
      }
      if (safety == SafetyState::kCritical && mode != Mode::kInactive) {
        violation("critical_forces_inactive", "CRITICAL in %s", name_of(mode));
      }
      if (
        (safety == SafetyState::kDamping || safety == SafetyState::kStopped) &&
        mode != Mode::kInactive) {
        violation("safety_keeps_inactive", "%s in %s", name_of(safety), name_of(mode));
      }
      if (b.mode == Mode::kInactive && mode == Mode::kActive && safety != SafetyState::kNormal) {
        violation("activation_only_from_normal", "INACTIVE -> ACTIVE in %s", name_of(safety));
      }
      if (
        b.mode != Mode::kTransition && mode == Mode::kTransition &&
        safety != SafetyState::kNormal && safety != SafetyState::kWarning) {
        violation(
          "postures_refused_by_safety", "%s -> TRANSITION in %s", name_of(b.mode), name_of(safety));
      }
    }
  }

  // ---- parameters: a new Config applies at once, except while a trajectory runs
  void check_config(const CoreT & core)
  {
    const auto & a = core.config();
    const auto & e = model_.config;
    bool ok = a.input_period == e.input_period &&
              a.params.deadline_misses_to_inactive == e.params.deadline_misses_to_inactive &&
              a.params.on_stream_loss == e.params.on_stream_loss &&
              a.params.input_frequency == e.params.input_frequency;
    if constexpr (T::kIk) {
      ok = ok && a.params.lpf_enabled == e.params.lpf_enabled &&
           a.params.lpf_cutoff_freq == e.params.lpf_cutoff_freq &&
           a.params.twist_limit_x == e.params.twist_limit_x;
    }
    if constexpr (features::kWheels) {
      ok = ok && a.params.wheels_reference_timeout == e.params.wheels_reference_timeout;
    }
    if constexpr (T::kSafety) {
      ok = ok && a.params.safety.enabled == e.params.safety.enabled &&
           a.params.safety.ema_window_samples == e.params.safety.ema_window_samples &&
           a.params.safety.damping_duration == e.params.safety.damping_duration;
    }
    if constexpr (T::kPostures) {
      ok = ok && a.params.postures[0].duration[0] == e.params.postures[0].duration[0];
    }
    if (!ok) {
      violation(
        "config_applied_outside_motion", "core input_period %.17g, model %.17g (mode %s)",
        a.input_period, e.input_period, name_of(core.mode()));
    }
  }

  /// The posture-kinematics counters (0 for a core without them).
  template <class K>
  static std::uint64_t posture_counter(const K & k, int which)
  {
    if constexpr (T::kPostureKinematics) {
      return which == 0 ? k.posture_evaluations : which == 1 ? k.posture_fallbacks : k.ill_conditioned_cycles;
    } else {
      (void)k;
      (void)which;
      return 0;
    }
  }

  void check_counters(const CoreT & core)
  {
    const auto & k = core.counters();
    const ModelT & m = model_;
    const std::array<std::pair<const char *, std::array<std::uint64_t, 2>>, 13> pairs{{
      {"rejected_twists", {{k.rejected_twists, m.rejected_twists}}},
      {"deadline_misses", {{k.deadline_misses, m.total_misses}}},
      {"consecutive_deadline_misses", {{k.consecutive_deadline_misses, m.consecutive_misses}}},
      {"stale_cycles", {{k.stale_cycles, m.stale_cycles}}},
      {"stream_losses", {{k.stream_losses, m.stream_losses}}},
      {"wheel_command_timeouts", {{k.wheel_command_timeouts, m.wheel_command_timeouts}}},
      {"reference_timeouts", {{k.reference_timeouts, m.reference_timeouts}}},
      {"transitions", {{k.transitions, m.transitions}}},
      {"safety_trips", {{k.safety_trips, m.safety_trips}}},
      {"invalid_state_values", {{k.invalid_state_values, m.invalid_values}}},
      {"posture_evaluations", {{posture_counter(k, 0), m.posture_evaluations}}},
      {"posture_fallbacks", {{posture_counter(k, 1), m.posture_fallbacks}}},
      {"ill_conditioned_cycles", {{posture_counter(k, 2), m.ill_conditioned_cycles}}},
    }};
    for (const auto & [name, v] : pairs) {
      if (v[0] != v[1]) {
        violation("counters", "%s: core %" PRIu64 ", model %" PRIu64, name, v[0], v[1]);
      }
    }
  }

  // -------------------------------------------------------------------------------------------
  void count(const Before & b, const Cause & cause, const CoreT & core)
  {
    Stats & s = stats_;
    const Mode mode = core.mode();
    ++s.cycles_in[index_of(mode)];
    ++s.transitions[index_of(b.mode)][index_of(mode)];
    const SafetyState safety = shown(core);
    ++s.safety_cycles[index_of(safety)];
    ++s.safety_edges[index_of(b.shown)][index_of(safety)];
    if constexpr (T::kWheelModes) {
      ++s.wheel_switches[index_of(b.wheel_mode)][index_of(core.wheel_mode())];
      s.wheel_cycles[index_of(core.wheel_mode())] += mode == Mode::kActive ? 1U : 0U;
    }
    if (cause.emergency) {
      ++s.emergencies;
      s.emergency_in_transition += b.mode == Mode::kTransition ? 1U : 0U;
    }
    s.emergency_aborts += cause.emergency_abort ? 1U : 0U;
    s.deadline_stops += cause.deadline ? 1U : 0U;
    s.stream_stops += cause.stream_stop ? 1U : 0U;
    s.critical_stops += cause.critical && b.mode != Mode::kInactive ? 1U : 0U;
    if (cause.posture < P) {
      ++s.postures_started;
      s.postures_stretched += model_.transition.stretched() ? 1U : 0U;
    }
    s.postures_completed += cause.transition_done ? 1U : 0U;
    if (cause.strategy_done) {
      ++s.strategies_done[model_.strategy == CriticalStrategy::kDefaultConfig ? 1 : 0];
    }
    if (cause.critical) {
      s.critical_temperature += cause.critical_temperature ? 1U : 0U;
      s.critical_voltage += cause.critical_voltage ? 1U : 0U;
      s.critical_heartbeat += cause.critical_heartbeat ? 1U : 0U;
      s.strategies_done[2] += model_.writer == Writer::kReleased ? 1U : 0U;  // stop, or no joints
    }
    s.recovered += cause.recovered ? 1U : 0U;
    s.safety_switched_off += cause.safety_switched_off ? 1U : 0U;
    s.stale_twist += cause.stale_twist ? 1U : 0U;
    s.stale_wheel_command += cause.stale_wheel_command ? 1U : 0U;
    s.stale_reference += cause.stale_reference ? 1U : 0U;
    s.filter_steps += cause.filter_stepped ? 1U : 0U;
    s.configs_deferred += cause.config_deferred ? 1U : 0U;
    s.posture_evaluations += cause.posture_evaluated ? 1U : 0U;
    s.posture_fallbacks += cause.posture_fallback ? 1U : 0U;
    s.ill_conditioned += cause.ill_conditioned ? 1U : 0U;
  }

  // -------------------------------------------------------------------------------------------
  // Reporting.
  std::string extra_text(const InputsT & in, const CoreT & core) const
  {
    char b[256];
    b[0] = '\0';
    if constexpr (T::kIk) {
      std::snprintf(
        b, sizeof b,
        ", wheel mode %s, deadline_misses %" PRIu32 " (consecutive %" PRIu32 ", model %" PRIu64
        ", threshold %" PRIu32 ")",
        name_of(core.wheel_mode()), static_cast<std::uint32_t>(in.deadline_misses),
        core.counters().consecutive_deadline_misses, model_.consecutive_misses,
        core.config().params.deadline_misses_to_inactive);
    } else {
      (void)in;
      (void)core;
    }
    return b;
  }

  [[gnu::format(printf, 3, 4)]] void violation(const char * name, const char * format, ...)
  {
    char detail[1024];
    std::va_list args;
    va_start(args, format);
    std::vsnprintf(detail, sizeof detail, format, args);
    va_end(args);
    failures_.push_back(std::string(name) + ": " + detail);
  }

  void report_failure()
  {
    if (stats_.failed_sequences < opt_.max_failures) {
      for (const std::string & f : failures_) {
        std::printf(
          "FAIL robot=%s seed=%" PRIu64 " sequence=%" PRIu64 " cycle=%" PRIu64 " invariant=%s\n",
          MULINEX_ROBOT, opt_.seed, index_, cycle_, f.c_str());
      }
      std::printf(
        "  replay: core_properties_%s --seed %" PRIu64 " --first %" PRIu64
        " --sequences 1 --trace\n",
        MULINEX_ROBOT, opt_.seed, index_);
      std::fflush(stdout);
    }
    failures_.clear();
  }

  void trace(
    double now, const StateT & state, const InputsT & in, const CoreT & core,
    const CommandsT & out) const
  {
    std::printf(
      "cycle %" PRIu64 " t=%.17g requests=0x%08" PRIx32
      " config=%s mode=%s (model %s) safety=%s "
      "(model %s, writer %d)\n",
      cycle_, now, in.requests, in.config != nullptr ? "new" : "-", name_of(core.mode()),
      name_of(model_.mode), name_of(shown(core)), name_of(model_.shown),
      static_cast<int>(model_.writer));
    trace_inputs(in, core);
    for (std::size_t i = 0; i < M; ++i) {
      std::printf(
        "  %-24s measured %.9g -> pos %.9g vel %.9g eff %.6g kp %.3g kd %.3g%s\n", kMotorNames[i],
        state.position[i], out.position[i], out.velocity[i], out.effort[i], out.kp_scale[i],
        out.kd_scale[i], extra_state(state, i).c_str());
    }
  }

  static std::string extra_state(const StateT & state, std::size_t i)
  {
    if constexpr (T::kTemperature) {
      char b[64];
      std::snprintf(b, sizeof b, " temp %.6g", state.temperature[i]);
      return b;
    } else {
      (void)state;
      (void)i;
      return "";
    }
  }

  void trace_inputs(const InputsT & in, const CoreT & core) const
  {
    if constexpr (T::kIk) {
      if (in.has_twist) {
        std::printf("  twist %.17g %.17g %.17g\n", in.twist.vx, in.twist.vy, in.twist.wz);
      }
      if (in.deadline_misses > 0U) {
        std::printf(
          "  deadline_misses %" PRIu32 "\n", static_cast<std::uint32_t>(in.deadline_misses));
      }
      std::printf("  wheel mode %s\n", name_of(core.wheel_mode()));
    }
    if constexpr (T::kJoints) {
      if (in.reference != nullptr) {
        std::printf(
          "  reference sequence %" PRIu64 "\n", static_cast<std::uint64_t>(in.reference->sequence));
      }
    }
    if constexpr (T::kWheelCommands) {
      if (in.wheel_command != nullptr) {
        std::printf(
          "  wheel command sequence %" PRIu64 "\n",
          static_cast<std::uint64_t>(in.wheel_command->sequence));
      }
    }
    if constexpr (T::kHeartbeat) {
      if (in.heartbeats > 0U) {
        std::printf("  heartbeats %" PRIu32 "\n", static_cast<std::uint32_t>(in.heartbeats));
      }
    }
    if constexpr (T::kSafety) {
      std::printf(
        "  safety max temperature %.9g min voltage %.9g (model samples %" PRId64 ")\n",
        model_.max_temperature, model_.min_voltage, model_.samples);
    }
    (void)in;
    (void)core;
  }

  void print_stats() const
  {
    const Stats & s = stats_;
    const Drawn & d = events_.drawn;
    std::printf(
      "PROPERTIES robot=%s seed=%" PRIu64 " sequences=%" PRIu64 " cycles=%" PRIu64
      " failed_sequences=%" PRIu64 "\n",
      MULINEX_ROBOT, opt_.seed, s.sequences, s.cycles, s.failed_sequences);
    std::printf(
      "  cycles in INACTIVE %" PRIu64 " ACTIVE %" PRIu64 " TRANSITION %" PRIu64
      "; ACTIVE with wheels ik %" PRIu64 " direct %" PRIu64 "\n",
      s.cycles_in[0], s.cycles_in[1], s.cycles_in[2], s.wheel_cycles[0], s.wheel_cycles[1]);
    std::printf("  transitions");
    for (std::size_t a = 0; a < 3; ++a) {
      for (std::size_t b = 0; b < 3; ++b) {
        if (a != b) {
          std::printf(" %s->%s=%" PRIu64, kModeLetters[a], kModeLetters[b], s.transitions[a][b]);
        }
      }
    }
    std::printf(
      "\n  wheel_modes ik->direct=%" PRIu64 " direct->ik=%" PRIu64 "\n", s.wheel_switches[0][1],
      s.wheel_switches[1][0]);
    std::printf("  safety");
    for (std::size_t a = 0; a < 5; ++a) {
      for (std::size_t b = 0; b < 5; ++b) {
        if (a != b) {
          std::printf(
            " %s->%s=%" PRIu64, kSafetyLetters[a], kSafetyLetters[b], s.safety_edges[a][b]);
        }
      }
    }
    std::printf(
      "\n  safety_cycles NORMAL %" PRIu64 " WARNING %" PRIu64 " CRITICAL %" PRIu64
      " DAMPING %" PRIu64 " STOPPED %" PRIu64 "\n",
      s.safety_cycles[0], s.safety_cycles[1], s.safety_cycles[2], s.safety_cycles[3],
      s.safety_cycles[4]);
    std::printf(
      "  causes emergencies %" PRIu64 " emergency_in_transition %" PRIu64
      " emergency_aborts %" PRIu64 " deadline_stops %" PRIu64 " stream_stops %" PRIu64
      " critical_stops %" PRIu64
      " postures_started %" PRIu64 " postures_completed %" PRIu64 " postures_stretched %" PRIu64
      "\n",
      s.emergencies, s.emergency_in_transition, s.emergency_aborts, s.deadline_stops,
      s.stream_stops, s.critical_stops, s.postures_started, s.postures_completed, s.postures_stretched);
    std::printf(
      "  mirror sequences %" PRIu64 " cycles %" PRIu64 " largest_position_error %.3g"
      " largest_yaw_error %.3g\n",
      s.mirror_sequences, s.mirror_cycles, s.mirror_position_error, s.mirror_yaw_error);
    std::printf(
      "  safety_causes critical_temperature %" PRIu64 " critical_voltage %" PRIu64
      " critical_heartbeat %" PRIu64 " strategy_damping_done %" PRIu64
      " strategy_default_config_done %" PRIu64 " critical_released %" PRIu64 " recovered %" PRIu64
      " switched_off %" PRIu64 "\n",
      s.critical_temperature, s.critical_voltage, s.critical_heartbeat, s.strategies_done[0],
      s.strategies_done[1], s.strategies_done[2], s.recovered, s.safety_switched_off);
    std::printf(
      "  timeouts stale_twist_cycles %" PRIu64 " stale_wheel_command_cycles %" PRIu64
      " stale_reference_cycles %" PRIu64 " filter_steps %" PRIu64 "\n",
      s.stale_twist, s.stale_wheel_command, s.stale_reference, s.filter_steps);
    if constexpr (T::kPostureKinematics) {
      std::printf("  posture evaluations %" PRIu64 " fallbacks %" PRIu64 " ill_conditioned %" PRIu64
                  "\n",
                  s.posture_evaluations, s.posture_fallbacks, s.ill_conditioned);
    }
    std::printf(
      "  inputs requests %" PRIu64 " twists %" PRIu64 " references_merged %" PRIu64
      " wheel_commands_merged %" PRIu64 " unknown_names %" PRIu64 " configs %" PRIu64
      " (deferred cycles %" PRIu64 ") heartbeats %" PRIu64 " heartbeat_gaps %" PRIu64
      " bad_measurements %" PRIu64 " clock_back %" PRIu64 " clock_jumps %" PRIu64 "\n",
      d.requests, d.twists, d.references_merged, d.wheel_commands_merged, d.unknown_names,
      d.configs, s.configs_deferred, d.heartbeats, d.heartbeat_gaps, d.bad_measurements,
      d.clock_back, d.clock_jump);
  }

  Options opt_;
  Stats stats_{};
  Events<T> events_{};
  ModelT model_{};
  std::vector<std::string> failures_;
  bool merge_failed_ = false;
  std::uint64_t index_ = 0;
  std::uint64_t cycle_ = 0;
};

}  // namespace MULINEX_NAMESPACE::core::props

namespace
{
bool parse_u64(const char * s, std::uint64_t & out)
{
  if (s == nullptr || *s == '\0') {
    return false;
  }
  char * end = nullptr;
  const unsigned long long v = std::strtoull(s, &end, 0);
  if (*end != '\0') {
    return false;
  }
  out = static_cast<std::uint64_t>(v);
  return true;
}

int usage(const char * argv0)
{
  std::fprintf(
    stderr,
    "usage: %s [--seed N] [--sequences N] [--first K] [--max-failures N] [--trace]\n"
    "  (defaults: seed from MULINEX_PROPERTY_SEED or 1, 25000 sequences)\n",
    argv0);
  return 2;
}
}  // namespace

int main(int argc, char ** argv)
{
  namespace props = MULINEX_NAMESPACE::core::props;
  namespace c = MULINEX_NAMESPACE::core;
  props::Options o;
  if (
    const char * env = std::getenv("MULINEX_PROPERTY_SEED");
    env != nullptr && !parse_u64(env, o.seed)) {
    return usage(argv[0]);
  }
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const char * v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (a == "--trace") {
      o.trace = true;
    } else if (a == "--seed" && parse_u64(v, o.seed)) {
      ++i;
    } else if (a == "--sequences" && parse_u64(v, o.sequences)) {
      ++i;
    } else if (a == "--first" && parse_u64(v, o.first)) {
      ++i;
    } else if (a == "--max-failures" && parse_u64(v, o.max_failures) && o.max_failures > 0) {
      ++i;
    } else {
      return usage(argv[0]);
    }
  }
  std::printf(
    "core_properties robot=%s seed=%" PRIu64 " first=%" PRIu64 " sequences=%" PRIu64 "\n",
    MULINEX_ROBOT, o.seed, o.first, o.sequences);
  using T = props::Types<c::Core, c::Config, c::Params, c::State, c::Inputs, c::Commands>;
  props::Harness<T> h(o);
  return h.run();
}
