// Allocation check of one generated controller core: 10,000 update() cycles with changing
// inputs (activate/emergency/homing requests, twists incl. NaN, joint references merged from
// ROS-like messages, deadline misses, clock jumps, homing to the end, config changes) must not
// allocate at all.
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

template <class CoreT, class ConfigT, class ParamsT, class StateT, class InputsT, class CommandsT>
class AllocCheck
{
  static constexpr bool kIk = HasTwist<InputsT>::value;
  static constexpr bool kJoints = HasReference<InputsT>::value;
  static constexpr bool kHoming = HasHoming<ParamsT>::value;
  static constexpr std::size_t W = kNumWheels;
  static constexpr std::size_t J = kNumJoints;
  static constexpr std::size_t M = kNumMotors;
  using RefT = typename ReferenceOf<InputsT>::type;

public:
  int run(std::uint64_t cycles)
  {
    // ---- everything allocating happens here, before the window
    ConfigT fast = CoreT::default_config();
    ParamsT p = fast.params;
    p.input_frequency = 50.0;
    p.deadline_misses_to_inactive = 5;
    tweak(p);
    const char * error = nullptr;
    if (!make_config(p, fast, &error)) {
      std::printf("make_config refused the test parameters: %s\n", error);
      return 2;
    }
    const ConfigT normal = CoreT::default_config();
    std::vector<Message> messages;
    prepare_messages(messages);
    CoreT core(normal);
    StateT state{};
    CommandsT out{};
    RefT pending{};
    std::uint64_t passed = 0;
    Rng r(0x5EEDULL);
    double now = 100.0;
    core.reset(now, state);
    std::uint64_t visited[3] = {0, 0, 0};
    std::uint64_t homing_done = 0;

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

    // ---- the measured window: 10,000 cycles, nothing may allocate
    const Snapshot w0 = snapshot();
    for (std::uint64_t c = 0; c < cycles; ++c) {
      const std::uint64_t phase = c % 2500;
      now += phase == 2400 ? 1.0e4 : (phase == 2450 ? -3.0 : kControlPeriod);  // clock jumps
      for (std::size_t i = 0; i < M; ++i) {
        state.position[i] = (i < W ? 0.1 * static_cast<double>(c) : 0.0) + r.uniform(-0.2, 0.2);
        state.velocity[i] = r.uniform(-5.0, 5.0);
        state.effort[i] = r.uniform(-1.0, 1.0);
      }
      if (c % 97 == 0) {
        state.position[static_cast<std::size_t>(r.below(M))] = kNaN;
      }
      InputsT in{};
      // Schedule of one 2500-cycle period: activate, a faster config, homing (to the end), a
      // config while HOMING (deferred), twists, emergency, activate, a config while ACTIVE,
      // stale twists and consecutive deadline misses, clock jumps, combined requests.
      if (phase == 0 || phase == 1510 || phase == 2460) {
        in.requests = kRequestActivate;
      } else if (phase == 10 || phase == 2470) {
        in.requests = static_cast<std::uint8_t>(kHoming ? kRequestHoming : kRequestActivate);
      } else if (phase == 1500 || phase == 2480) {
        in.requests = kRequestEmergency;
      } else if (phase == 2490) {
        in.requests =
          static_cast<std::uint8_t>(kRequestActivate | kRequestHoming | kRequestEmergency);
      }
      if (phase == 5 || phase == 1700) {
        in.config = &fast;
      } else if (phase == 20) {
        in.config = &normal;
      }
      feed(in, r, c, phase, messages, pending, passed);
      core.update(now, state, in, out);
      ++visited[static_cast<std::size_t>(core.mode()) % 3];
      homing_done +=
        phase > 10 && core.mode() == Mode::kActive && last_mode_ == Mode::kHoming ? 1 : 0;
      last_mode_ = core.mode();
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
      "  cycles in INACTIVE %" PRIu64 " ACTIVE %" PRIu64 " HOMING %" PRIu64
      "; homing completed %" PRIu64 "; references merged %" PRIu64 "\n",
      visited[0], visited[1], visited[2], homing_done, merged_);
    int rc = 0;
    if (control_new < 1 || control_malloc < 1) {
      std::printf("the counters missed the control allocations: the check is broken\n");
      rc = 1;
    }
    if (news != 0 || mallocs != 0 || frees != 0) {
      std::printf("update() cycles allocated\n");
      rc = 1;
    }
    if (visited[0] == 0 || visited[1] == 0 || (kHoming && (visited[2] == 0 || homing_done == 0))) {
      std::printf("the cycles did not visit every mode\n");
      rc = 1;
    }
    return rc;
  }

private:
  template <class P>
  static void tweak(P & p)
  {
    if constexpr (kIk) {
      p.twist_limit_x *= 0.5;
      p.wheel_rad *= 1.1;
    }
    if constexpr (kHoming) {
      p.homing_phases[0] *= 0.5;
      p.homing_phases[1] *= 0.5;
    }
  }

  static void prepare_messages(std::vector<Message> & messages)
  {
    if constexpr (kJoints) {
      for (std::size_t k = 0; k < 8; ++k) {
        Message m;
        for (std::size_t j = 0; j < J; ++j) {
          if ((j + k) % 3 != 0) {
            m.name.emplace_back(kMotorNames[W + j]);
          }
        }
        m.name.emplace_back(k % 2 == 0 ? "NOT_A_JOINT" : "lf_hfe");
        for (std::size_t i = 0; i < m.name.size(); ++i) {
          const double x = 0.1 * static_cast<double>(i + k);
          m.position.push_back(k == 3 ? kNaN : x);
          m.velocity.push_back(k == 5 ? 1e300 : -x);
          m.effort.push_back(0.5 * x);
          m.kp_scale.push_back(k == 6 ? 2.0 : 0.8);
          m.kd_scale.push_back(0.9);
        }
        if (k == 7) {
          m.effort.resize(1);  // short arrays
          m.kd_scale.clear();
        }
        messages.push_back(m);
      }
    }
  }

  template <class In, class R>
  void feed(
    In & in, Rng & r, std::uint64_t c, std::uint64_t phase, const std::vector<Message> & messages,
    R & pending, std::uint64_t & passed)
  {
    if constexpr (kIk) {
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
    if constexpr (kJoints) {
      if (c % 3 == 0) {
        if (passed == pending.sequence) {
          pending.fields.fill(0);
        }
        const Message & m = messages[static_cast<std::size_t>(c / 3) % messages.size()];
        merge_reference(pending, m.name, m.position, m.velocity, m.effort, m.kp_scale, m.kd_scale);
        ++merged_;
      }
      in.reference = &pending;
      passed = pending.sequence;
    }
    (void)in;
    (void)r;
    (void)c;
    (void)phase;
    (void)messages;
    (void)pending;
    (void)passed;
  }

  Mode last_mode_ = Mode::kInactive;
  std::uint64_t merged_ = 0;
};
}  // namespace MULINEX_NAMESPACE::core::props

int main(int argc, char ** argv)
{
  namespace c = MULINEX_NAMESPACE::core;
  std::uint64_t cycles = 10000;
  if (argc > 1) {
    cycles = std::strtoull(argv[1], nullptr, 0);
  }
  c::props::AllocCheck<c::Core, c::Config, c::Params, c::State, c::Inputs, c::Commands> check;
  return check.run(cycles);
}
