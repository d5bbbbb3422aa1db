// The practical floor for omniquad: one hand-written, hard-coded update() doing the generated
// core's arithmetic and state machine straight from the loaned state handles to the command
// handles, with no intermediate State/Commands structs, no Config indirection and every
// robot constant a literal. It keeps only what any real-time ros2_control controller needs:
// a real-time-safe hand-over (realtime_tools::RealtimeBuffer, atomics), done as leanly as a
// careful hand-writer would: buffers are only read when an atomic sequence number says something
// new arrived, and request/miss counters are only exchanged when non-zero.
//
// The constants are those of robots/omniquad/robot.yaml (as derived from its URDF); the
// benchmark checks them against the generated core before trusting the comparison. No runtime
// parameter changes (the floor has nothing to re-configure).
#ifndef MULINEX_BENCH__MINIMAL_OMNIQUAD_HPP_
#define MULINEX_BENCH__MINIMAL_OMNIQUAD_HPP_

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "ros_fakes.hpp"

namespace minimal
{

class Omniquad
{
public:
  // Layout of the loaned interfaces (the generated adapter's claim order).
  static constexpr int kWheels = 4, kJoints = 8, kMotors = 12, kStates = 88, kCommands = 56;
  // Per wheel: position, velocity, kp_scale, kd_scale (no effort); per joint all five.
  static constexpr int kWheelStride = 4, kJointStride = 5;
  static constexpr double kWheelRad = 0.05, kLx = 0.252043386958, kLy = 0.188;
  static constexpr double kMecanumAngle = 135.0;
  static constexpr double kWheelSign[kWheels] = {-1.0, -1.0, 1.0, 1.0};  // LF LH RF RH
  static constexpr double kSx[kWheels] = {1.0, -1.0, 1.0, -1.0};
  static constexpr double kSy[kWheels] = {1.0, 1.0, -1.0, -1.0};
  static constexpr double kLimitX = 0.5, kLimitY = 0.5, kLimitZ = 1.0;
  static constexpr double kInputPeriod = 1.0 / 100.0;
  static constexpr std::uint32_t kMissesToInactive = 10;
  static constexpr double kLower[kJoints] = {-2.1, -2.6, -2.1, -2.6, -2.1, -2.6, -2.1, -2.6};
  static constexpr double kUpper[kJoints] = {2.1, 2.6, 2.1, 2.6, 2.1, 2.6, 2.1, 2.6};
  static constexpr double kVelLimit = 20.0, kEffLimit = 20.0;
  static constexpr double kPhase1 = 2.0, kPhase2 = 3.0;
  static constexpr double kQm[kJoints] = {0.3, -0.6, -0.3, 0.6, 0.3, -0.6, -0.3, 0.6};
  static constexpr double kQf[kJoints] = {0.5, -1.1, -0.5, 1.1, 0.5, -1.1, -0.5, 1.1};
  static constexpr const char * kJointNames[kJoints] = {"LF_HFE", "LF_KFE", "LH_HFE", "LH_KFE",
                                                        "RF_HFE", "RF_KFE", "RH_HFE", "RH_KFE"};

  enum Mode : std::uint8_t { kInactive = 0, kActive = 1, kHoming = 2 };
  enum Bits : std::uint8_t { kActivate = 1, kEmergency = 2, kHome = 4 };

  struct TwistIn
  {
    std::uint64_t sequence = 0;
    double vx = 0.0, vy = 0.0, wz = 0.0;
  };
  struct RefIn
  {
    std::uint64_t sequence = 0;
    double pos[kJoints] = {}, vel[kJoints] = {}, eff[kJoints] = {}, kp[kJoints] = {},
           kd[kJoints] = {};
    std::uint8_t fields[kJoints] = {};
  };

  std::vector<bench::StateHandle> states;
  std::vector<bench::CommandHandle> commands;

  Omniquad()
  {
    const double angle = kMecanumAngle * 3.14159265358979323846 / 180.0;
    const double k = -std::cos(angle) / std::sin(angle);
    const double arm = kLy + k * kLx;
    for (int i = 0; i < kWheels; ++i) {
      const double s = kWheelSign[i];
      ik_[i][0] = s / kWheelRad;
      ik_[i][1] = -s * kSx[i] * kSy[i] * k / kWheelRad;
      ik_[i][2] = -s * kSy[i] * arm / kWheelRad;
    }
  }

