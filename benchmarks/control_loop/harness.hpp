// The benchmark harness: one driver per implementation (generated adapter + core, the generic
// runtime-configured controller, the hand-written minimal one), a randomized input sequence, the
// lock-step equivalence check and the timed control cycle. Templates over a robot's Traits
// (written per robot by extract_adapter.py).
#ifndef MULINEX_BENCH__HARNESS_HPP_
#define MULINEX_BENCH__HARNESS_HPP_

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "alloc_counter.hpp"
#include "generic_controller.hpp"
#include "minimal_omniquad.hpp"
#include "paced.hpp"
#include "ros_fakes.hpp"

namespace bench
{

/// A runtime parameter change, applied identically to both implementations' parameters.
struct ConfigVariant
{
  double frequency_scale = 1.0;
  double misses_scale = 1.0;
  double wheel_rad_scale = 1.0;
  double limit_scale = 1.0;
  double phase_scale = 1.0;
  double gain_scale = 1.0;
};
inline const ConfigVariant kVariants[] = {
  {},
  {0.5, 2.0, 1.1, 0.8, 0.5, 1.5},
  {2.0, 0.5, 0.9, 1.3, 1.5, 0.5},
};

constexpr double kCycle = 0.002;      // 500 Hz, the generated controllers.yaml update_rate
constexpr double kSentinel = -777.0;  // initial command value: an unwritten interface shows
constexpr double kTolerance = 1e-12;

enum class Request { kActivate, kEmergency, kHoming };

/// Everything that reaches a controller between two cycles.
struct CycleInput
{
  double now = 0.0;
  bool activate = false, emergency = false, homing = false;
  bool twist = false;
  double vx = 0.0, vy = 0.0, wz = 0.0;
  std::uint32_t misses = 0;
  bool reference = false;
  generic::JointsCommand ref;
  int config = -1;  // index into kVariants, -1: no change
};

/// A long, reproducible, adversarial sequence: service calls at any time, twists beyond the
/// limits and non-finite, deadline-miss bursts, partial/unknown/non-finite joint references,
/// parameter changes, non-finite measurements, clock jumps back and stalls.
class InputGenerator
{
public:
  InputGenerator(
    std::uint64_t seed, bool twist, bool reference, bool homing, std::vector<std::string> joints,
    bool config)
  : rng_(seed), twist_(twist), reference_(reference), homing_(homing), joints_(std::move(joints)),
    config_(config)
  {
  }

  double now() const { return now_; }

  void fill_state(std::vector<double> & state)
  {
    for (double & v : state) {
      const double p = u01();
      if (p < 0.002) {
        v = std::numeric_limits<double>::quiet_NaN();
      } else if (p < 0.003) {
        v = (p < 0.0025 ? 1.0 : -1.0) * std::numeric_limits<double>::infinity();
      } else {
        v = uniform(-3.0, 3.0);
      }
    }
  }

  void next(CycleInput & in)
  {
    in = CycleInput{};
    const double jump = u01();
    now_ += jump < 0.002 ? -0.05 : (jump < 0.004 ? 0.3 : kCycle);
    in.now = now_;
    in.activate = u01() < 0.01;
    in.emergency = u01() < 0.0004;
    in.homing = homing_ && u01() < 0.0015;
    if (twist_) {
      if (blackout_ == 0 && u01() < 0.001) {
        blackout_ = 150;
      }
      if (blackout_ > 0) {
        --blackout_;
        in.misses = blackout_ % 5 == 0 ? 1U : 0U;
      } else {
        in.twist = u01() < 0.4;
        if (in.twist) {
          in.vx = maybe_nan(uniform(-2.0, 2.0));
          in.vy = maybe_nan(uniform(-2.0, 2.0));
          in.wz = maybe_nan(uniform(-3.0, 3.0));
        }
        in.misses = u01() < 0.01 ? static_cast<std::uint32_t>(1 + rng_() % 5) : 0U;
      }
    }
    if (reference_ && u01() < 0.05) {
      in.reference = true;
      std::vector<std::string> names;
      for (const auto & j : joints_) {
        if (u01() < 0.5) names.push_back(j);
      }
      if (u01() < 0.1) names.push_back("NOT_A_JOINT");
      std::shuffle(names.begin(), names.end(), rng_);
      in.ref.name = names;
      auto array = [&](double lo, double hi) {
        std::size_t n = names.size();
        if (u01() < 0.2) n = rng_() % (n + 1);
        std::vector<double> a(n);
        for (double & v : a) v = u01() < 0.05 ? std::numeric_limits<double>::quiet_NaN()
                                               : uniform(lo, hi);
        return a;
      };
      in.ref.position = array(-3.0, 3.0);
      in.ref.velocity = array(-30.0, 30.0);
      in.ref.effort = array(-30.0, 30.0);
      in.ref.kp_scale = array(-0.5, 1.5);
      in.ref.kd_scale = array(-0.5, 1.5);
    }
    if (config_ && u01() < 0.0005) {
      in.config = static_cast<int>(rng_() % 3);
    }
  }

private:
  double u01() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double maybe_nan(double v) { return u01() < 0.02 ? std::numeric_limits<double>::quiet_NaN() : v; }

