// Small value types of the API: named fields instead of raw arrays.
// All angles in radians, lengths in metres (docs/model.md).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

namespace swashplate {

// Capacities of the fixed-size core (no heap): every array is this long and
// the first servo_count / blades entries are used.
inline constexpr int kMaxServos = 4;
inline constexpr int kMaxBlades = 8;

template <class T> using Vec2 = Eigen::Matrix<T, 2, 1>;
template <class T> using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T> using Vec4 = Eigen::Matrix<T, 4, 1>;
template <class T> using Mat2 = Eigen::Matrix<T, 2, 2>;
template <class T> using Mat3 = Eigen::Matrix<T, 3, 3>;

// One entry per servo (capacity kMaxServos; the model's servo_count are
// used, the rest are zero) and one per blade (capacity kMaxBlades; the
// model's blade count).
template <class T> using ServoVector = Eigen::Matrix<T, kMaxServos, 1>;
template <class T> using BladeVector = Eigen::Matrix<T, kMaxBlades, 1>;

// ---------------------------------------------------------------- casting
// The one conversion of a member to the scalar U (pinocchio's
// cast<NewScalar>()): a floating-point number, an Eigen matrix, a type with
// its own cast<U>(), or a std::array of any of these, element by element
// (cast_into: a C array). Every cast() of the core's types goes member by
// member through it, over the type's one member list (SWASHPLATE_MEMBERS);
// integers, booleans and enumerations are copied as they are.
// (Written without concepts: the Simbody reference compiles params.hpp, and
// so this header, as C++17.)
template <class U, class T, std::enable_if_t<std::is_floating_point_v<T>, int> = 0>
constexpr U cast_to(T x) noexcept {
  return U(x);
}
template <class U, class D>
auto cast_to(const Eigen::MatrixBase<D>& x) noexcept {
  return x.template cast<U>().eval();
}
template <class U, class X, std::enable_if_t<!std::is_base_of_v<Eigen::EigenBase<X>, X>, int> = 0,
          class = decltype(std::declval<const X&>().template cast<U>())>
auto cast_to(const X& x) noexcept {
  return x.template cast<U>();
}
template <class U, class X, std::size_t N>
auto cast_to(const std::array<X, N>& a) noexcept {
  std::array<decltype(cast_to<U>(a[0])), N> o;
  for (std::size_t i = 0; i < N; ++i) o[i] = cast_to<U>(a[i]);
  return o;
}
template <class U, class X, class Y, std::size_t N>
void cast_into(const X (&from)[N], Y (&to)[N]) noexcept {
  for (std::size_t i = 0; i < N; ++i) to[i] = cast_to<U>(from[i]);
}

// Each member as it is: integers, booleans and enumerations copied, C
// arrays element by element, everything else by cast_to.
template <class U, class X, class Y>
void cast_member(const X& from, Y& to) noexcept {
  if constexpr (std::is_integral_v<X> || std::is_enum_v<X>)
    to = from;
  else if constexpr (std::is_array_v<X>)
    cast_into<U>(from, to);
  else
    to = cast_to<U>(from);
}
// Every member of `from` (a std::tie of one object's members) into the same
// member of `to` (the same list on the object in U).
template <class U, class To, class From, std::size_t... I>
void cast_members(To&& to, const From& from, std::index_sequence<I...>) noexcept {
  (cast_member<U>(std::get<I>(from), std::get<I>(to)), ...);
}
template <class U, class To, class From>
void cast_members(To&& to, const From& from) noexcept {
  cast_members<U>(to, from, std::make_index_sequence<std::tuple_size_v<From>>{});
}

// A type's member list, written once: members() ties them in declaration
// order, and the type's cast<U>() (below) converts each one with
// cast_member. A member left out of the list keeps its default in the cast.
#define SWASHPLATE_MEMBERS(...)                                      \
  auto members() noexcept { return std::tie(__VA_ARGS__); }          \
  auto members() const noexcept { return std::tie(__VA_ARGS__); }
// The member list and cast<U>() of a class template Type<S> whose default
// constructor is cheap.
#define SWASHPLATE_CAST_MEMBERS(Type, ...)                                      \
  SWASHPLATE_MEMBERS(__VA_ARGS__)                                               \
  template <class U>                                                            \
  Type<U> cast() const noexcept {                                               \
    Type<U> o;                                                                  \
    ::swashplate::cast_members<U>(o.members(), members());                      \
    return o;                                                                   \
  }

// The member-wise operator== of a type (C++20's defaulted one). Empty under
// C++17, the Simbody reference's standard, which compares no descriptions.
#if __cplusplus >= 202002L
#define SWASHPLATE_MEMBERWISE_EQUAL(Type) bool operator==(const Type&) const = default;
#else
#define SWASHPLATE_MEMBERWISE_EQUAL(Type)
#endif

// N copies of v: a fixed array member with a value in every element (an
// Eigen matrix's own default constructor leaves it uninitialised).
template <class V, std::size_t N>
std::array<V, N> filled(const V& v) noexcept {
  std::array<V, N> a;
  a.fill(v);
  return a;
}

// Which closure of the rotating side to use (docs/model.md, section 3.3).
enum class Closure : unsigned char {
  exact = 0,  // the 3-D closure |E_k - D_k| = l_R, closed form
  paper = 1,  // the paper's planar closure (its eq. 24 and 34); only for the paper's rotor topology
};

// An enumeration's names in every interface (CLI, Python, files) are one
// table by value, k<Enum>Names; to_string(e) is names[e] and from_string its
// inverse, so the names are spelled only there.
template <class E, std::size_t N>
constexpr bool from_names(const char* const (&names)[N], std::string_view name, E& out) noexcept {
  for (std::size_t i = 0; i < N; ++i)
    if (name == names[i]) {
      out = E(i);
      return true;
    }
  return false;  // `out` unchanged
}

inline constexpr const char* kClosureNames[] = {"exact", "paper"};
constexpr const char* to_string(Closure c) noexcept { return kClosureNames[std::size_t(c)]; }
constexpr bool from_string(std::string_view name, Closure& out) noexcept { return from_names(kClosureNames, name, out); }

// Plate pose x = (h, alpha, beta): centre O' = (0, H + h, 0) and
// R_NR = Ry(psi_g) Rz(alpha) Rx(beta) Ry(-psi_g) (psi_g: the guide's azimuth).
// Vectors of pose rates and Jacobian columns use this order.
template <class T>
struct PlatePose {
  T h = T(0);
  T alpha = T(0);
  T beta = T(0);

