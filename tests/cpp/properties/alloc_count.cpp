// Allocation check of one generated controller core: 10,000 update() cycles with changing
// inputs must not allocate at all. Four periods of 2,500 cycles, one per safety strategy
// (damping, default_config, stop, damping), each with: activation, postures to their end (from
// INACTIVE and from ACTIVE) and a Config arriving meanwhile (deferred), twists incl. NaN/Inf
// through the low-pass filter, both wheel modes with direct wheel commands merged from ROS-like
// messages, joint references merged likewise, stale references and commands, consecutive
// deadline misses, a warm motor (WARNING), a heartbeat gap (CRITICAL, the strategy, STOPPED,
// recovery), an emergency during DAMPING, clock jumps and combined requests.
//
// Counted: every global operator new / new[] (plain, nothrow, aligned, aligned nothrow) and,
// because this executable interposes them for the whole process (glibc supports replacing
// malloc; the replacements forward to __libc_*), every malloc, calloc, realloc, memalign,
// aligned_alloc and posix_memalign. The counters are proven live outside the measured window:
// a std::vector and a malloc() must be counted there.
//
// Prints "ALLOC robot=<r> cycles=N new=N malloc=N ..." and exits 0 iff the window allocated
// nothing and the controls were counted.
#include <atomic>
#include <cinttypes>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "common.hpp"

// ---------------------------------------------------------------------------------------------
// Counting allocator.
extern "C" {
void * __libc_malloc(std::size_t size);
void * __libc_calloc(std::size_t count, std::size_t size);
void * __libc_realloc(void * pointer, std::size_t size);
void * __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void * pointer);
}

namespace counting
{
std::atomic<std::uint64_t> news{0};     // operator new / new[], every overload
std::atomic<std::uint64_t> mallocs{0};  // C allocation functions
std::atomic<std::uint64_t> frees{0};    // operator delete and free of a non-null pointer

void * allocate(std::size_t size, std::size_t alignment, bool nothrow)
{
  news.fetch_add(1, std::memory_order_relaxed);
  if (size == 0) {
    size = 1;
  }
  void * p =
    alignment <= alignof(std::max_align_t) ? __libc_malloc(size) : __libc_memalign(alignment, size);
  if (p == nullptr && !nothrow) {
    throw std::bad_alloc();
  }
  return p;
}

void release(void * p)
{
  if (p != nullptr) {
    frees.fetch_add(1, std::memory_order_relaxed);
    __libc_free(p);
  }
}
}  // namespace counting

