// Property test of one generated controller core (<robot>_controller/core.hpp).
//
// One generic harness, compiled once per robot (tests/cpp/properties/CMakeLists.txt passes
// MULINEX_NAMESPACE, MULINEX_CORE_HEADER and MULINEX_ROBOT). It draws seeded random event
// sequences (service requests alone and combined, twists with NaN/Inf/huge values, named joint
// references merged with core::merge_reference, deadline misses, clock jumps, stale commands,
// measurements at/beyond the URDF limits and non-finite, new Config objects), runs them through
// Core::update() and checks the invariants below after EVERY cycle, against an independent model
// of the INACTIVE/ACTIVE/HOMING diagram kept here. Invariants (the names failures print):
//
//   inactive_released        INACTIVE => every motor: velocity 0, kp_scale 0, kd_scale 1 (position
//                            and effort 0)
//   emergency_stops          an emergency request => INACTIVE after that same update(), any state
//   finite_commands          position, velocity, effort, kp/kd scales (and sim_effort) finite
//   wheel_rate_bound         |wheel rate_i| <= sum_j |ik[i][j]| * twist_limit_j (+1e-9)
//   joint_position_limits    joint position commands within [kLowerLimit, kUpperLimit]
//   joint_velocity_limits    |joint velocity command| <= kVelocityLimit (every mode)
//   joint_effort_limits      |joint effort| (and |sim_effort|) <= kEffortLimit
//   gain_scales_range        kp_scale and kd_scale in [0, 1]
//   homing_ends_at_qf        leaving HOMING for ACTIVE: joint positions == homing_qf exactly
//   homing_starts_at_measured, homing_between_targets, homing_gains, homing_wheels_locked
//   transition_diagram       INACTIVE->ACTIVE only on activate; ->HOMING only on homing (from
//                            INACTIVE or ACTIVE); HOMING->ACTIVE only when the trajectory time has
//                            elapsed; ACTIVE->INACTIVE only on emergency or >= N consecutive
//                            deadline misses; HOMING->INACTIVE only on emergency
//   model_mode               the mode equals the model's, every cycle
//   wheel_rates_follow_twist, stale_twist_stops_wheels, wheel_velocity_mode (ACTIVE wheels)
//   joint_commands_follow_reference (ACTIVE joints = the clamped merged references)
//   config_applied_outside_homing, counters, merge_reference
//
//   core_properties_<robot> [--seed N] [--sequences N] [--first K] [--trace]
//                           [--max-failures N] [--explore BUG]...
//
// Sequence k of seed S is reproducible on its own: `--seed S --first k --sequences 1 --trace`.
// On failure it prints the invariant, the seed, the sequence index and the cycle, and exits 1.
// --explore BUG also draws the inputs of a known core bug (see tests/properties/README.md).
#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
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

/// An "interesting" double: mostly in [-scale, scale], sometimes at +-scale exactly, zero,
/// negative zero, huge, the largest double, subnormal, NaN or +-infinity.
double wild(Rng & r, double scale)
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

bool same(double a, double b)
{
  return a == b || (std::isnan(a) && std::isnan(b));
}

// ---------------------------------------------------------------------------------------------
struct Options
{
  std::uint64_t seed = 1;
  std::uint64_t sequences = 25000;
  std::uint64_t first = 0;
  std::uint64_t max_failures = 10;
  bool trace = false;
  // Inputs that once exposed core bugs (now fixed); drawn in every run.
  bool explore_homing_velocity = true;    // short homing phases: refused by make_config
  bool explore_twist_limits = true;       // wheel bound against the limits of the CURRENT config
  bool explore_deadline_overflow = true;  // deadline miss counts near 2^32
};

struct Stats
{
  std::uint64_t sequences = 0;
  std::uint64_t cycles = 0;
  std::uint64_t failed_sequences = 0;
  std::uint64_t cycles_in[3] = {0, 0, 0};
  std::uint64_t transitions[3][3] = {};
  std::uint64_t emergencies = 0;
  std::uint64_t emergency_in_homing = 0;
  std::uint64_t deadline_stops = 0;
  std::uint64_t homing_completed = 0;
  std::uint64_t stale_active_cycles = 0;
  std::uint64_t twists = 0;
  std::uint64_t rejected_twists = 0;
  std::uint64_t references_merged = 0;
  std::uint64_t unknown_names = 0;
  std::uint64_t configs = 0;
  std::uint64_t configs_deferred = 0;
  std::uint64_t bad_measurements = 0;
  std::uint64_t clock_back = 0;
  std::uint64_t clock_jump = 0;
};

std::size_t index_of(Mode m)
{
  return static_cast<std::size_t>(m) > 2U ? 0U : static_cast<std::size_t>(m);
}

template <class CoreT, class ConfigT, class ParamsT, class StateT, class InputsT, class CommandsT>
class Harness
{
  static constexpr bool kIk = HasTwist<InputsT>::value;
  static constexpr bool kJoints = HasReference<InputsT>::value;
  static constexpr bool kHoming = HasHoming<ParamsT>::value;
  static constexpr bool kSim = HasSimEffort<CommandsT>::value;
  static constexpr std::size_t W = kNumWheels;
  static constexpr std::size_t J = kNumJoints;
  static constexpr std::size_t M = kNumMotors;
  using RefT = typename ReferenceOf<InputsT>::type;
  static_assert(kJoints == (J > 0), "joint references exist iff the robot has joints");
  static_assert(W + J == M, "motors are wheels then joints");

  /// The independent model: what the diagram and the documented command semantics say.
  struct Model
  {
    Mode mode = Mode::kInactive;
    ConfigT config{};
    bool has_pending = false;
    ConfigT pending{};
    std::uint64_t consecutive_misses = 0;  // since the last valid twist or activation (exact)
    std::uint64_t total_misses = 0;
    std::uint64_t rejected_twists = 0;
    std::uint64_t stale_cycles = 0;
    std::uint64_t invalid_values = 0;
    double last_twist_time = -kInf;
    bool stale = false;                    // this cycle, in ACTIVE
    std::array<double, 3> twist{};         // held (clamped) twist
    std::array<double, 3> twist_limits{};  // limits of the config that accepted it
    double homing_start = 0.0;
    double homing_total = 0.0;
    std::array<double, M> last_position{};
    std::array<double, M> last_velocity{};
    std::array<double, J> homing_from{};
    std::array<double, W> wheel_lock{};
    std::array<double, J> ref_position{};
    std::array<double, J> ref_velocity{};
    std::array<double, J> ref_effort{};
    std::array<double, J> ref_kp{};
    std::array<double, J> ref_kd{};
    std::uint64_t applied_reference = 0;
  };