  // ---- executor side ------------------------------------------------------------------------
  void request(std::uint8_t bit)
  {
    if (!active_.load(std::memory_order_acquire)) return;
    const std::uint8_t m = published_mode_.load(std::memory_order_acquire);
    const bool ok = bit == kEmergency || (bit == kActivate && m == kInactive) ||
                    (bit == kHome && m != kHoming);
    if (ok) requests_.fetch_or(bit, std::memory_order_acq_rel);
  }
  void twist(double vx, double vy, double wz)
  {
    TwistIn in;
    in.sequence = ++twist_sequence_;
    in.vx = vx;
    in.vy = vy;
    in.wz = wz;
    twist_buffer_.writeFromNonRT(in);
    twist_seq_atomic_.store(in.sequence, std::memory_order_release);
  }
  void deadline(std::uint32_t n) { misses_.fetch_add(n, std::memory_order_relaxed); }
  void reference(
    const std::vector<std::string> & names, const std::vector<double> & p,
    const std::vector<double> & v, const std::vector<double> & e, const std::vector<double> & kp,
    const std::vector<double> & kd)
  {
    if (applied_ref_atomic_.load(std::memory_order_acquire) == pending_ref_.sequence) {
      std::fill(std::begin(pending_ref_.fields), std::end(pending_ref_.fields), 0);
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      int j = 0;
      while (j < kJoints && names[i] != kJointNames[j]) ++j;
      if (j == kJoints) continue;
      auto take = [&](const std::vector<double> & a, double * into, std::uint8_t bit) {
        if (i < a.size() && std::isfinite(a[i])) {
          into[j] = a[i];
          pending_ref_.fields[j] = static_cast<std::uint8_t>(pending_ref_.fields[j] | bit);
        }
      };
      take(p, pending_ref_.pos, 1);
      take(v, pending_ref_.vel, 2);
      take(e, pending_ref_.eff, 4);
      take(kp, pending_ref_.kp, 8);
      take(kd, pending_ref_.kd, 16);
    }
    ++pending_ref_.sequence;
    ref_buffer_.writeFromNonRT(pending_ref_);
    ref_seq_atomic_.store(pending_ref_.sequence, std::memory_order_release);
  }

  // ---- real-time side -----------------------------------------------------------------------
  void activate(double now)
  {
    for (int i = 0; i < kStates; ++i) last_[i] = 0.0;
    sample();
    hold_measured();
    twist_[0] = twist_[1] = twist_[2] = 0.0;
    last_twist_time_ = -std::numeric_limits<double>::infinity();
    mode_ = kInactive;
    requests_.store(0);
    misses_.store(0);
    published_mode_.store(kInactive);
    update(now);
    active_.store(true, std::memory_order_release);
  }

