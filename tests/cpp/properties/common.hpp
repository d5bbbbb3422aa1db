// Shared by the property harness and the allocation check: includes the robot's core
// (selected by the MULINEX_* macros the CMakeLists.txt passes), what it has (its features.hpp), and a
// small seeded random number generator.
#ifndef MULINEX_PROPERTIES__COMMON_HPP_
#define MULINEX_PROPERTIES__COMMON_HPP_

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#if !defined(MULINEX_NAMESPACE) || !defined(MULINEX_CORE_HEADER) || !defined(MULINEX_ROBOT)
#error \
  "compile with -DMULINEX_NAMESPACE=<robot>_controller -DMULINEX_CORE_HEADER=\"<robot>_controller/core.hpp\" -DMULINEX_ROBOT=\"<robot>\""
#endif
#include MULINEX_CORE_HEADER

namespace MULINEX_NAMESPACE
{
// Stand-ins for what a core without joints, wheels, postures or a safety supervisor does not
// declare. The harness lives in <ns>::core::props, so unqualified lookup finds the core's own
// declarations first and these only when the core has none (then the counts are 0 and the
// feature flags below keep the code that would use them from being instantiated).
inline constexpr std::array<double, 0> kLowerLimit{};
inline constexpr std::array<double, 0> kUpperLimit{};
inline constexpr std::array<double, 0> kVelocityLimit{};
inline constexpr std::array<double, 0> kEffortLimit{};
inline constexpr std::array<double, 0> kWheelVelocityLimit{};
inline constexpr std::array<double, 0> kWheelSaturationLimit{};
inline constexpr double kMaxLimitPeriod = 0.0;  // core/motion_limits.hpp (a core without one)
inline constexpr std::uint8_t kRefPosition = 1U;
inline constexpr std::uint8_t kRefVelocity = 2U;
inline constexpr std::uint8_t kRefEffort = 4U;
inline constexpr std::uint8_t kRefKpScale = 8U;
inline constexpr std::uint8_t kRefKdScale = 16U;
inline constexpr std::uint8_t kWheelVelocity = 1U;
inline constexpr std::uint8_t kWheelKpScale = 2U;
inline constexpr std::uint8_t kWheelKdScale = 4U;
// wheels.kinematics: posture (core/posture_kinematics.hpp); a core without it never calls these.
inline constexpr double kPostureThreshold = 0.0;
struct PostureKinematics
{
  struct
  {
    std::array<std::array<double, 3>, 0> ik{};
  } kin;
  bool conditioned = true;
};
template <class Q, class K>
bool evaluate_posture_kinematics(const Q & /*q*/, double /*radius*/, K & /*out*/)
{
  return false;
}
// Request bits a robot without wheel modes does not have: unknown to it, so ignored.
inline constexpr std::uint32_t kRequestWheelModeIk = 4U;
inline constexpr std::uint32_t kRequestWheelModeDirect = 8U;
enum class WheelMode : std::uint8_t
{
  kIk = 0,
  kDirect = 1,
};
enum class WheelSaturation : std::uint8_t
{
  kScaleTwist = 0,
  kClampWheels = 1,
};
enum class SafetyState : std::uint8_t
{
  kNormal = 0,
  kWarning = 1,
  kCritical = 2,
  kDamping = 3,
  kStopped = 4,
};
enum class CriticalStrategy : std::uint8_t
{
  kDamping = 0,
  kDefaultConfig = 1,
  kStop = 2,
};
enum class OdometrySource : std::uint8_t
{
  kPosition = 0,
  kVelocity = 1,
  kOpenLoop = 2,
};
enum class Profile : std::uint8_t
{
  kCosine = 0,
  kQuintic = 1,
};
inline constexpr std::size_t kNumPostures = 0;
inline constexpr std::size_t kMaxSegments = 1;
struct PostureShape
{
  const char * name;
  const char * service;
  std::size_t segments;
  Profile profile;
  bool lock_wheels;
  std::array<std::array<bool, 0>, 1> moves;
  const char * accepted;
};
inline constexpr std::array<PostureShape, 0> kPostures{};
/// Bit 8 + i: the layout of the cores that have postures (an unknown bit to the others).
constexpr std::uint32_t posture_request(std::size_t index)
{
  return 1U << (8U + index);
}

namespace core::props
{
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kControlPeriod = 0.002;  // controller_manager update rate 500 Hz

// What this robot's core has: the generator's decisions (core/features.hpp), never guessed.
namespace features = ::MULINEX_NAMESPACE::core::features;

struct NoUpdate
{
  std::uint64_t sequence = 0;
};
template <class In, class = void>
struct ReferenceOf
{
  using type = NoUpdate;
};
template <class In>
struct ReferenceOf<In, std::void_t<decltype(std::declval<In &>().reference)>>
{
  using type = std::remove_cv_t<std::remove_pointer_t<decltype(std::declval<In &>().reference)>>;
};
template <class In, class = void>
struct WheelCommandOf
{
  using type = NoUpdate;
};
template <class In>
struct WheelCommandOf<In, std::void_t<decltype(std::declval<In &>().wheel_command)>>
{
  using type =
    std::remove_cv_t<std::remove_pointer_t<decltype(std::declval<In &>().wheel_command)>>;
};

/// The robot's sizes, short: wheels, joints, motors (wheels then joints), distributors, postures.
inline constexpr std::size_t W = kNumWheels;
inline constexpr std::size_t J = kNumJoints;
inline constexpr std::size_t M = kNumMotors;
inline constexpr std::size_t D = kNumDistributors;
inline constexpr std::size_t P = kNumPostures;

/// The core's types and what this robot has, for the harness, its model and the allocation
/// check.
template <class CoreT, class ConfigT, class ParamsT, class StateT, class InputsT, class CommandsT>
struct Types
{
  using Core = CoreT;
  using Config = ConfigT;
  using Params = ParamsT;
  using State = StateT;
  using Inputs = InputsT;
  using Commands = CommandsT;
  using Reference = typename ReferenceOf<InputsT>::type;
  using WheelCommand = typename WheelCommandOf<InputsT>::type;
  static constexpr bool kIk = features::kTwist;
  static constexpr bool kMotionLimits = features::kMotionLimits;  // wheels.motion_limits
  static constexpr bool kJoints = features::kJoints;
  static constexpr bool kWheelCommands = features::kWheels;
  static constexpr bool kWheelModes = features::kWheelModes;
  static constexpr bool kPostures = features::kPostures;
  static constexpr bool kPostureKinematics = features::kPostureKinematics;  // J(q)
  static constexpr bool kSafety = features::kSafety;
  static constexpr bool kHeartbeat = features::kSafety;
  static constexpr bool kStrategyJoints = features::kSafetyStrategy;  // damping exists
  static constexpr bool kTemperature = features::kTelemetry;
  static constexpr bool kVoltage = features::kTelemetry;
  static constexpr bool kSim = features::kSim;
  static constexpr bool kPoseOdometry = features::kPoseOdometry;  // the SE(2) pose, covariances
  static_assert(kJoints == (J > 0), "joint references exist iff the robot has joints");
  static_assert(kWheelCommands == (W > 0), "direct wheel commands exist iff the robot has wheels");
  static_assert(W + J == M, "motors are wheels then joints");
  static_assert(!kPostures || kJoints, "postures move joints");
  static_assert(kWheelModes == (kIk && W > 0), "wheel modes exist iff the wheels have an IK");
};

/// The blend of a posture or strategy segment is the cosine one (either enum type).
template <class P>
constexpr bool is_cosine(P profile)
{
  return profile == P::kCosine;
}

// ---------------------------------------------------------------------------------------------
// Random numbers: SplitMix64 (tiny, fast, and every sequence gets its own seed).
class Rng
{
public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next()
  {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30U)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27U)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31U);
  }
  double uniform() { return static_cast<double>(next() >> 11U) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : next() % n; }
  bool chance(double p) { return uniform() < p; }
  template <class T, std::size_t N>
  const T & pick(const std::array<T, N> & a)
  {
    return a[static_cast<std::size_t>(below(N))];
  }

private:
  std::uint64_t state_;
};

}  // namespace core::props
}  // namespace MULINEX_NAMESPACE

#endif  // MULINEX_PROPERTIES__COMMON_HPP_