  std::mt19937_64 rng_;
  bool twist_, reference_, homing_;
  std::vector<std::string> joints_;
  bool config_;
  double now_ = 10.0;
  int blackout_ = 0;
};

/// If the adapter publishes the reference sequence in an atomic for update() to poll (a
/// suggested template change), the subscription callback stores it after the hand-over.
template <class A>
auto publish_reference_sequence(A & a, int) -> decltype(a.reference_published_.store(0), void())
{
  a.reference_published_.store(a.pending_reference_.sequence, std::memory_order_release);
}
template <class A>
void publish_reference_sequence(A &, long)
{
}

/// The loans of `names`: one hardware Handle per interface (in `hardware`, which must outlive
/// them) over values[i], and the loaned interface the controller gets.
template <class Loaned, class Values>
std::vector<Loaned> make_handles(
  const std::vector<std::string> & names, Values & values, Handles & hardware)
{
  std::vector<Loaned> handles;
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto [prefix, interface] = split_name(names[i]);
    // the state values are the hardware's: its handles point at them (read-only for states)
    hardware.emplace_back(const_cast<double *>(&values[i]));
    Loaned loaned;
    loaned.prefix = prefix;
    loaned.interface = interface;
    loaned.handle = &hardware.back();
    handles.push_back(std::move(loaned));
  }
  return handles;
}

// ---- drivers: one interface over the three implementations -----------------------------------
// Modes are reported as the core numbers them: 0 INACTIVE, 1 ACTIVE, 2 HOMING.

/// The generated adapter (pasted code) around the generated core. The executor-side steps
/// (service replies, subscription callbacks, parameter watch) replicate the generated
/// callbacks of on_configure(); activate() replicates on_activate().
/// How the state topics are published around the generated cycle: not at all (the bare cycle),
/// one RealtimePublisher per topic (today's), or the one hand-over per cycle (the adapter's).
enum class Publishing : int { kNone = 0, kPerTopic = 1, kHandover = 2 };

template <class R>
class GeneratedDriver
{
public:
  using Adapter = typename R::Adapter;

  explicit GeneratedDriver(const std::vector<double> & state)
  : a_(std::make_unique<Adapter>()), commands_(R::command_names().size(), kSentinel)
  {
    a_->state_interfaces_ = make_handles<StateHandle>(R::state_names(), state, hardware_);
    a_->command_interfaces_ = make_handles<CommandHandle>(R::command_names(), commands_, hardware_);
    typename R::Config config{};
    const char * error = "";
    if (!make_config(R::core_params(kVariants[0]), config, &error)) {
      std::fprintf(stderr, "%s: make_config failed: %s\n", R::kName, error);
      std::abort();
    }
    a_->core_ = typename R::Core(config);
  }

  void activate(double now)
  {
    Adapter & a = *a_;
    a.read_state();  // as on_activate: straight into the core, then reset from a copy
    const auto measured = a.core_.input();
    a.core_.reset(now, measured);
    a.requests_.store(0);
    if constexpr (R::kHasTwist) {
      a.deadline_misses_.store(0);
    }
    a.published_mode_.store(R::Mode::kInactive);
    a.core_.step(now, typename R::Inputs{}, a.commands_);
    a.write_commands(a.commands_);
    a.start_publishing(publishing_, now);  // as on_activate: the topic schedule, the threads
    a.active_.store(true, std::memory_order_release);
  }