  void update(double now)
  {
    sample();
    const std::uint8_t req = requests_.load(std::memory_order_relaxed) != 0
                               ? requests_.exchange(0, std::memory_order_acq_rel)
                               : std::uint8_t{0};
    const TwistIn * tw = nullptr;
    if (twist_seq_atomic_.load(std::memory_order_acquire) != applied_twist_) {
      tw = twist_buffer_.readFromRT();
    }
    const bool has_twist = tw != nullptr && tw->sequence != applied_twist_;
    if (has_twist) applied_twist_ = tw->sequence;
    const std::uint32_t misses = misses_.load(std::memory_order_relaxed) != 0
                                   ? misses_.exchange(0, std::memory_order_acq_rel)
                                   : 0U;
    const RefIn * ref = nullptr;
    if (ref_seq_atomic_.load(std::memory_order_acquire) != applied_ref_) {
      ref = ref_buffer_.readFromRT();
      applied_ref_atomic_.store(ref->sequence, std::memory_order_release);
    }

    if (req & kEmergency) {
      mode_ = kInactive;
    } else {
      if ((req & kActivate) && mode_ == kInactive) {
        mode_ = kActive;
        hold_measured();
        twist_[0] = twist_[1] = twist_[2] = 0.0;
        last_twist_time_ = -std::numeric_limits<double>::infinity();
        consecutive_ = 0;
      }
      if ((req & kHome) && mode_ != kHoming) {
        const bool active = mode_ == kActive;  // from the last command, else the measurement
        mode_ = kHoming;
        homing_start_ = now;
        for (int j = 0; j < kJoints; ++j) {
          from_[j] = std::min(std::max(active ? ref_pos_[j] : last_[(kWheels + j) * 6], kLower[j]), kUpper[j]);
        }
        for (int i = 0; i < kWheels; ++i) lock_[i] = last_[i * 6];
      }
    }
    if (has_twist) {
      if (std::isfinite(tw->vx) && std::isfinite(tw->vy) && std::isfinite(tw->wz)) {
        twist_[0] = std::min(std::max(tw->vx, -kLimitX), kLimitX);
        twist_[1] = std::min(std::max(tw->vy, -kLimitY), kLimitY);
        twist_[2] = std::min(std::max(tw->wz, -kLimitZ), kLimitZ);
        last_twist_time_ = now;
        consecutive_ = 0;
      }
    }
    if (misses > 0) {
      consecutive_ += misses;
      if (mode_ == kActive && consecutive_ >= kMissesToInactive) mode_ = kInactive;
    }
    if (ref != nullptr && ref->sequence != applied_ref_) {
      applied_ref_ = ref->sequence;
      if (mode_ == kActive) {
        for (int j = 0; j < kJoints; ++j) {
          const std::uint8_t f = ref->fields[j];
          if (f & 1) ref_pos_[j] = ref->pos[j];
          if (f & 2) ref_vel_[j] = ref->vel[j];
          if (f & 4) ref_eff_[j] = ref->eff[j];
          if (f & 8) ref_kp_[j] = ref->kp[j];
          if (f & 16) ref_kd_[j] = ref->kd[j];
        }
      }
    }

    bench::CommandHandle * c = commands.data();
    if (mode_ == kActive) {
      const double age = now - last_twist_time_;
      if (!(age >= 0.0 && age <= static_cast<double>(kMissesToInactive) * kInputPeriod)) {
        twist_[0] = twist_[1] = twist_[2] = 0.0;
      }
      for (int i = 0; i < kWheels; ++i) {
        put(c[i * kWheelStride + 0], last_[i * 6]);
        put(c[i * kWheelStride + 1], ik_[i][0] * twist_[0] + ik_[i][1] * twist_[1] + ik_[i][2] * twist_[2]);
        
        put(c[i * kWheelStride + 2], 0.0);
        put(c[i * kWheelStride + 3], 1.0);
      }
      for (int j = 0; j < kJoints; ++j) {
        const int m = kWheels * kWheelStride + j * kJointStride;
        put(c[m + 0], std::min(std::max(ref_pos_[j], kLower[j]), kUpper[j]));
        put(c[m + 1], std::min(std::max(ref_vel_[j], -kVelLimit), kVelLimit));
        put(c[m + 2], std::min(std::max(ref_eff_[j], -kEffLimit), kEffLimit));
        put(c[m + 3], std::min(std::max(ref_kp_[j], 0.0), 1.0));
        put(c[m + 4], std::min(std::max(ref_kd_[j], 0.0), 1.0));
      }
    } else if (mode_ == kHoming) {
      const double elapsed = std::max(0.0, now - homing_start_);
      const bool done = !(elapsed < kPhase1 + kPhase2);
      const bool first = !done && elapsed < kPhase1;
      const double duration = first ? kPhase1 : kPhase2;
      const double s =
        done ? 1.0 : std::min(std::max((first ? elapsed : elapsed - kPhase1) / duration, 0.0), 1.0);
      const double b = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
      const double br = 30.0 * s * s * (1.0 - s) * (1.0 - s);
      for (int i = 0; i < kWheels; ++i) {
        put(c[i * kWheelStride + 0], lock_[i]);
        put(c[i * kWheelStride + 1], 0.0);
        
        put(c[i * kWheelStride + 2], 1.0);
        put(c[i * kWheelStride + 3], 1.0);
      }
      for (int j = 0; j < kJoints; ++j) {
        const double from = first ? from_[j] : kQm[j];
        const double to = first ? kQm[j] : kQf[j];
        const int m = kWheels * kWheelStride + j * kJointStride;
        put(c[m + 0],
          done ? kQf[j] : std::min(std::max(from + (to - from) * b, kLower[j]), kUpper[j]));
        put(c[m + 1],
          done ? 0.0 : std::min(std::max((to - from) * br / duration, -kVelLimit), kVelLimit));
        put(c[m + 2], 0.0);
        put(c[m + 3], 1.0);
        put(c[m + 4], 1.0);
      }
      if (done) {
        mode_ = kActive;
        for (int j = 0; j < kJoints; ++j) {
          ref_pos_[j] = kQf[j];
          ref_vel_[j] = ref_eff_[j] = 0.0;
          ref_kp_[j] = ref_kd_[j] = 1.0;
        }
        twist_[0] = twist_[1] = twist_[2] = 0.0;
        last_twist_time_ = -std::numeric_limits<double>::infinity();
        consecutive_ = 0;  // misses while homing do not count
      }
    } else {
      for (int i = 0; i < kWheels; ++i) {
        put(c[i * kWheelStride + 0], 0.0);
        put(c[i * kWheelStride + 1], 0.0);
        put(c[i * kWheelStride + 2], 0.0);
        put(c[i * kWheelStride + 3], 1.0);
      }
      for (int j = 0; j < kJoints; ++j) {
        const int m = kWheels * kWheelStride + j * kJointStride;
        put(c[m + 0], 0.0);
        put(c[m + 1], 0.0);
        put(c[m + 2], 0.0);
        put(c[m + 3], 0.0);
        put(c[m + 4], 1.0);
      }
    }
    published_mode_.store(mode_, std::memory_order_release);
  }