  Vec3<T> vec() const { return {h, alpha, beta}; }
  static PlatePose from(const Vec3<T>& v) { return {v[0], v[1], v[2]}; }
};

// The pose with the sines and cosines of its angles, so that a chain of
// closed-form steps never recomputes trigonometry.
template <class T>
struct PoseTrig {
  T h, ca, sa, cb, sb;
};

// Servo angles phi_1..phi_n (phi_i > 0 turns servo i's arm right-handed about its axis).
template <class T>
struct ServoAngles {
  ServoVector<T> phi = ServoVector<T>::Zero();
  T& operator[](int i) { return phi[i]; }
  const T& operator[](int i) const { return phi[i]; }
  SWASHPLATE_CAST_MEMBERS(ServoAngles, phi)
  SWASHPLATE_MEMBERWISE_EQUAL(ServoAngles)
};

// The paper's three-point pitch command (docs/model.md, section 4.1).
template <class T>
struct PitchCommand {
  T collective = T(0);  // theta_0: blade-1 pitch a level plate at the same height gives
  T az0 = T(0);         // theta_az0: pitch of blade 1 at rotor azimuth 0
  T az90 = T(0);        // theta_az90: pitch of blade 1 at rotor azimuth 90 deg
};

// The first-harmonic command of flight controllers (docs/model.md, eq. 4.6):
// blade 1's pitch over one revolution has mean `collective` and first harmonic
//   s (lateral cos psi - longitudinal sin psi),
// psi blade 1's own azimuth (its feathering axis's, counter-clockwise from the
// nose seen from above: psi = theta_t + psi_1), s = +1 for a ccw rotor and -1
// for a cw one. With the disc's 90 deg lag behind the pitch, lateral > 0 is a
// right roll (right disc down) and longitudinal > 0 nose up, the flight
// stacks' positive roll and (ArduPilot, PX4) pitch, whichever way the rotor turns.
template <class T>
struct HarmonicCommand {
  T collective = T(0);    // theta_0
  T lateral = T(0);       // roll cyclic: pitch peak at the nose (ccw) or the tail (cw)
  T longitudinal = T(0);  // pitch cyclic: pitch peak at the right (ccw) or the left (cw)
};

// Blade pitches theta_b1..theta_bn_b about the feathering axes (> 0 right-handed about u_k).
template <class T>
struct BladePitch {
  BladeVector<T> theta = BladeVector<T>::Zero();
  T& operator[](int k) { return theta[k]; }
  const T& operator[](int k) const { return theta[k]; }
};

// The paper's tilt angles (docs/model.md, eq. 2.6): the plate's slope along
// the nose direction (sigma_z) and along the left (sigma_x), in {0}.
template <class T>
struct TiltAngles {
  T sigma_z = T(0);
  T sigma_x = T(0);
};

}  // namespace swashplate