  void request(Request r)
  {
    Adapter & a = *a_;
    if (!a.active_.load(std::memory_order_acquire)) return;
    const int which = r == Request::kActivate ? 0 : (r == Request::kEmergency ? 1 : 2);
    const auto [ok, bit] = R::decide(which, a);
    if (ok) a.requests_.fetch_or(bit, std::memory_order_acq_rel);
  }

  void twist(double vx, double vy, double wz)
  {
    if constexpr (R::kHasTwist) {
      Adapter & a = *a_;
      typename Adapter::TwistInput input;
      input.sequence = ++a.twist_sequence_;
      input.twist = {vx, vy, wz};
      a.twist_buffer_.writeFromNonRT(input);
      a.twist_published_.store(input.sequence, std::memory_order_release);
    }
  }

  void deadline(std::uint32_t n)
  {
    if constexpr (R::kHasTwist) {
      a_->deadline_misses_.fetch_add(n, std::memory_order_relaxed);
    }
  }

  void reference(const generic::JointsCommand & msg)
  {
    if constexpr (R::kHasReference) {
      Adapter & a = *a_;
      if (a.applied_reference_sequence_.load(std::memory_order_acquire) ==
          a.pending_reference_.sequence) {
        a.pending_reference_.fields.fill(0);
      }
      merge_reference(
        a.pending_reference_, msg.name, msg.position, msg.velocity, msg.effort, msg.kp_scale,
        msg.kd_scale);
      a.reference_buffer_.writeFromNonRT(a.pending_reference_);
      publish_reference_sequence(a, 0);
    }
  }

  void config(int variant)
  {
    Adapter & a = *a_;
    typename Adapter::ConfigInput input;
    const char * error = "";
    if (!make_config(R::core_params(kVariants[variant]), input.config, &error)) {
      std::fprintf(stderr, "%s: variant %d rejected: %s\n", R::kName, variant, error);
      std::abort();
    }
    input.sequence = a.config_sequence_.fetch_add(1, std::memory_order_relaxed) + 1;
    a.config_buffer_.writeFromNonRT(input);
  }

  void update(double now) { a_->update(rclcpp::Time(now), rclcpp::Duration()); }
  int mode() const { return static_cast<int>(a_->core_.mode()); }
  const std::vector<double> & commands() const { return commands_; }
  const auto & counters() const { return a_->core_.counters(); }
  /// Messages published so far, every topic.
  std::size_t published() const { return a_->published(); }

protected:
  /// How the state topics are published around the cycle (bench::Publishing).
  Publishing publishing_ = Publishing::kNone;

private:
  std::unique_ptr<Adapter> a_;
  std::vector<double> commands_;
  Handles hardware_;  // the hardware's handles behind the loans
};

/// The generated cycle with today's publishing: one realtime_tools RealtimePublisher per topic,
/// each filled in update() (publishers.hpp).
template <class R>
class PerTopicDriver : public GeneratedDriver<R>
{
public:
  explicit PerTopicDriver(const std::vector<double> & state) : GeneratedDriver<R>(state)
  {
    this->publishing_ = Publishing::kPerTopic;
  }
};

/// The generated cycle with its own publishing: one snapshot per cycle handed over to the one
/// publisher thread (core/publish_handover.hpp, the adapter's code).
template <class R>
class HandoverDriver : public GeneratedDriver<R>
{
public:
  explicit HandoverDriver(const std::vector<double> & state) : GeneratedDriver<R>(state)
  {
    this->publishing_ = Publishing::kHandover;
  }
};