  /// What happened in one cycle, for the transition rules.
  struct Cause
  {
    bool emergency = false;
    bool activate = false;
    bool homing = false;
    bool deadline = false;  // consecutive misses reached the threshold while ACTIVE
    bool homing_done = false;
    bool config_applied = false;
  };

public:
  explicit Harness(const Options & o) : opt_(o) {}

  int run()
  {
    const std::uint64_t robot = fnv1a(MULINEX_ROBOT);
    for (std::uint64_t k = opt_.first; k < opt_.first + opt_.sequences; ++k) {
      if (!run_sequence(k, mix(mix(opt_.seed, robot), k))) {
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
  // Random parameters: valid for make_config (others are drawn, refused and dropped).
  ParamsT random_params(Rng & r) const
  {
    ParamsT p{};
    p.input_frequency = r.pick(std::array<double, 6>{{100.0, 100.0, 50.0, 500.0, 1.0, 1000.0}});
    if (r.chance(0.5)) {
      p.input_frequency = r.uniform(0.5, 2000.0);
    }
    p.deadline_misses_to_inactive = static_cast<std::uint32_t>(
      r.pick(std::array<std::uint32_t, 6>{{1U, 2U, 3U, 10U, 25U, 1000U}}));
    if (r.chance(0.3)) {
      p.deadline_misses_to_inactive = static_cast<std::uint32_t>(1 + r.below(60));
    }
    randomize_optional(p, r);
    return p;
  }

  template <class P>
  void randomize_optional(P & p, Rng & r) const
  {
    if constexpr (kIk) {
      p.wheel_rad = r.uniform(0.01, 0.4);
      const auto draw_limit = [&r](double d) {
        const std::uint64_t k = r.below(10);
        return k == 0 ? 0.0 : (k == 1 ? d : r.uniform(0.01, 8.0));
      };
      p.twist_limit_x = draw_limit(p.twist_limit_x);
      if constexpr (HasMecanum<P>::value) {
        p.twist_limit_y = draw_limit(p.twist_limit_y);
      } else if (r.chance(0.2)) {
        p.twist_limit_y = r.uniform(0.0, 3.0);  // differential: vy has no effect on the wheels
      }
      p.twist_limit_z = draw_limit(p.twist_limit_z);
    }
    if constexpr (HasMecanum<P>::value) {
      p.driveshaft_x = r.uniform(0.02, 1.5);
      p.driveshaft_y = r.uniform(0.02, 1.5);
      p.mecanum_angle = r.chance(0.6) ? 135.0 : r.uniform(10.0, 170.0);
    }
    if constexpr (HasTrackWidth<P>::value) {
      p.track_width = r.uniform(0.05, 3.0);
    }
    if constexpr (HasSimGains<P>::value) {
      p.sim_kp = r.chance(0.1) ? 0.0 : r.uniform(0.0, 500.0);
      p.sim_kd = r.chance(0.1) ? 0.0 : r.uniform(0.0, 50.0);
    }
    if constexpr (HasHoming<P>::value) {
      p.homing_phase_count = r.chance(0.5) ? 1U : 2U;
      // Shortest phase whose quintic peak rate 1.875 * range / T stays within every joint's
      // URDF velocity limit (the core does not clamp the homing rate: see --explore).
      double shortest = 0.0;
      for (std::size_t j = 0; j < J; ++j) {
        shortest =
          std::max(shortest, 1.875 * (kUpperLimit[j] - kLowerLimit[j]) / kVelocityLimit[j]);
      }
      for (std::size_t i = 0; i < 2; ++i) {
        const std::uint64_t k = r.below(10);
        double t =
          k < 3 ? r.uniform(0.001, 0.05) : (k < 7 ? r.uniform(0.05, 1.0) : r.uniform(1.0, 6.0));
        if (!opt_.explore_homing_velocity) {
          t = std::max(t, shortest * 1.000001);
        }
        p.homing_phases[i] = t;
      }
      for (std::size_t j = 0; j < J; ++j) {
        const auto target = [&r, j]() {
          const std::uint64_t k = r.below(10);
          return k == 0 ? kLowerLimit[j]
                        : (k == 1 ? kUpperLimit[j] : r.uniform(kLowerLimit[j], kUpperLimit[j]));
        };
        p.homing_qm[j] = target();
        p.homing_qf[j] = target();
      }
    }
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

  // -------------------------------------------------------------------------------------------
  bool run_sequence(std::uint64_t index, std::uint64_t seed)
  {
    Rng r(seed);
    index_ = index;
    // Per-sequence profile: how often each kind of event happens.
    const std::uint64_t cycles = 20 + r.below(181);
    const double base_dt =
      r.pick(std::array<double, 7>{{kControlPeriod, kControlPeriod, 0.01, 0.01, 0.05, 0.25, 1.0}});
    const double p_request = r.pick(std::array<double, 4>{{0.01, 0.04, 0.1, 0.3}});
    const double p_twist = r.pick(std::array<double, 5>{{0.0, 0.02, 0.3, 0.9, 1.0}});
    const double p_miss = r.pick(std::array<double, 4>{{0.0, 0.0, 0.05, 0.3}});
    const double p_reference = r.pick(std::array<double, 4>{{0.0, 0.05, 0.3, 0.8}});
    const double p_config = r.pick(std::array<double, 4>{{0.0, 0.0, 0.01, 0.08}});
    const double p_clock = r.pick(std::array<double, 3>{{0.0, 0.01, 0.08}});
    const double p_bad = r.pick(std::array<double, 3>{{0.0, 0.01, 0.1}});
    const double p_follow = r.uniform();  // measured positions track the commands

    ConfigT config = CoreT::default_config();
    if (r.chance(0.5)) {
      random_config(r, config);
    }
    double now = r.pick(std::array<double, 4>{{0.0, 0.0, 12.5, 1.7e9}});
    StateT state{};
    for (std::size_t i = 0; i < M; ++i) {
      state.position[i] =
        i < W ? r.uniform(-100.0, 100.0) : r.uniform(joint_lo(i) - 0.3, joint_hi(i) + 0.3);
    }
    if (r.chance(0.1)) {
      state.position[static_cast<std::size_t>(r.below(M))] = kNaN;
    }
    CoreT core(config);
    core.reset(now, state);
    model_ = Model{};
    model_.config = config;
    sanitize_model(state, /*count=*/false);
    hold_measured_model();
    RefT pending{};
    std::uint64_t passed_sequence = 0;  // adapter: the last reference sequence handed to update()
    CommandsT out{};

    for (std::uint64_t c = 0; c < cycles; ++c) {
      cycle_ = c;
      // ---- time
      double dt = base_dt;
      if (r.chance(p_clock)) {
        const std::uint64_t k = r.below(5);
        if (k == 0) {
          dt = 0.0;
        } else if (k == 1) {
          dt = -r.uniform(0.0, 5.0 * base_dt);
          ++stats_.clock_back;
        } else if (k == 2) {
          dt = -r.uniform(1.0, 1.0e6);
          ++stats_.clock_back;
        } else if (k == 3) {
          dt = r.uniform(5.0, 1.0e6);
          ++stats_.clock_jump;
        } else {
          dt = r.uniform(0.0, 20.0 * base_dt);
        }
      }
      now += dt;

      // ---- measurements
      for (std::size_t i = 0; i < M; ++i) {
        double & q = state.position[i];
        if (!std::isfinite(q) || std::abs(q) > 1e30) {
          q = i < W ? 0.0 : 0.5 * (joint_lo(i) + joint_hi(i));
        }
        if (
          r.chance(p_follow) && model_.mode != Mode::kInactive && std::isfinite(out.position[i])) {
          q = out.position[i] + r.uniform(-0.01, 0.01);
        } else {
          q += r.uniform(-0.05, 0.05);
        }
        state.velocity[i] = r.uniform(-30.0, 30.0);
        state.effort[i] = r.uniform(-25.0, 25.0);
        if (r.chance(p_bad)) {
          ++stats_.bad_measurements;
          state.position[i] = bad_measurement(r, i);
        }
        if (r.chance(p_bad)) {
          state.velocity[i] = r.pick(std::array<double, 5>{{kNaN, kInf, -kInf, 1e38, -1e38}});
        }
        if (r.chance(p_bad)) {
          state.effort[i] = r.pick(std::array<double, 5>{{kNaN, kInf, -kInf, 3e38, -3e38}});
        }
      }

      // ---- inputs
      InputsT in{};
      if (c == 0 && r.chance(0.7)) {
        in.requests = kRequestActivate;
      } else if (c == 1 && kHoming && r.chance(0.4)) {
        in.requests = kRequestHoming;
      } else if (r.chance(p_request)) {
        in.requests = static_cast<std::uint8_t>(
          r.pick(std::array<std::uint8_t, 10>{{1U, 1U, 2U, 2U, 4U, 4U, 3U, 5U, 6U, 7U}}));
      }
      if (r.chance(0.002)) {
        in.requests = static_cast<std::uint8_t>(in.requests | 0xF8U);  // unknown bits: ignored
      }
      ConfigT new_config{};
      if (r.chance(p_config) && random_config(r, new_config)) {
        in.config = &new_config;
        ++stats_.configs;
      }
      if constexpr (kIk) {
        if (r.chance(p_twist)) {
          in.has_twist = true;
          const ParamsT & p = model_.config.params;
          in.twist.vx = wild(r, 1.5 * std::max(p.twist_limit_x, 0.1));
          in.twist.vy = wild(r, 1.5 * std::max(p.twist_limit_y, 0.1));
          in.twist.wz = wild(r, 1.5 * std::max(p.twist_limit_z, 0.1));
          ++stats_.twists;
        }
        if (r.chance(p_miss)) {
          const std::uint64_t k = r.below(20);
          const std::uint32_t threshold = model_.config.params.deadline_misses_to_inactive;
          std::uint64_t n = 1;
          if (k >= 12 && k < 17) {
            n = 1 + r.below(static_cast<std::uint64_t>(threshold) + 3);
          } else if (k >= 17) {
            n = 100 + r.below(1000000);
          }
          if (opt_.explore_deadline_overflow && r.chance(0.3)) {
            n = 0xFFFFFFFFULL - r.below(4);
          }
          in.deadline_misses = static_cast<std::uint32_t>(n);
        }
      }
      if constexpr (kJoints) {
        const std::uint64_t messages = r.chance(p_reference) ? 1 + r.below(3) : 0;
        for (std::uint64_t m = 0; m < messages; ++m) {
          if (passed_sequence == pending.sequence) {
            pending.fields.fill(0);  // the adapter drops what update() has already seen
          }
          if (!merge_and_check(r, pending)) {
            return false;
          }
        }
        if (!r.chance(0.05)) {
          in.reference = &pending;
          passed_sequence = pending.sequence;
        }
      }

      // ---- step the model, then the core
      const Mode before = model_.mode;
      const Cause cause = step_model(now, state, in);
      core.update(now, state, in, out);
      ++stats_.cycles;

      if (opt_.trace) {
        trace(now, state, in, core, out);
      }
      if (!check(before, cause, in, core, out)) {
        return false;
      }
      const Mode after = core.mode();
      ++stats_.cycles_in[index_of(after)];
      ++stats_.transitions[index_of(before)][index_of(after)];
    }
    return true;
  }

  double joint_lo(std::size_t motor) const
  {
    return motor < W ? -kInf : std::max(kLowerLimit[motor - W], -10.0);
  }
  double joint_hi(std::size_t motor) const
  {
    return motor < W ? kInf : std::min(kUpperLimit[motor - W], 10.0);
  }

  double bad_measurement(Rng & r, std::size_t i) const
  {
    const std::uint64_t k = r.below(8);
    if (i >= W) {
      const double lo = joint_lo(i);
      const double hi = joint_hi(i);
      if (k == 0) {
        return lo;  // at the limits exactly
      }
      if (k == 1) {
        return hi;
      }
      if (k == 2) {
        return lo - r.uniform(0.0, 3.0);  // beyond them
      }
      if (k == 3) {
        return hi + r.uniform(0.0, 3.0);
      }
    } else if (k < 4) {
      return r.uniform(-1e7, 1e7);  // wheels turn without limits
    }
    // moteus reports float32: the largest finite garbage is ~3.4e38
    return r.pick(std::array<double, 6>{{kNaN, kInf, -kInf, 3.4e38, -3.4e38, kNaN}});
  }

  // -------------------------------------------------------------------------------------------
  // The model of one update().
  void sanitize_model(const StateT & s, bool count)
  {
    for (std::size_t i = 0; i < M; ++i) {
      if (std::isfinite(s.position[i])) {
        model_.last_position[i] = s.position[i];
      } else if (count) {
        ++model_.invalid_values;
      }
      if (std::isfinite(s.velocity[i])) {
        model_.last_velocity[i] = s.velocity[i];
      } else if (count) {
        ++model_.invalid_values;
      }
      if (!std::isfinite(s.effort[i]) && count) {
        ++model_.invalid_values;
      }
    }
  }

  static double limit(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

  void hold_measured_model()
  {
    for (std::size_t j = 0; j < J; ++j) {
      model_.ref_position[j] = limit(model_.last_position[W + j], kLowerLimit[j], kUpperLimit[j]);
      model_.ref_velocity[j] = 0.0;
      model_.ref_effort[j] = 0.0;
      model_.ref_kp[j] = 1.0;
      model_.ref_kd[j] = 1.0;
    }
  }

  Cause step_model(double now, const StateT & state, const InputsT & in)
  {
    Model & m = model_;
    Cause cause{};
    m.stale = false;
    sanitize_model(state, true);
    if (in.config != nullptr) {
      m.pending = *in.config;
      m.has_pending = true;
    }
    if (m.has_pending) {
      if (m.mode == Mode::kHoming) {
        ++stats_.configs_deferred;
      } else {
        m.config = m.pending;
        m.has_pending = false;
        cause.config_applied = true;
        if constexpr (kIk) {  // the held twist obeys the new limits at once
          const auto & p = m.config.params;
          m.twist = {limit(m.twist[0], -p.twist_limit_x, p.twist_limit_x),
                     limit(m.twist[1], -p.twist_limit_y, p.twist_limit_y),
                     limit(m.twist[2], -p.twist_limit_z, p.twist_limit_z)};
          m.twist_limits = {p.twist_limit_x, p.twist_limit_y, p.twist_limit_z};
        }
      }
    }
    // Requests: emergency beats everything; activate acts from INACTIVE only; homing from
    // INACTIVE or ACTIVE (so activate + homing from INACTIVE ends in HOMING).
    if ((in.requests & kRequestEmergency) != 0U) {
      cause.emergency = true;
      m.mode = Mode::kInactive;
    } else {
      if ((in.requests & kRequestActivate) != 0U && m.mode == Mode::kInactive) {
        cause.activate = true;
        m.mode = Mode::kActive;
        hold_measured_model();
        m.twist = {};
        m.last_twist_time = -kInf;
        m.consecutive_misses = 0;
      }
      if (kHoming && (in.requests & kRequestHoming) != 0U && m.mode != Mode::kHoming) {
        cause.homing = true;
        start_homing_model(now);
      }
    }
    twist_model(now, in, cause);
    reference_model(in);
    if (m.mode == Mode::kActive) {
      if constexpr (kIk) {
        const double age = now - m.last_twist_time;
        // stale: older than deadline_misses_to_inactive input periods, or from the future
        const double window =
          static_cast<double>(m.config.params.deadline_misses_to_inactive) * m.config.input_period;
        m.stale = !(age >= 0.0 && age <= window);
        if (m.stale) {
          m.twist = {};
          ++m.stale_cycles;
          ++stats_.stale_active_cycles;
        }
      }
    } else if (m.mode == Mode::kHoming) {
      const double elapsed = now - m.homing_start;
      if (elapsed >= m.homing_total) {  // a clock that jumped back holds the trajectory
        cause.homing_done = true;
        m.mode = Mode::kActive;
        if constexpr (kHoming) {
          for (std::size_t j = 0; j < J; ++j) {
            m.ref_position[j] = m.config.params.homing_qf[j];
            m.ref_velocity[j] = 0.0;
            m.ref_effort[j] = 0.0;
            m.ref_kp[j] = 1.0;
            m.ref_kd[j] = 1.0;
          }
        }
        m.twist = {};
        m.last_twist_time = -kInf;
        m.consecutive_misses = 0;  // misses while homing do not count
      }
    }
    return cause;
  }

  void start_homing_model(double now)
  {
    if constexpr (kHoming) {
      Model & m = model_;
      m.mode = Mode::kHoming;
      m.homing_start = now;
      const auto & p = m.config.params;
      m.homing_total =
        p.homing_phase_count == 2U ? p.homing_phases[0] + p.homing_phases[1] : p.homing_phases[0];
      for (std::size_t j = 0; j < J; ++j) {
        m.homing_from[j] = limit(m.last_position[W + j], kLowerLimit[j], kUpperLimit[j]);
      }
      for (std::size_t i = 0; i < W; ++i) {
        m.wheel_lock[i] = m.last_position[i];
      }
    } else {
      (void)now;
    }
  }

  template <class In>
  void twist_model(double now, const In & in, Cause & cause)
  {
    if constexpr (kIk) {
      Model & m = model_;
      const auto & p = m.config.params;
      if (in.has_twist) {
        const auto & t = in.twist;
        if (std::isfinite(t.vx) && std::isfinite(t.vy) && std::isfinite(t.wz)) {
          m.twist = {
            limit(t.vx, -p.twist_limit_x, p.twist_limit_x),
            limit(t.vy, -p.twist_limit_y, p.twist_limit_y),
            limit(t.wz, -p.twist_limit_z, p.twist_limit_z)};
          m.twist_limits = {p.twist_limit_x, p.twist_limit_y, p.twist_limit_z};
          m.last_twist_time = now;
          m.consecutive_misses = 0;
        } else {
          ++m.rejected_twists;
          ++stats_.rejected_twists;
        }
      }
      if (in.deadline_misses > 0U) {
        m.total_misses += in.deadline_misses;
        // the core's counter is 32 bits and saturates
        m.consecutive_misses = std::min<std::uint64_t>(m.consecutive_misses + in.deadline_misses,
                                                       0xFFFFFFFFULL);
        if (m.mode == Mode::kActive && m.consecutive_misses >= p.deadline_misses_to_inactive) {
          cause.deadline = true;
          m.mode = Mode::kInactive;
        }
      }
    } else {
      (void)now;
      (void)in;
      (void)cause;
    }
  }

  template <class In>
  void reference_model(const In & in)
  {
    if constexpr (kJoints) {
      Model & m = model_;
      if (in.reference == nullptr || in.reference->sequence == m.applied_reference) {
        return;
      }
      m.applied_reference = in.reference->sequence;
      if (m.mode != Mode::kActive) {
        return;  // INACTIVE snaps to the measured positions on activation; HOMING owns the joints
      }
      const auto & u = *in.reference;
      for (std::size_t j = 0; j < J; ++j) {
        const unsigned f = u.fields[j];
        if ((f & kRefPosition) != 0U) {
          m.ref_position[j] = u.values.position[j];
        }
        if ((f & kRefVelocity) != 0U) {
          m.ref_velocity[j] = u.values.velocity[j];
        }
        if ((f & kRefEffort) != 0U) {
          m.ref_effort[j] = u.values.effort[j];
        }
        if ((f & kRefKpScale) != 0U) {
          m.ref_kp[j] = u.values.kp_scale[j];
        }
        if ((f & kRefKdScale) != 0U) {
          m.ref_kd[j] = u.values.kd_scale[j];
        }
      }
    } else {
      (void)in;
    }
  }

  // -------------------------------------------------------------------------------------------
  // Joint references: a random JointsCommand (names right, wrong, wheels; arrays short, long,
  // empty; values NaN/Inf/huge), merged by the core and checked against a re-implementation.
  template <class R>
  bool merge_and_check(Rng & r, R & pending)
  {
    static const std::array<const char *, 8> kWrong{
      {"", "LF_HFE ", "lf_hfe", "joint", "LF_HFE_JOINT", "RH_KFE\n", "base_link", "NaN"}};
    std::vector<std::string> names;
    const std::size_t count = static_cast<std::size_t>(r.below(J + 4));
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint64_t k = r.below(20);
      if (k < 14) {
        names.emplace_back(kMotorNames[W + static_cast<std::size_t>(r.below(J))]);
      } else if (k < 16 && W > 0) {
        names.emplace_back(
          kMotorNames[static_cast<std::size_t>(r.below(W))]);  // a wheel: unknown here
      } else if (k < 18) {
        std::string s = kMotorNames[W + static_cast<std::size_t>(r.below(J))];
        s.back() = static_cast<char>(s.back() ^ 0x20);  // one letter off
        names.push_back(s);
      } else {
        names.emplace_back(r.pick(kWrong));
      }
    }
    const auto array = [&r, count](double scale) {
      std::vector<double> a;
      const std::uint64_t k = r.below(20);
      std::size_t n = count;
      if (k < 4) {
        n = static_cast<std::size_t>(r.below(count + 1));  // shorter
      } else if (k < 6) {
        n = 0;
      } else if (k == 6) {
        n = count + 1 + static_cast<std::size_t>(r.below(3));  // longer
      }
      for (std::size_t i = 0; i < n; ++i) {
        a.push_back(wild(r, scale));
      }
      return a;
    };
    const std::vector<double> position = array(3.0);
    const std::vector<double> velocity = array(30.0);
    const std::vector<double> effort = array(30.0);
    const std::vector<double> kp = array(1.5);
    const std::vector<double> kd = array(1.5);

    R expected = pending;
    std::size_t expected_unknown = 0;
    for (std::size_t i = 0; i < names.size(); ++i) {
      std::size_t joint = J;
      for (std::size_t j = 0; j < J; ++j) {
        if (
          std::strcmp(names[i].c_str(), kMotorNames[W + j]) == 0 &&
          names[i].size() == std::strlen(kMotorNames[W + j])) {
          joint = j;
          break;
        }
      }
      if (joint == J) {
        ++expected_unknown;
        continue;
      }
      const auto take = [i, joint, &expected](
                          const std::vector<double> & a, std::array<double, J> & v, unsigned bit) {
        if (i < a.size() && std::isfinite(a[i])) {
          v[joint] = a[i];
          expected.fields[joint] = static_cast<std::uint8_t>(expected.fields[joint] | bit);
        }
      };
      take(position, expected.values.position, kRefPosition);
      take(velocity, expected.values.velocity, kRefVelocity);
      take(effort, expected.values.effort, kRefEffort);
      take(kp, expected.values.kp_scale, kRefKpScale);
      take(kd, expected.values.kd_scale, kRefKdScale);
    }
    ++expected.sequence;

    const std::size_t unknown = merge_reference(pending, names, position, velocity, effort, kp, kd);
    ++stats_.references_merged;
    stats_.unknown_names += unknown;
    bool ok = unknown == expected_unknown && pending.sequence == expected.sequence;
    for (std::size_t j = 0; j < J; ++j) {
      ok = ok && pending.fields[j] == expected.fields[j] &&
           same(pending.values.position[j], expected.values.position[j]) &&
           same(pending.values.velocity[j], expected.values.velocity[j]) &&
           same(pending.values.effort[j], expected.values.effort[j]) &&
           same(pending.values.kp_scale[j], expected.values.kp_scale[j]) &&
           same(pending.values.kd_scale[j], expected.values.kd_scale[j]);
    }
    if (!ok) {
      violation(
        "merge_reference",
        "unknown=%zu (expected %zu), sequence=%" PRIu64 " (expected %" PRIu64
        "), or a field/value differs from the named-merge semantics",
        unknown, expected_unknown, static_cast<std::uint64_t>(pending.sequence),
        static_cast<std::uint64_t>(expected.sequence));
      report_failure();
    }
    return ok;
  }

  // -------------------------------------------------------------------------------------------
  // The invariants, every cycle.
  bool check(
    Mode before, const Cause & cause, const InputsT & in, const CoreT & core, const CommandsT & out)
  {
    failures_.clear();
    const Mode mode = core.mode();
    const Model & m = model_;
    const auto & params = core.config().params;

    // INACTIVE => every motor released.
    if (mode == Mode::kInactive) {
      for (std::size_t i = 0; i < M; ++i) {
        if (!(out.velocity[i] == 0.0 && out.kp_scale[i] == 0.0 && out.kd_scale[i] == 1.0 &&
              out.position[i] == 0.0 && out.effort[i] == 0.0)) {
          violation(
            "inactive_released",
            "%s: position %.17g velocity %.17g effort %.17g kp_scale %.17g kd_scale %.17g",
            kMotorNames[i], out.position[i], out.velocity[i], out.effort[i], out.kp_scale[i],
            out.kd_scale[i]);
          break;
        }
      }
    }
    // An emergency request => INACTIVE after this very update(), from any state.
    if ((in.requests & kRequestEmergency) != 0U && mode != Mode::kInactive) {
      violation(
        "emergency_stops", "emergency request (bits 0x%02x) in %s left the core %s", in.requests,
        to_string(before), to_string(mode));
    }
    // Every command finite.
    for (std::size_t i = 0; i < M; ++i) {
      bool finite = std::isfinite(out.position[i]) && std::isfinite(out.velocity[i]) &&
                    std::isfinite(out.effort[i]) && std::isfinite(out.kp_scale[i]) &&
                    std::isfinite(out.kd_scale[i]);
      if constexpr (kSim) {
        finite = finite && std::isfinite(out.sim_effort[i]);
      }
      if (!finite) {
        violation(
          "finite_commands", "%s: position %.17g velocity %.17g effort %.17g kp %.17g kd %.17g%s",
          kMotorNames[i], out.position[i], out.velocity[i], out.effort[i], out.kp_scale[i],
          out.kd_scale[i], sim_text(out, i).c_str());
        break;
      }
    }
    // Gains in [0, 1]; joint position/velocity/effort within the URDF limits.
    for (std::size_t i = 0; i < M; ++i) {
      if (!(out.kp_scale[i] >= 0.0 && out.kp_scale[i] <= 1.0 && out.kd_scale[i] >= 0.0 &&
            out.kd_scale[i] <= 1.0)) {
        violation(
          "gain_scales_range", "%s: kp_scale %.17g kd_scale %.17g", kMotorNames[i], out.kp_scale[i],
          out.kd_scale[i]);
        break;
      }
    }
    for (std::size_t j = 0; j < J; ++j) {
      const std::size_t i = W + j;
      if (!(out.position[i] >= kLowerLimit[j] && out.position[i] <= kUpperLimit[j])) {
        violation(
          "joint_position_limits", "%s in %s: position %.17g outside [%.17g, %.17g]",
          kMotorNames[i], to_string(mode), out.position[i], kLowerLimit[j], kUpperLimit[j]);
      }
      if (!(std::abs(out.velocity[i]) <= kVelocityLimit[j])) {
        violation(
          "joint_velocity_limits", "%s in %s (was %s): velocity %.17g beyond +-%.17g",
          kMotorNames[i], to_string(mode), to_string(before), out.velocity[i], kVelocityLimit[j]);
      }
      if (!(std::abs(out.effort[i]) <= kEffortLimit[j])) {
        violation(
          "joint_effort_limits", "%s: effort %.17g beyond +-%.17g", kMotorNames[i], out.effort[i],
          kEffortLimit[j]);
      }
      if constexpr (kSim) {
        if (!(std::abs(out.sim_effort[i]) <= kEffortLimit[j])) {
          violation(
            "joint_effort_limits", "%s: sim_effort %.17g beyond +-%.17g", kMotorNames[i],
            out.sim_effort[i], kEffortLimit[j]);
        }
      }
    }
    check_wheels(core, out, mode, cause.homing_done);
    check_homing(before, cause, core, out, mode);

    // The diagram: no transition outside it.
    if (before != mode) {
      bool allowed = false;
      if (before == Mode::kInactive && mode == Mode::kActive) {
        allowed = (in.requests & kRequestActivate) != 0U && (in.requests & kRequestEmergency) == 0U;
      } else if (mode == Mode::kHoming) {
        allowed = kHoming && (in.requests & kRequestHoming) != 0U &&
                  (in.requests & kRequestEmergency) == 0U;
      } else if (before == Mode::kHoming && mode == Mode::kActive) {
        allowed = cause.homing_done;  // the model: elapsed >= the phases of the config at start
      } else if (before == Mode::kActive && mode == Mode::kInactive) {
        allowed = (in.requests & kRequestEmergency) != 0U || deadline_threshold_reached(core, in);
      } else if (before == Mode::kHoming && mode == Mode::kInactive) {
        allowed = (in.requests & kRequestEmergency) != 0U;
      }
      if (!allowed) {
        violation(
          "transition_diagram", "%s -> %s with requests 0x%02x%s", to_string(before),
          to_string(mode), in.requests, extra_text(in, core).c_str());
      }
    }
    // The model of the diagram agrees.
    if (mode != m.mode) {
      violation(
        "model_mode", "core %s, model %s (was %s, requests 0x%02x%s)", to_string(mode),
        to_string(m.mode), to_string(before), in.requests, extra_text(in, core).c_str());
    }
    if (cause.emergency) {
      ++stats_.emergencies;
      stats_.emergency_in_homing += before == Mode::kHoming ? 1 : 0;
    }
    stats_.deadline_stops += cause.deadline ? 1 : 0;
    stats_.homing_completed += cause.homing_done ? 1 : 0;

    // Parameters: a new Config takes effect at once, except while HOMING (then after it).
    if (!(core.config().input_period == m.config.input_period &&
          params.deadline_misses_to_inactive == m.config.params.deadline_misses_to_inactive &&
          params.input_frequency == m.config.params.input_frequency)) {
      violation(
        "config_applied_outside_homing", "core input_period %.17g, model %.17g (mode %s)",
        core.config().input_period, m.config.input_period, to_string(mode));
    }
    // Active joints follow the (clamped) references.
    if (mode == Mode::kActive && m.mode == Mode::kActive) {
      for (std::size_t j = 0; j < J; ++j) {
        const std::size_t i = W + j;
        const bool ok =
          out.position[i] == limit(m.ref_position[j], kLowerLimit[j], kUpperLimit[j]) &&
          out.velocity[i] == limit(m.ref_velocity[j], -kVelocityLimit[j], kVelocityLimit[j]) &&
          out.effort[i] == limit(m.ref_effort[j], -kEffortLimit[j], kEffortLimit[j]) &&
          out.kp_scale[i] == limit(m.ref_kp[j], 0.0, 1.0) &&
          out.kd_scale[i] == limit(m.ref_kd[j], 0.0, 1.0);
        if (!ok) {
          violation(
            "joint_commands_follow_reference",
            "%s: position %.17g (reference %.17g) velocity %.17g (%.17g) kp %.17g (%.17g) kd %.17g "
            "(%.17g)",
            kMotorNames[i], out.position[i], m.ref_position[j], out.velocity[i], m.ref_velocity[j],
            out.kp_scale[i], m.ref_kp[j], out.kd_scale[i], m.ref_kd[j]);
          break;
        }
      }
    }
    check_counters(core);
    if (!failures_.empty()) {
      report_failure();
      return false;
    }
    return true;
  }

  template <class In>
  bool deadline_threshold_reached(const CoreT & core, const In & in) const
  {
    if constexpr (kIk) {
      return in.deadline_misses > 0U &&
             model_.consecutive_misses >= core.config().params.deadline_misses_to_inactive;
    } else {
      (void)core;
      (void)in;
      return false;
    }
  }

  template <class C>
  void check_wheels(const C & core, const CommandsT & out, Mode mode, bool homing_done)
  {
    if constexpr (kIk) {
      const auto & ik = core.config().kinematics.ik;
      const auto & p = core.config().params;
      const Model & m = model_;
      // Limits the held twist was clamped to. The strict form (--explore twist-limits) uses the
      // limits of the current config, which a held twist is not re-clamped to.
      const std::array<double, 3> lim =
        opt_.explore_twist_limits
          ? std::array<double, 3>{{p.twist_limit_x, p.twist_limit_y, p.twist_limit_z}}
          : std::array<double, 3>{
              {std::max(p.twist_limit_x, m.twist_limits[0]),
               std::max(p.twist_limit_y, m.twist_limits[1]),
               std::max(p.twist_limit_z, m.twist_limits[2])}};
      for (std::size_t i = 0; i < W; ++i) {
        const double bound =
          std::abs(ik[i][0]) * lim[0] + std::abs(ik[i][1]) * lim[1] + std::abs(ik[i][2]) * lim[2];
        if (!(std::abs(out.velocity[i]) <= bound + 1e-9 + 1e-15 * bound)) {
          violation(
            "wheel_rate_bound", "%s in %s: |%.17g| > %.17g (limits %.17g %.17g %.17g)",
            kMotorNames[i], to_string(mode), out.velocity[i], bound, lim[0], lim[1], lim[2]);
        }
      }
      if (
        mode == Mode::kActive && m.mode == Mode::kActive &&
        !homing_done) {  // (homing wrote this cycle)
        const bool stale = m.stale;
        for (std::size_t i = 0; i < W; ++i) {
          const double expected =
            ik[i][0] * m.twist[0] + ik[i][1] * m.twist[1] + ik[i][2] * m.twist[2];
          if (stale && out.velocity[i] != 0.0) {
            violation(
              "stale_twist_stops_wheels", "%s: velocity %.17g without a fresh twist",
              kMotorNames[i], out.velocity[i]);
          } else if (!(std::abs(out.velocity[i] - expected) <=
                       1e-12 * (1.0 + std::abs(expected)))) {
            violation(
              "wheel_rates_follow_twist",
              "%s: velocity %.17g, IK of the twist (%.17g, %.17g, %.17g) %.17g", kMotorNames[i],
              out.velocity[i], m.twist[0], m.twist[1], m.twist[2], expected);
          }
          if (!(out.kp_scale[i] == 0.0 && out.kd_scale[i] == 1.0 &&
                out.position[i] == m.last_position[i])) {
            violation(
              "wheel_velocity_mode", "%s: position %.17g (measured %.17g) kp %.17g kd %.17g",
              kMotorNames[i], out.position[i], m.last_position[i], out.kp_scale[i],
              out.kd_scale[i]);
          }
        }
      }
    } else {
      (void)core;
      (void)out;
      (void)mode;
      (void)homing_done;
    }
  }

  void check_homing(
    Mode before, const Cause & cause, const CoreT & core, const CommandsT & out, Mode mode)
  {
    if constexpr (kHoming) {
      const Model & m = model_;
      const auto & p = core.config().params;
      // Leaving HOMING for ACTIVE: exactly at qf (bitwise), which is within the URDF limits.
      if (before == Mode::kHoming && mode == Mode::kActive) {
        for (std::size_t j = 0; j < J; ++j) {
          const double q = out.position[W + j];
          if (!(q == p.homing_qf[j] && q >= kLowerLimit[j] && q <= kUpperLimit[j] &&
                out.velocity[W + j] == 0.0)) {
            violation(
              "homing_ends_at_qf", "%s: position %.17g velocity %.17g, qf %.17g",
              kMotorNames[W + j], q, out.velocity[W + j], p.homing_qf[j]);
            break;
          }
        }
      }
      if (mode == Mode::kHoming || cause.homing_done) {
        const bool first = cause.homing;
        for (std::size_t j = 0; j < J; ++j) {
          const double q = out.position[W + j];
          const double a = m.homing_from[j];
          const double b = p.homing_qf[j];
          const double c = p.homing_phase_count == 2U ? p.homing_qm[j] : b;
          const double lo = std::min({a, b, c});
          const double hi = std::max({a, b, c});
          if (first && q != a) {
            violation(
              "homing_starts_at_measured",
              "%s: first homing position %.17g, measured (clamped) %.17g", kMotorNames[W + j], q,
              a);
          } else if (!(q >= lo - 1e-12 && q <= hi + 1e-12)) {
            violation(
              "homing_between_targets",
              "%s: position %.17g outside the hull [%.17g, %.17g] of start/qm/qf",
              kMotorNames[W + j], q, lo, hi);
          }
          if (!(out.kp_scale[W + j] == 1.0 && out.kd_scale[W + j] == 1.0 &&
                out.effort[W + j] == 0.0)) {
            violation(
              "homing_gains", "%s: kp %.17g kd %.17g effort %.17g", kMotorNames[W + j],
              out.kp_scale[W + j], out.kd_scale[W + j], out.effort[W + j]);
          }
        }
        for (std::size_t i = 0; i < W; ++i) {
          if (!(out.position[i] == m.wheel_lock[i] && out.velocity[i] == 0.0 &&
                out.kp_scale[i] == 1.0)) {
            violation(
              "homing_wheels_locked",
              "%s: position %.17g (locked at %.17g) velocity %.17g kp %.17g", kMotorNames[i],
              out.position[i], m.wheel_lock[i], out.velocity[i], out.kp_scale[i]);
            break;
          }
        }
      }
    } else {
      (void)before;
      (void)cause;
      (void)core;
      (void)out;
      (void)mode;
    }
  }

  void check_counters(const CoreT & core)
  {
    const auto & k = core.counters();
    const Model & m = model_;
    bool ok = k.invalid_state_values == m.invalid_values;
    if constexpr (kIk) {
      ok = ok && k.rejected_twists == m.rejected_twists && k.deadline_misses == m.total_misses &&
           static_cast<std::uint64_t>(k.consecutive_deadline_misses) == m.consecutive_misses &&
           k.stale_cycles == m.stale_cycles;
    }
    if (!ok) {
      violation(
        "counters",
        "core rejected %" PRIu64 " misses %" PRIu64 " consecutive %" PRIu64 " stale %" PRIu64
        " invalid %" PRIu64 "; model %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64 " %" PRIu64,
        static_cast<std::uint64_t>(k.rejected_twists),
        static_cast<std::uint64_t>(k.deadline_misses),
        static_cast<std::uint64_t>(k.consecutive_deadline_misses),
        static_cast<std::uint64_t>(k.stale_cycles),
        static_cast<std::uint64_t>(k.invalid_state_values), m.rejected_twists, m.total_misses,
        m.consecutive_misses, m.stale_cycles, m.invalid_values);
    }
  }

  // -------------------------------------------------------------------------------------------
  // Reporting.
  std::string sim_text(const CommandsT & out, std::size_t i) const
  {
    if constexpr (kSim) {
      char b[64];
      std::snprintf(b, sizeof b, " sim_effort %.17g", out.sim_effort[i]);
      return b;
    } else {
      (void)out;
      (void)i;
      return "";
    }
  }

  template <class In>
  std::string extra_text(const In & in, const CoreT & core) const
  {
    char b[256];
    b[0] = '\0';
    if constexpr (kIk) {
      std::snprintf(
        b, sizeof b,
        ", deadline_misses %" PRIu32 " (consecutive %" PRIu32 ", model %" PRIu64
        ", threshold %" PRIu32 ")",
        static_cast<std::uint32_t>(in.deadline_misses), core.counters().consecutive_deadline_misses,
        model_.consecutive_misses, core.config().params.deadline_misses_to_inactive);
    } else {
      (void)in;
      (void)core;
    }
    return b;
  }

  template <class... A>
  void violation(const char * name, const char * format, A... args)
  {
    char detail[768];
    if constexpr (sizeof...(A) == 0) {
      std::snprintf(detail, sizeof detail, "%s", format);
    } else {
      std::snprintf(detail, sizeof detail, format, args...);
    }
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
        " --sequences 1 --trace%s\n",
        MULINEX_ROBOT, opt_.seed, index_, explore_args().c_str());
      std::fflush(stdout);
    }
    failures_.clear();
  }

  std::string explore_args() const
  {
    std::string s;
    if (opt_.explore_homing_velocity) {
      s += " --explore homing-velocity";
    }
    if (opt_.explore_twist_limits) {
      s += " --explore twist-limits";
    }
    if (opt_.explore_deadline_overflow) {
      s += " --explore deadline-overflow";
    }
    return s;
  }

  void trace(
    double now, const StateT & state, const InputsT & in, const CoreT & core,
    const CommandsT & out) const
  {
    std::printf(
      "cycle %" PRIu64 " t=%.17g requests=0x%02x config=%s mode=%s (model %s)\n", cycle_, now,
      in.requests, in.config != nullptr ? "new" : "-", to_string(core.mode()),
      to_string(model_.mode));
    trace_inputs(in);
    for (std::size_t i = 0; i < M; ++i) {
      std::printf(
        "  %-24s measured %.6g -> pos %.9g vel %.9g eff %.6g kp %.3g kd %.3g\n", kMotorNames[i],
        state.position[i], out.position[i], out.velocity[i], out.effort[i], out.kp_scale[i],
        out.kd_scale[i]);
    }
  }

  template <class In>
  void trace_inputs(const In & in) const
  {
    if constexpr (kIk) {
      if (in.has_twist) {
        std::printf("  twist %.17g %.17g %.17g\n", in.twist.vx, in.twist.vy, in.twist.wz);
      }
      if (in.deadline_misses > 0U) {
        std::printf(
          "  deadline_misses %" PRIu32 "\n", static_cast<std::uint32_t>(in.deadline_misses));
      }
    }
    if constexpr (kJoints) {
      if (in.reference != nullptr) {
        std::printf(
          "  reference sequence %" PRIu64 "\n", static_cast<std::uint64_t>(in.reference->sequence));
      }
    }
    (void)in;
  }

  void print_stats() const
  {
    const Stats & s = stats_;
    std::printf(
      "PROPERTIES robot=%s seed=%" PRIu64 " sequences=%" PRIu64 " cycles=%" PRIu64
      " failed_sequences=%" PRIu64 "\n",
      MULINEX_ROBOT, opt_.seed, s.sequences, s.cycles, s.failed_sequences);
    std::printf(
      "  cycles in INACTIVE %" PRIu64 " ACTIVE %" PRIu64 " HOMING %" PRIu64 "\n", s.cycles_in[0],
      s.cycles_in[1], s.cycles_in[2]);
    const char * n[3] = {"I", "A", "H"};
    std::printf("  transitions");
    for (std::size_t a = 0; a < 3; ++a) {
      for (std::size_t b = 0; b < 3; ++b) {
        if (a != b) {
          std::printf(" %s->%s=%" PRIu64, n[a], n[b], s.transitions[a][b]);
        }
      }
    }
    std::printf(
      "\n  emergencies %" PRIu64 " (in HOMING %" PRIu64 ") deadline_stops %" PRIu64
      " homing_completed %" PRIu64 " stale_active_cycles %" PRIu64 "\n",
      s.emergencies, s.emergency_in_homing, s.deadline_stops, s.homing_completed,
      s.stale_active_cycles);
    std::printf(
      "  twists %" PRIu64 " (rejected %" PRIu64 ") references_merged %" PRIu64
      " (unknown names %" PRIu64 ") configs %" PRIu64 " (deferred cycles %" PRIu64
      ") bad_measurements %" PRIu64 " clock_back %" PRIu64 " clock_jumps %" PRIu64 "\n",
      s.twists, s.rejected_twists, s.references_merged, s.unknown_names, s.configs,
      s.configs_deferred, s.bad_measurements, s.clock_back, s.clock_jump);
  }

  Options opt_;
  Stats stats_{};
  Model model_{};
  std::vector<std::string> failures_;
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
    "          [--explore homing-velocity|twist-limits|deadline-overflow]...\n"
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
    } else if (a == "--explore" && v != nullptr) {
      const std::string b = v;
      if (b == "homing-velocity") {
        o.explore_homing_velocity = true;
      } else if (b == "twist-limits") {
        o.explore_twist_limits = true;
      } else if (b == "deadline-overflow") {
        o.explore_deadline_overflow = true;
      } else {
        return usage(argv[0]);
      }
      ++i;
    } else {
      return usage(argv[0]);
    }
  }
  std::printf(
    "core_properties robot=%s seed=%" PRIu64 " first=%" PRIu64 " sequences=%" PRIu64 "\n",
    MULINEX_ROBOT, o.seed, o.first, o.sequences);
  props::Harness<c::Core, c::Config, c::Params, c::State, c::Inputs, c::Commands> h(o);
  return h.run();
}