  int mode() const { return mode_; }

private:
  /// A loaned command write (Jazzy: try-locked; a refused write is retried next cycle).
  static void put(bench::CommandHandle & c, double value) { (void)c.set_value(value); }

  void sample()
  {
    const bench::StateHandle * s = states.data();
    for (int i = 0; i < kStates; ++i) {
      const double v = s[i].get_value();  // NaN when the try-lock fails
      if (std::isfinite(v)) last_[i] = v;
    }
  }
  void hold_measured()
  {
    for (int j = 0; j < kJoints; ++j) {
      ref_pos_[j] = std::min(std::max(last_[(kWheels + j) * 6], kLower[j]), kUpper[j]);
      ref_vel_[j] = ref_eff_[j] = 0.0;
      ref_kp_[j] = ref_kd_[j] = 1.0;
    }
  }

  double ik_[kWheels][3] = {};
  double last_[kStates] = {};
  std::uint8_t mode_ = kInactive;
  double twist_[3] = {};
  double last_twist_time_ = -std::numeric_limits<double>::infinity();
  std::uint32_t consecutive_ = 0;
  double ref_pos_[kJoints] = {}, ref_vel_[kJoints] = {}, ref_eff_[kJoints] = {},
         ref_kp_[kJoints] = {}, ref_kd_[kJoints] = {};
  double homing_start_ = 0.0, from_[kJoints] = {}, lock_[kWheels] = {};
  std::uint64_t applied_twist_ = 0, applied_ref_ = 0, twist_sequence_ = 0;

  std::atomic<std::uint8_t> requests_{0};
  std::atomic<std::uint8_t> published_mode_{kInactive};
  std::atomic<bool> active_{false};
  std::atomic<std::uint32_t> misses_{0};
  std::atomic<std::uint64_t> applied_ref_atomic_{0};
  std::atomic<std::uint64_t> twist_seq_atomic_{0};
  std::atomic<std::uint64_t> ref_seq_atomic_{0};
  realtime_tools::RealtimeBuffer<TwistIn> twist_buffer_;
  realtime_tools::RealtimeBuffer<RefIn> ref_buffer_;
  RefIn pending_ref_{};
};

}  // namespace minimal

#endif  // MULINEX_BENCH__MINIMAL_OMNIQUAD_HPP_