template <class R>
class GenericDriver
{
public:
  explicit GenericDriver(const std::vector<double> & state)
  : controller_(R::generic_params(kVariants[0])),
    commands_(R::command_names().size(), kSentinel)
  {
    // The hardware loans what the controller claims; check that it claims exactly what the
    // generated adapter does (the order is irrelevant to a name-based controller).
    const auto claimed_s = controller_.state_interface_names();
    const auto claimed_c = controller_.command_interface_names();
    const auto loaned_s = R::state_names();
    const auto loaned_c = R::command_names();
    using Set = std::set<std::string>;
    if (Set(claimed_s.begin(), claimed_s.end()) != Set(loaned_s.begin(), loaned_s.end()) ||
        claimed_s.size() != loaned_s.size() ||
        Set(claimed_c.begin(), claimed_c.end()) != Set(loaned_c.begin(), loaned_c.end()) ||
        claimed_c.size() != loaned_c.size()) {
      std::fprintf(stderr, "%s: the generic controller claims other interfaces than the "
                   "generated adapter\n", R::kName);
      std::abort();
    }
    states_ = make_handles<StateHandle>(R::state_names(), state, hardware_);
    command_handles_ = make_handles<CommandHandle>(R::command_names(), commands_, hardware_);
  }

  void activate(double now) { controller_.on_activate(states_, command_handles_, now); }
  void request(Request r)
  {
    if (r == Request::kActivate) controller_.activate_service(true);
    else if (r == Request::kEmergency) controller_.emergency_service(true);
    else controller_.homing_service(true);
  }
  void twist(double vx, double vy, double wz) { controller_.twist_callback(vx, vy, wz); }
  void deadline(std::uint32_t n) { controller_.deadline_missed(static_cast<int>(n)); }
  void reference(const generic::JointsCommand & msg) { controller_.joints_reference_callback(msg); }
  void config(int variant) { controller_.parameters_changed(R::generic_params(kVariants[variant])); }
  void update(double now) { controller_.update(now); }
  int mode() const
  {
    const int m = controller_.mode();
    return m == generic::ACTIVE ? 1 : (m == generic::HOMING ? 2 : 0);
  }
  const std::vector<double> & commands() const { return commands_; }
  const generic::Counters & counters() const { return controller_.counters(); }
  std::size_t published() const { return 0; }  // no state topics modelled

private:
  generic::Controller controller_;
  std::vector<double> commands_;
  Handles hardware_;  // the hardware's handles behind the loans
  std::vector<StateHandle> states_;
  std::vector<CommandHandle> command_handles_;
};

template <class R>
class MinimalDriver
{
public:
  explicit MinimalDriver(const std::vector<double> & state)
  : m_(std::make_unique<minimal::Omniquad>()), commands_(R::command_names().size(), kSentinel)
  {
    m_->states = make_handles<StateHandle>(R::state_names(), state, hardware_);
    m_->commands = make_handles<CommandHandle>(R::command_names(), commands_, hardware_);
  }
  void activate(double now) { m_->activate(now); }
  void request(Request r)
  {
    m_->request(r == Request::kActivate ? minimal::Omniquad::kActivate
                : r == Request::kEmergency ? minimal::Omniquad::kEmergency
                                           : minimal::Omniquad::kHome);
  }
  void twist(double vx, double vy, double wz) { m_->twist(vx, vy, wz); }
  void deadline(std::uint32_t n) { m_->deadline(n); }
  void reference(const generic::JointsCommand & r)
  {
    m_->reference(r.name, r.position, r.velocity, r.effort, r.kp_scale, r.kd_scale);
  }
  void config(int) {}
  void update(double now) { m_->update(now); }
  int mode() const { return m_->mode(); }
  const std::vector<double> & commands() const { return commands_; }
  std::size_t published() const { return 0; }  // no state topics modelled

private:
  std::unique_ptr<minimal::Omniquad> m_;
  std::vector<double> commands_;
  Handles hardware_;  // the hardware's handles behind the loans
};

template <class Driver>
void deliver(Driver & d, const CycleInput & in)
{
  if (in.config >= 0) d.config(in.config);
  if (in.emergency) d.request(Request::kEmergency);
  if (in.activate) d.request(Request::kActivate);
  if (in.homing) d.request(Request::kHoming);
  if (in.reference) d.reference(in.ref);
  if (in.twist) d.twist(in.vx, in.vy, in.wz);
  if (in.misses > 0) d.deadline(in.misses);
}

// ---- registries -------------------------------------------------------------------------------

struct Check
{
  std::string name;
  std::function<bool(std::size_t cycles)> run;
};
/// --only-variant=NAME: register only that variant (no equivalence checks then), e.g. to time
/// a generated tree the generic and minimal controllers no longer match.
inline std::string & only_variant()
{
  static std::string name;
  return name;
}

