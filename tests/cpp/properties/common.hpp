// Shared by the property harness and the allocation check: includes the robot's core
// (selected by the MULINEX_* macros the CMakeLists.txt passes), detects what it has, and a
// small seeded random number generator.
#ifndef MULINEX_PROPERTIES__COMMON_HPP_
#define MULINEX_PROPERTIES__COMMON_HPP_

#include <array>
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
// Stand-ins for what a core without joints does not declare. The harness lives in
// <ns>::core::props, so unqualified lookup finds the core's own declarations first and these
// only when the core has none (then kNumJoints == 0 and they are never indexed).
inline constexpr std::array<double, 0> kLowerLimit{};
inline constexpr std::array<double, 0> kUpperLimit{};
inline constexpr std::array<double, 0> kVelocityLimit{};
inline constexpr std::array<double, 0> kEffortLimit{};
inline constexpr std::uint8_t kRefPosition = 1U;
inline constexpr std::uint8_t kRefVelocity = 2U;
inline constexpr std::uint8_t kRefEffort = 4U;
inline constexpr std::uint8_t kRefKpScale = 8U;
inline constexpr std::uint8_t kRefKdScale = 16U;

namespace core::props
{
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kControlPeriod = 0.002;  // controller_manager update rate 500 Hz

// ---------------------------------------------------------------------------------------------
// Feature detection: what this robot's core has (members are detected, never named directly).
#define MULINEX_DETECT(NAME, EXPR)                             \
  template <class T, class = void>                             \
  struct NAME : std::false_type                                \
  {                                                            \
  };                                                           \
  template <class T>                                           \
  struct NAME<T, std::void_t<decltype(EXPR)>> : std::true_type \
  {                                                            \
  }
MULINEX_DETECT(HasTwist, std::declval<T &>().has_twist);
MULINEX_DETECT(HasReference, std::declval<T &>().reference);
MULINEX_DETECT(HasHoming, std::declval<T &>().homing_qf);
MULINEX_DETECT(HasSimEffort, std::declval<T &>().sim_effort);
MULINEX_DETECT(HasSimGains, std::declval<T &>().sim_kp);
MULINEX_DETECT(HasMecanum, std::declval<T &>().driveshaft_x);
MULINEX_DETECT(HasTrackWidth, std::declval<T &>().track_width);
#undef MULINEX_DETECT

struct NoReference
{
  std::uint64_t sequence = 0;
};
template <class In, class = void>
struct ReferenceOf
{
  using type = NoReference;
};
template <class In>
struct ReferenceOf<In, std::void_t<decltype(std::declval<In &>().reference)>>
{
  using type = std::remove_cv_t<std::remove_pointer_t<decltype(std::declval<In &>().reference)>>;
};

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