extern "C" {
void * malloc(std::size_t size)
{
  counting::mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void * calloc(std::size_t count, std::size_t size)
{
  counting::mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void * realloc(void * pointer, std::size_t size)
{
  counting::mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
void * memalign(std::size_t alignment, std::size_t size)
{
  counting::mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void * aligned_alloc(std::size_t alignment, std::size_t size)
{
  counting::mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void ** out, std::size_t alignment, std::size_t size)
{
  counting::mallocs.fetch_add(1, std::memory_order_relaxed);
  void * p = __libc_memalign(alignment, size);
  if (p == nullptr) {
    return 12;  // ENOMEM
  }
  *out = p;
  return 0;
}
void free(void * pointer)
{
  counting::release(pointer);
}
}

void * operator new(std::size_t n)
{
  return counting::allocate(n, 0, false);
}
void * operator new[](std::size_t n)
{
  return counting::allocate(n, 0, false);
}
void * operator new(std::size_t n, const std::nothrow_t &) noexcept
{
  return counting::allocate(n, 0, true);
}
void * operator new[](std::size_t n, const std::nothrow_t &) noexcept
{
  return counting::allocate(n, 0, true);
}
void * operator new(std::size_t n, std::align_val_t a)
{
  return counting::allocate(n, static_cast<std::size_t>(a), false);
}
void * operator new[](std::size_t n, std::align_val_t a)
{
  return counting::allocate(n, static_cast<std::size_t>(a), false);
}
void * operator new(std::size_t n, std::align_val_t a, const std::nothrow_t &) noexcept
{
  return counting::allocate(n, static_cast<std::size_t>(a), true);
}
void * operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t &) noexcept
{
  return counting::allocate(n, static_cast<std::size_t>(a), true);
}
void operator delete(void * p) noexcept
{
  counting::release(p);
}
void operator delete[](void * p) noexcept
{
  counting::release(p);
}
void operator delete(void * p, std::size_t) noexcept
{
  counting::release(p);
}
void operator delete[](void * p, std::size_t) noexcept
{
  counting::release(p);
}
void operator delete(void * p, const std::nothrow_t &) noexcept
{
  counting::release(p);
}
void operator delete[](void * p, const std::nothrow_t &) noexcept
{
  counting::release(p);
}
void operator delete(void * p, std::align_val_t) noexcept
{
  counting::release(p);
}
void operator delete[](void * p, std::align_val_t) noexcept
{
  counting::release(p);
}
void operator delete(void * p, std::size_t, std::align_val_t) noexcept
{
  counting::release(p);
}
void operator delete[](void * p, std::size_t, std::align_val_t) noexcept
{
  counting::release(p);
}
void operator delete(void * p, std::align_val_t, const std::nothrow_t &) noexcept
{
  counting::release(p);
}
void operator delete[](void * p, std::align_val_t, const std::nothrow_t &) noexcept
{
  counting::release(p);
}

namespace
{
struct Snapshot
{
  std::uint64_t news;
  std::uint64_t mallocs;
  std::uint64_t frees;
};

Snapshot snapshot()
{
  return {counting::news.load(), counting::mallocs.load(), counting::frees.load()};
}

void * volatile g_sink = nullptr;  // keeps the controls from being optimised away
}  // namespace

// ---------------------------------------------------------------------------------------------
namespace MULINEX_NAMESPACE::core::props
{
/// A ROS-like JointsCommand prepared outside the measured window (as the subscription's
/// message is): names as std::string, values as std::vector<double>.
struct Message
{
  std::vector<std::string> name;
  std::vector<double> position, velocity, effort, kp_scale, kd_scale;
};

template <class T>
class AllocCheck
{
  using CoreT = typename T::Core;
  using ConfigT = typename T::Config;
  using ParamsT = typename T::Params;
  using StateT = typename T::State;
  using InputsT = typename T::Inputs;
  using CommandsT = typename T::Commands;
  static constexpr std::uint64_t kPeriod = 2500;

public:
  int run(std::uint64_t cycles)
  {
    // ---- everything allocating happens here, before the window
    const ConfigT normal = CoreT::default_config();
    std::array<ConfigT, 4> period{};  // one per period: damping, default_config, stop, damping
    const std::array<CriticalStrategy, 4> strategies{
      {CriticalStrategy::kDamping, CriticalStrategy::kDefaultConfig, CriticalStrategy::kStop,
       CriticalStrategy::kDamping}};
    for (std::size_t k = 0; k < period.size(); ++k) {
      ParamsT p = normal.params;
      p.input_frequency = 50.0;
      p.deadline_misses_to_inactive = 5;
      tweak(p, strategies[k]);
      const char * error = nullptr;
      if (!make_config(p, period[k], &error)) {
        std::printf("make_config refused the test parameters: %s\n", error);
        return 2;
      }
    }
    std::vector<Message> references;
    std::vector<Message> wheel_commands;
    prepare_messages(references, W, J, 8);
    prepare_messages(wheel_commands, 0, W, 5);
    CoreT core(period[0]);
    StateT state{};
    CommandsT out{};
    typename T::Reference pending{};
    typename T::WheelCommand pending_wheels{};
    std::uint64_t passed = 0;
    std::uint64_t passed_wheels = 0;
    Rng r(0x5EEDULL);
    double now = 100.0;
    healthy(state);
    core.reset(now, state);

    // ---- the counters work: a vector and a malloc outside the window are counted
    const Snapshot c0 = snapshot();
    {
      std::vector<double> control(64, 1.0);
      g_sink = control.data();
    }
    void * raw = std::malloc(48);
    g_sink = raw;
    std::free(raw);
    const Snapshot c1 = snapshot();
    const std::uint64_t control_new = c1.news - c0.news;
    const std::uint64_t control_malloc = c1.mallocs - c0.mallocs;

    // ---- the measured window: nothing may allocate
    const Snapshot w0 = snapshot();
    for (std::uint64_t c = 0; c < cycles; ++c) {
      const std::uint64_t phase = c % kPeriod;
      const ConfigT & config = period[(c / kPeriod) % period.size()];
      now += phase == 2400 ? 1.0e4 : (phase == 2450 ? -3.0 : kControlPeriod);  // clock jumps
      measure(state, r, c, phase, config);
      InputsT in{};
      in.requests = requests(phase, c / kPeriod);
      if (phase == 0 || phase == 1700) {
        in.config = &config;
      } else if (phase == 30) {
        in.config = &normal;  // during the first posture: deferred until it ends
      } else if (phase == 600) {
        in.config = &config;
      }
      feed(
        in, r, c, phase, references, wheel_commands, pending, passed, pending_wheels,
        passed_wheels);
      core.update(now, state, in, out);
      visit(core);
    }
    const Snapshot w1 = snapshot();
    const std::uint64_t news = w1.news - w0.news;
    const std::uint64_t mallocs = w1.mallocs - w0.mallocs;
    const std::uint64_t frees = w1.frees - w0.frees;

    std::printf(
      "ALLOC robot=%s cycles=%" PRIu64 " new=%" PRIu64 " malloc=%" PRIu64 " free=%" PRIu64
      " control_new=%" PRIu64 " control_malloc=%" PRIu64 "\n",
      MULINEX_ROBOT, cycles, news, mallocs, frees, control_new, control_malloc);
    std::printf(
      "  cycles in INACTIVE %" PRIu64 " ACTIVE %" PRIu64 " TRANSITION %" PRIu64
      "; ACTIVE with wheels ik %" PRIu64 " direct %" PRIu64 "; safety NORMAL %" PRIu64
      " WARNING %" PRIu64 " CRITICAL %" PRIu64 " DAMPING %" PRIu64 " STOPPED %" PRIu64
      "; postures reached %" PRIu64 "; references merged %" PRIu64
      "; wheel commands merged %" PRIu64 "\n",
      modes_[0], modes_[1], modes_[2], wheels_[0], wheels_[1], safety_[0], safety_[1], safety_[2],
      safety_[3], safety_[4], static_cast<std::uint64_t>(core.counters().transitions), merged_,
      merged_wheels_);
    int rc = 0;
    if (control_new < 1 || control_malloc < 1) {
      std::printf("the counters missed the control allocations: the check is broken\n");
      rc = 1;
    }
    if (news != 0 || mallocs != 0 || frees != 0) {
      std::printf("update() cycles allocated\n");
      rc = 1;
    }
    const bool postures = P == 0 || (modes_[2] > 0 && core.counters().transitions > 0);
    const bool wheels = !T::kWheelModes || (wheels_[0] > 0 && wheels_[1] > 0);
    const bool safety = !T::kSafety || (safety_[1] > 0 && safety_[2] > 0 && safety_[4] > 0 &&
                                        (J == 0 || safety_[3] > 0));
    if (modes_[0] == 0 || modes_[1] == 0 || !postures || !wheels || !safety) {
      std::printf("the cycles did not visit every state\n");
      rc = 1;
    }
    return rc;
  }

private:
  /// Faster and shorter everything, so that each period reaches every state.
  template <class Q>
  static void tweak(Q & p, CriticalStrategy strategy)
  {
    if constexpr (T::kIk) {
      p.twist_limit_x *= 0.5;
      p.wheel_rad *= 1.1;
      p.lpf_enabled = true;
      p.lpf_cutoff_freq = 2.0;
    }
    if constexpr (T::kPostures) {
      for (std::size_t i = 0; i < P; ++i) {
        for (std::size_t k = 0; k < kPostures[i].segments; ++k) {
          p.postures[i].duration[k] = 0.1;  // stretched where a joint would be too fast
        }
      }
    }
    if constexpr (features::kJoints) {
      p.joints_reference_timeout = 0.1;
    }
    if constexpr (features::kWheels) {
      p.wheels_reference_timeout = 0.1;
    }
    if constexpr (T::kSafety) {
      p.safety.enabled = true;
      p.safety.ema_window_samples = 3;
      p.safety.heartbeat_timeout = 0.1;
      p.safety.damping_duration = 0.2;
      p.safety.critical_strategy = strategy;
    }
    (void)p;
    (void)strategy;
  }

  /// Cool motors and charged distributors.
  template <class S>
  static void healthy(S & state)
  {
    if constexpr (T::kTemperature) {
      state.temperature.fill(30.0);
    }
    if constexpr (T::kVoltage) {
      state.distributor_voltage.fill(60.0);
    }
    (void)state;
  }

  void measure(
    StateT & state, Rng & r, std::uint64_t c, std::uint64_t phase, const ConfigT & config)
  {
    for (std::size_t i = 0; i < M; ++i) {
      state.position[i] = (i < W ? 0.1 * static_cast<double>(c) : 0.0) + r.uniform(-0.2, 0.2);
      state.velocity[i] = r.uniform(-5.0, 5.0);
      state.effort[i] = r.uniform(-1.0, 1.0);
    }
    if (c % 97 == 0) {
      state.position[static_cast<std::size_t>(r.below(M))] = kNaN;
    }
    healthy(state);
    if constexpr (T::kTemperature && T::kSafety) {
      const auto & s = config.params.safety;
      if (phase >= 1100 && phase < 1200) {  // warm: WARNING, activation refused
        state.temperature[M - 1] = 0.5 * (s.temp_warning_threshold + s.temp_critical_threshold);
      }
      if (phase == 1300) {
        state.temperature[0] = kNaN;
      }
    }
    (void)config;
  }

  static std::uint32_t requests(std::uint64_t phase, std::uint64_t period)
  {
    const std::uint32_t first = posture_request(0);
    const std::uint32_t last = posture_request(P > 0 ? P - 1 : 0);
    switch (phase) {
      case 1:
      case 1510:
      case 1230:
      case 2460:
        return kRequestActivate;
      case 10:
        return P > 0 ? first : kRequestActivate;  // from INACTIVE
      case 1520:
        return P > 0 ? last : 0U;  // from ACTIVE
      case 400:
        return kRequestWheelModeDirect;
      case 700:
        return kRequestWheelModeIk;
      case 1500:
      case 2480:
        return kRequestEmergency;
      case 2180:  // during DAMPING in the last period (the others see their strategy end)
        return period == 3 ? kRequestEmergency : 0U;
      case 2490:
        return kRequestActivate | first | kRequestEmergency;
      default:
        return 0U;
    }
  }

  static void prepare_messages(
    std::vector<Message> & messages, std::size_t first, std::size_t count, std::size_t n)
  {
    for (std::size_t k = 0; k < n && count > 0; ++k) {
      Message m;
      for (std::size_t j = 0; j < count; ++j) {
        if ((j + k) % 3 != 0) {
          m.name.emplace_back(kMotorNames[first + j]);
        }
      }
      m.name.emplace_back(k % 2 == 0 ? "NOT_A_JOINT" : "lf_hfe");
      for (std::size_t i = 0; i < m.name.size(); ++i) {
        const double x = 0.1 * static_cast<double>(i + k);
        m.position.push_back(k == 3 ? kNaN : x);
        m.velocity.push_back(k == 5 ? 1e300 : -x);
        m.effort.push_back(0.5 * x);
        m.kp_scale.push_back(k == 6 ? 2.0 : 0.8);
        m.kd_scale.push_back(k == 4 ? kInf : 0.9);
      }
      if (k == 7) {
        m.effort.resize(1);  // short arrays
        m.kd_scale.clear();
      }
      messages.push_back(m);
    }
  }

  template <class In, class R, class C>
  void feed(
    In & in, Rng & r, std::uint64_t c, std::uint64_t phase, const std::vector<Message> & refs,
    const std::vector<Message> & wheels, R & pending, std::uint64_t & passed, C & pending_wheels,
    std::uint64_t & passed_wheels)
  {
    if constexpr (T::kIk) {
      if (phase < 900 || (phase > 1300 && phase < 2000)) {  // then stale until the deadline
        in.has_twist = c % 5 != 0;
        in.twist.vx = c % 211 == 0 ? kNaN : r.uniform(-2.0, 2.0);
        in.twist.vy = r.uniform(-2.0, 2.0);
        in.twist.wz = c % 307 == 0 ? kInf : r.uniform(-3.0, 3.0);
      }
      if (phase >= 2000 && phase < 2010) {
        in.deadline_misses = 1;  // consecutive misses: -> INACTIVE
      } else if (c % 53 == 0) {
        in.deadline_misses = 1;
      }
    }
    if constexpr (T::kHeartbeat) {
      in.heartbeats = phase >= 2100 && phase < 2300 ? 0U : 1U;  // a gap: CRITICAL
    }
    if constexpr (T::kJoints) {
      if (c % 3 == 0 && !(phase >= 1300 && phase < 1400)) {  // then stale references
        if (passed == pending.sequence) {
          pending.fields.fill(0);
        }
        const Message & m = refs[static_cast<std::size_t>(c / 3) % refs.size()];
        merge_reference(pending, m.name, m.position, m.velocity, m.effort, m.kp_scale, m.kd_scale);
        ++merged_;
      }
      in.reference = &pending;
      passed = pending.sequence;
    }
    if constexpr (T::kWheelCommands) {
      if (c % 4 == 0 && phase >= 300 && phase < 650) {  // then stale in the direct mode
        if (passed_wheels == pending_wheels.sequence) {
          pending_wheels.fields.fill(0);
        }
        const Message & m = wheels[static_cast<std::size_t>(c / 4) % wheels.size()];
        merge_wheel_command(pending_wheels, m.name, m.velocity, m.kp_scale, m.kd_scale);
        ++merged_wheels_;
      }
      in.wheel_command = &pending_wheels;
      passed_wheels = pending_wheels.sequence;
    }
    (void)in;
    (void)r;
    (void)c;
    (void)phase;
    (void)refs;
    (void)wheels;
    (void)pending;
    (void)passed;
    (void)pending_wheels;
    (void)passed_wheels;
  }

  void visit(const CoreT & core)
  {
    const Mode mode = core.mode();
    ++modes_[mode == Mode::kActive ? 1 : (mode == Mode::kTransition ? 2 : 0)];
    if constexpr (T::kWheelModes) {
      wheels_[core.wheel_mode() == WheelMode::kDirect ? 1 : 0] += mode == Mode::kActive ? 1U : 0U;
    }
    if constexpr (T::kSafety) {
      ++safety_[static_cast<std::size_t>(core.safety_state()) % 5];
    }
  }

  std::uint64_t modes_[3] = {0, 0, 0};
  std::uint64_t wheels_[2] = {0, 0};
  std::uint64_t safety_[5] = {0, 0, 0, 0, 0};
  std::uint64_t merged_ = 0;
  std::uint64_t merged_wheels_ = 0;
};
}  // namespace MULINEX_NAMESPACE::core::props

int main(int argc, char ** argv)
{
  namespace c = MULINEX_NAMESPACE::core;
  std::uint64_t cycles = 10000;
  if (argc > 1) {
    cycles = std::strtoull(argv[1], nullptr, 0);
  }
  using T = c::props::Types<c::Core, c::Config, c::Params, c::State, c::Inputs, c::Commands>;
  c::props::AllocCheck<T> check;
  return check.run(cycles);
}