inline std::vector<Check> & checks()
{
  static std::vector<Check> all;
  return all;
}
struct AllocProbe
{
  std::string name;
  std::function<double(int cycles)> run;  // allocations per cycle over `cycles` timed cycles
};
inline std::vector<AllocProbe> & alloc_probes()
{
  static std::vector<AllocProbe> all;
  return all;
}

// ---- the equivalence check -------------------------------------------------------------------

inline bool same(double a, double b)
{
  return a == b || std::abs(a - b) <= kTolerance || (std::isnan(a) && std::isnan(b));
}

template <class A, class B>
bool compare(
  const char * robot, const char * what, std::size_t cycle, const A & a, const B & b,
  const std::vector<std::string> & names, double & max_diff)
{
  const auto & ca = a.commands();
  const auto & cb = b.commands();
  for (std::size_t k = 0; k < ca.size(); ++k) {
    if (!same(ca[k], cb[k])) {
      std::printf("MISMATCH %s %s cycle %zu %s: %.17g vs %.17g (modes %d, %d)\n", robot, what,
                  cycle, names[k].c_str(), ca[k], cb[k], a.mode(), b.mode());
      return false;
    }
    if (std::isfinite(ca[k])) max_diff = std::max(max_diff, std::abs(ca[k] - cb[k]));
  }
  if (a.mode() != b.mode()) {
    std::printf("MISMATCH %s %s cycle %zu: mode %d vs %d\n", robot, what, cycle, a.mode(),
                b.mode());
    return false;
  }
  return true;
}

inline std::string format_g(double v)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

/// Run generated, generic (and for omniquad the minimal) in lock-step on one randomized input
/// sequence and require equal command arrays after every cycle.
template <class R, bool kWithMinimal>
bool check_equivalence(std::size_t cycles, bool with_config, std::uint64_t seed)
{
  const std::vector<std::string> names = R::command_names();
  std::vector<double> state(R::state_names().size());
  InputGenerator gen(seed, R::kHasTwist, R::kHasReference, R::kHasHoming, R::joint_names(),
                     with_config);
  gen.fill_state(state);
  GeneratedDriver<R> g(state);
  GenericDriver<R> q(state);
  std::unique_ptr<MinimalDriver<R>> m;
  if constexpr (kWithMinimal) m = std::make_unique<MinimalDriver<R>>(state);
  double max_generic = 0.0, max_minimal = 0.0;
  g.activate(gen.now());
  q.activate(gen.now());
  if (m) m->activate(gen.now());
  if (!compare(R::kName, "generated/generic", 0, g, q, names, max_generic)) return false;
  if (m && !compare(R::kName, "generated/minimal", 0, g, *m, names, max_minimal)) return false;
  std::size_t in_mode[3] = {0, 0, 0}, homings = 0, configs = 0, references = 0;
  CycleInput in;
  for (std::size_t c = 1; c <= cycles; ++c) {
    gen.next(in);
    gen.fill_state(state);
    configs += in.config >= 0;
    references += in.reference;
    const int before = g.mode();
    deliver(g, in);
    deliver(q, in);
    if (m) deliver(*m, in);
    g.update(in.now);
    q.update(in.now);
    if (m) m->update(in.now);
    if (!compare(R::kName, "generated/generic", c, g, q, names, max_generic)) return false;
    if (m && !compare(R::kName, "generated/minimal", c, g, *m, names, max_minimal)) return false;
    ++in_mode[g.mode()];
    homings += before == 2 && g.mode() == 1;
  }
  const auto & cg = g.counters();
  const auto & cq = q.counters();
  // The generated core keeps the last finite validity_loss / cycle_duration but does not count
  // them in invalid_state_values (it counts every other field): accept either convention.
  const bool counts_system = cg.invalid_state_values == cq.invalid_state_values;
  if ((!counts_system &&
       cg.invalid_state_values != cq.invalid_state_values - cq.invalid_system_values) ||
      cg.stale_cycles != cq.stale_cycles || cg.rejected_twists != cq.rejected_twists ||
      cg.deadline_misses != cq.deadline_misses) {
    std::printf("MISMATCH %s counters (invalid, stale, rejected, misses) differ: generated "
                "%llu %llu %llu %llu, generic %llu %llu %llu %llu\n", R::kName,
                static_cast<unsigned long long>(cg.invalid_state_values),
                static_cast<unsigned long long>(cg.stale_cycles),
                static_cast<unsigned long long>(cg.rejected_twists),
                static_cast<unsigned long long>(cg.deadline_misses),
                static_cast<unsigned long long>(cq.invalid_state_values),
                static_cast<unsigned long long>(cq.stale_cycles),
                static_cast<unsigned long long>(cq.rejected_twists),
                static_cast<unsigned long long>(cq.deadline_misses));
    return false;
  }
  if (!counts_system && cq.invalid_system_values > 0) {
    std::printf("NOTE %s: the generated core does not count %llu non-finite validity_loss / "
                "cycle_duration values in Counters::invalid_state_values\n", R::kName,
                static_cast<unsigned long long>(cq.invalid_system_values));
  }
  std::printf(
    "CHECK %s %s cycles=%zu ok max_abs_diff_generic=%.3g%s inactive=%zu active=%zu homing=%zu "
    "homings_completed=%zu references=%zu config_changes=%zu invalid_values=%llu "
    "generic_saturated_cycles=%llu generic_stream_loss_ramps=%llu\n",
    R::kName, kWithMinimal ? "generated==generic==minimal" : "generated==generic", cycles,
    max_generic,
    kWithMinimal ? (" max_abs_diff_minimal=" + format_g(max_minimal)).c_str() : "",
    in_mode[0], in_mode[1], in_mode[2], homings, references, configs,
    static_cast<unsigned long long>(cg.invalid_state_values),
    static_cast<unsigned long long>(cq.saturated_cycles),
    static_cast<unsigned long long>(cq.stream_loss_ramps));
  return true;
}

// ---- the timed control cycle ------------------------------------------------------------------

/// kMoving: kActive with a leg joint moving by 0.01 rad every cycle, as under an upstream leg
/// controller: a robot with posture kinematics then re-evaluates J(q) in every cycle.
enum class Scenario { kActive, kHoming, kMoving };

/// Steady state of one scenario: ACTIVE with a fresh twist through the controller's own hand-over
/// every cycle (the path that clamps it and runs the IK), or HOMING (re-armed when it ends).
/// Every cycle the hardware moves one state value. Inputs and the hand-over are the same for all
/// implementations; the loop body is: deliver twist, update(), (re-arm homing).
template <class R, template <class> class Driver>
struct Timed
{
  std::vector<double> state;
  std::unique_ptr<Driver<R>> d;
  std::vector<std::array<double, 3>> twists;
  double now = 100.0;
  std::size_t k = 0, i = 0;
  Scenario scenario;
  std::vector<std::size_t> legs;  // state indices of the joints' positions (kMoving)

  explicit Timed(Scenario sc) : state(R::state_names().size()), scenario(sc)
  {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (double & v : state) v = u(rng);
    for (int n = 0; n < 1024; ++n) twists.push_back({u(rng), u(rng), u(rng)});
    const auto names = R::state_names();
    for (const auto & joint : R::joint_names()) {
      for (std::size_t s = 0; s < names.size(); ++s) {
        if (std::string(names[s]) == std::string(joint) + "/position") legs.push_back(s);
      }
    }
    d = std::make_unique<Driver<R>>(state);
    d->activate(now);
    now += kCycle;
    d->request(Request::kActivate);
    d->update(now);
    now += kCycle;
    if (sc == Scenario::kHoming) {
      d->request(Request::kHoming);
      d->update(now);
      now += kCycle;
    }
  }

  void cycle()
  {
    before_update();
    update();
  }

  /// What reaches the controller before its update(): the hardware's new state, a twist.
  void before_update()
  {
    if (scenario == Scenario::kMoving && !legs.empty()) {
      state[legs[i % legs.size()]] += ((i / legs.size()) & 1U) != 0U ? -0.01 : 0.01;  // no drift
    }
    if constexpr (R::kHasTwist) {
      if (scenario == Scenario::kActive || scenario == Scenario::kMoving) {
        const auto & t = twists[i & 1023];
        d->twist(t[0], t[1], t[2]);
      }
    }
    state[k] += 1e-9;
    if (++k == state.size()) k = 0;
  }

  void update()
  {
    d->update(now);
    now += kCycle;
    if (scenario == Scenario::kHoming && d->mode() != 2) d->request(Request::kHoming);
    ++i;
  }
};

template <class R, template <class> class Driver>
void run_timed(benchmark::State & st, Scenario sc)
{
  Timed<R, Driver> t(sc);
  const std::size_t published = t.d->published();
  const std::size_t before = allocations();
  for (auto _ : st) {
    t.cycle();
    benchmark::ClobberMemory();
  }
  const std::size_t allocs = allocations() - before;
  benchmark::DoNotOptimize(t.d->commands().data());
  st.counters["allocs_per_cycle"] =
    benchmark::Counter(static_cast<double>(allocs) / static_cast<double>(st.iterations()));
  // Back to back the publisher threads cannot keep up: what reached a publisher (paced.hpp
  // publishes every message; here a RealtimePublisher's try-lock fails, the ring is full).
  st.counters["messages_per_cycle"] = benchmark::Counter(
    static_cast<double>(t.d->published() - published) / static_cast<double>(st.iterations()));
  if (sc != Scenario::kHoming && t.d->mode() != 1) st.SkipWithError("left ACTIVE");
}

/// Outside Google Benchmark: warm up, then `cycles` cycles through measured_cycles() (the one
/// function to give callgrind's --toggle-collect), counting allocations.
template <class T>
__attribute__((noinline)) void measured_cycles(T & t, int cycles)
{
  for (int n = 0; n < cycles; ++n) {
    t.cycle();
    benchmark::ClobberMemory();
  }
}

template <class R, template <class> class Driver>
double allocs_per_cycle(Scenario sc, int cycles)
{
  Timed<R, Driver> t(sc);
  for (int n = 0; n < 1000; ++n) t.cycle();  // warm: maps, vectors at their final sizes
  const std::size_t before = allocations();
  measured_cycles(t, cycles);
  return static_cast<double>(allocations() - before) / cycles;
}

template <class R, template <class> class Driver>
void register_variant(const char * variant)
{
  if (!only_variant().empty() && only_variant() != variant) {
    return;
  }
  std::vector<std::pair<const char *, Scenario>> scenarios = {{"active", Scenario::kActive}};
  if (R::kHasHoming) scenarios.push_back({"homing", Scenario::kHoming});
  if (R::kPostureKinematics) scenarios.push_back({"moving", Scenario::kMoving});
  for (const auto & [label, sc] : scenarios) {
    const std::string name = std::string(R::kName) + "/" + label + "/" + variant;
    const Scenario s = sc;
    benchmark::RegisterBenchmark(name.c_str(), [s](benchmark::State & st) {
      run_timed<R, Driver>(st, s);
    })->Unit(benchmark::kNanosecond)->MinWarmUpTime(0.2);
    alloc_probes().push_back({name, [s](int n) { return allocs_per_cycle<R, Driver>(s, n); }});
  }
}

/// The paced run of one variant (paced.hpp), in the active scenario.
template <class R, template <class> class Driver>
void register_paced(const char * variant)
{
  if (!only_variant().empty() && only_variant() != variant) {
    return;
  }
  paced_probes().push_back({std::string(R::kName) + "/paced/" + variant,
                            [](int cycles, std::int64_t pace) {
                              Timed<R, Driver> t(Scenario::kActive);
                              return run_paced(t, cycles, pace);
                            }});
}

/// The minimal controller hard-codes robots/omniquad/robot.yaml: say so precisely when the
/// description (hence the generated core) changed under it.
template <class R>
bool minimal_constants_match()
{
  using M = minimal::Omniquad;
  const typename R::Params p{};
  bool ok = p.wheel_rad == M::kWheelRad && p.driveshaft_x == M::kLx && p.driveshaft_y == M::kLy &&
            p.mecanum_angle == M::kMecanumAngle && p.twist_limit_x == M::kLimitX &&
            p.twist_limit_y == M::kLimitY && p.twist_limit_z == M::kLimitZ &&
            p.input_frequency == 100.0 && p.deadline_misses_to_inactive == M::kMissesToInactive &&
            R::kNumWheels == 4 && R::kNumJoints == 8 &&
            R::state_names().size() == M::kStates && R::command_names().size() == M::kCommands;
  // The homing posture: a waypoint (qm) then the target (qf), quintic, wheels locked.
  const auto & h = p.postures[R::kHomingPosture];
  ok = ok && R::seed_like_homing() && h.duration[0] == M::kPhase1 && h.duration[1] == M::kPhase2;
  for (std::size_t j = 0; ok && j < 8; ++j) {
    ok = h.target[0][j] == M::kQm[j] && h.target[1][j] == M::kQf[j] &&
         R::joint_names()[j] == M::kJointNames[j];
  }
  if (!ok) {
    std::printf("MISMATCH the minimal controller's constants (benchmarks/control_loop/"
                "minimal_omniquad.hpp) no longer match the generated omniquad core; update them "
                "to robots/omniquad/robot.yaml\n");
  } else {
    std::printf("CHECK omniquad minimal constants = generated core constants ok\n");
  }
  return ok;
}

/// Whether the generic controller claims exactly the interfaces the generated adapter does.
template <class R>
bool generic_claims_match()
{
  const generic::Controller c(R::generic_params(kVariants[0]));
  using Set = std::set<std::string>;
  const auto s = c.state_interface_names();
  const auto k = c.command_interface_names();
  const auto ls = R::state_names();
  const auto lk = R::command_names();
  return Set(s.begin(), s.end()) == Set(ls.begin(), ls.end()) && s.size() == ls.size() &&
         Set(k.begin(), k.end()) == Set(lk.begin(), lk.end()) && k.size() == lk.size();
}

template <class R>
void register_robot()
{
  constexpr bool kMinimal = std::char_traits<char>::length(R::kName) == 8 &&
                            std::char_traits<char>::compare(R::kName, "omniquad", 8) == 0;
  register_variant<R, GeneratedDriver>("generated");
  register_variant<R, PerTopicDriver>("per_topic");
  register_variant<R, HandoverDriver>("handover");
  register_paced<R, GeneratedDriver>("generated");
  register_paced<R, PerTopicDriver>("per_topic");
  register_paced<R, HandoverDriver>("handover");
  if constexpr (R::kPostureKinematics) {
    // J(q) follows the perturbed leg positions: the generic and minimal controllers have a
    // constant geometry, so there is nothing to compare with; the generated GoogleTests check
    // J(q) against CasADi. Timed beside its fixed-geometry twin (run.py builds both).
    checks().push_back({std::string(R::kName) + " posture kinematics", [](std::size_t) {
                          std::printf("NOTE %s: posture kinematics, timed only (no constant-"
                                      "geometry equivalent)\n", R::kName);
                          return true;
                        }});
    return;
  }
  // The generic controller drives any number of wheels from its parameters (mecanum positions
  // LF..RH with a middle pair, the differential sides, omni / roller wheels anywhere from their
  // URDF geometry); a robot whose wheels it does not model is timed without it.
  if (!generic::models_wheels(R::generic_params(kVariants[0]))) {
    checks().push_back({std::string(R::kName) + " generic", [](std::size_t) {
                          std::printf("NOTE %s: wheels the generic controller does not model, "
                                      "timed only\n", R::kName);
                          return true;
                        }});
    return;
  }
  if (!generic_claims_match<R>()) {
    // The runtime-configured controller knows four-wheel mecanum, omni and differential
    // bases: a robot it cannot drive (six mecanum wheels) is timed without it.
    checks().push_back({std::string(R::kName) + " generic", [](std::size_t) {
                          std::printf("NOTE %s: the generic controller cannot drive it (other "
                                      "interfaces), timed without it\n", R::kName);
                          return true;
                        }});
    return;
  }
  register_variant<R, GenericDriver>("generic");
  checks().push_back({std::string(R::kName) + " with parameter changes", [](std::size_t n) {
                        return check_equivalence<R, false>(n, true, 1);
                      }});
  if constexpr (kMinimal) {
    checks().push_back({"omniquad minimal constants", [](std::size_t) {
                          return minimal_constants_match<R>();
                        }});
    register_variant<R, MinimalDriver>("minimal");
    checks().push_back({std::string(R::kName) + " three-way", [](std::size_t n) {
                          return check_equivalence<R, true>(n, false, 2);
                        }});
  }
}

}  // namespace bench

#endif  // MULINEX_BENCH__HARNESS_HPP_
