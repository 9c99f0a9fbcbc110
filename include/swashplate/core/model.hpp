// The constant model (pinocchio-style): a mechanism description turned, once,
// into the vectors every real-time call needs, in the working scalar T.
//
// Every point and direction is stored in the *guide frame* {G}: {0} turned by
// -psi_g about Y0, so that the anti-rotation guide sits at azimuth 0 and the
// plate's orientation is Rz(alpha) Rx(beta) there (docs/model.md, eq. 2.2).
// Heights, the pose, servo angles, blade pitches and every generalised force
// are the same in both frames; geom::to_world() (core/geometry.hpp) turns a {G}
// vector back.
#pragma once

#include "swashplate/core/params.hpp"
#include "swashplate/core/status.hpp"

namespace swashplate {

// One servo, precomputed from its description (docs/model.md, eq. 2.3-2.4):
// C(phi) = centre + cos(phi) u + sin(phi) w, with u the arm's part normal to
// the axis and w = axis x u.
template <class T>
struct ServoModel {
  Vec3<T> pivot = Vec3<T>::Zero(), axis = Vec3<T>::Zero();  // A_i, a_i
  Vec3<T> centre = Vec3<T>::Zero();  // K_i = A_i + (a_i . c_i) a_i: the centre of the arm ball's circle
  Vec3<T> u = Vec3<T>::Zero(), w = Vec3<T>::Zero();  // the circle's radius vectors at phi = 0 and 90 deg
  T radius2 = T(0);      // |u|^2
  Vec3<T> ball = Vec3<T>::Zero();  // b_i: the plate's ball in the plate frame of {G}
  T rod = T(0), rod2 = T(0);  // l_i, l_i^2
  T branch = T(1);       // +1 or -1: the working solution of the closure (docs/model.md, eq. 2.5)
  T travel_min = T(0), travel_max = T(0);
  T phi_ref = T(0);      // the working angle at the design pose
  // Mass data: CoM = centre_m + cos(phi) u_m + sin(phi) w_m.
  T mass = T(0), inertia = T(0);  // mass, moment about the CoM parallel to the axis
  Vec3<T> centre_m = Vec3<T>::Zero(), u_m = Vec3<T>::Zero(), w_m = Vec3<T>::Zero();
  T rod_mass = T(0);

  SWASHPLATE_CAST_MEMBERS(ServoModel, pivot, axis, centre, u, w, radius2, ball, rod, rod2, branch,
                          travel_min, travel_max, phi_ref, mass, inertia, centre_m, u_m, w_m,
                          rod_mass)
  bool operator==(const ServoModel&) const = default;
};

// Body inertia as a symmetric tensor in the frame the body's rotation matrix
// maps from (principal moments turned into {G} conventions at build time).
template <class T>
struct BodyInertia {
  T mass = T(0);
  Vec3<T> com = Vec3<T>::Zero();  // in the body frame
  Mat3<T> tensor = Mat3<T>::Zero();  // about the CoM, body frame
  bool empty() const { return mass == T(0) && tensor.isZero(T(0)); }  // exactly (isZero() alone tolerates 1e-5 in float)
  bool diagonal() const { return tensor(0, 1) == T(0) && tensor(0, 2) == T(0) && tensor(1, 2) == T(0); }

  SWASHPLATE_CAST_MEMBERS(BodyInertia, mass, com, tensor)
  bool operator==(const BodyInertia&) const = default;
};

template <class T>
struct RotorModel {
  using V = Vec3<T>;
  int blades = 2;
  T hub_height = T(0);     // H_R
  RingYaw ring_yaw = RingYaw::relative;
  // Blade k's azimuth in {G} is theta_t + offset_k: offset_k = 2 pi (k-1)/n_b - psi_g.
  T offset_c[kMaxBlades] = {}, offset_s[kMaxBlades] = {};
  // The ring's ball of blade k: relative: D_k = O' + R_NR Ry(theta_t + offset_k) ring_ball;
  // driver: D_k = O' + Ry(theta_t + driver_offset) Rz(a) Rx(b) driver_ball[k].
  V ring_ball = V::Zero();
  std::array<V, kMaxBlades> driver_ball = filled<V, kMaxBlades>(V::Zero());
  T driver_c = T(1), driver_s = T(0);  // cos, sin of driver_offset = psi_d - psi_g
  // Blade 1's horn at theta_t = 0 split along its feathering axis:
  // Rot(u, theta) E^0 = horn_par + cos(theta) horn_u + sin(theta) horn_w.
  V axis = V::Zero();      // u
  Mat3<T> axis_cross = Mat3<T>::Zero(), axis_cross2 = Mat3<T>::Zero();  // [u]x and [u]x^2 (the grip's Rodrigues rotation)
  V horn_par = V::Zero(), horn_u = V::Zero(), horn_w = V::Zero();
  T horn_radius2 = T(0);   // |horn_u|^2
  T link = T(0), link2 = T(0);  // l_R, l_R^2
  T branch = T(1);         // +1 or -1: the working solution of the blade closure
  T level_root = T(1);     // +1 or -1: which root of the collective's quadratic in h is the working one
  // True for the paper's rotor topology (2 blades, u = e_z, horn and ring ball
  // along the blade's radial at theta_t = 0): the `paper` closure applies.
  bool paper_topology = false;
  T paper_horn = T(0), paper_ring = T(0);  // L_R, r_R of that topology
  // The mixer's closed form applies (relative ring, blade 1's ring ball on the
  // guide's radial): theta_az0 then fixes alpha alone.
  bool separable = false;
  T az0_sign = T(1), az90_sign = T(1);  // branches of that closed form
  // Blade 1 at the two command azimuths (theta_t = 0 and 90 deg) for the
  // mixer: Ry(psi_j) horn_par, Ry(psi_j) horn_u, Ry(psi_j) horn_w, Ry(psi_j) D^R.
  std::array<V, 2> cmd_horn_par = filled<V, 2>(V::Zero()), cmd_horn_u = filled<V, 2>(V::Zero()),
                   cmd_horn_w = filled<V, 2>(V::Zero()), cmd_ring_ball = filled<V, 2>(V::Zero());
  // Which way the rotor turns: s = +1 ccw, -1 cw (blade 1 extends along s u).
  T rotation_sign = T(1);
  // The first-harmonic command's basis (docs/model.md, eq. 4.6): with psi_1
  // blade 1's azimuth at theta_t = 0 in {0}, harmonic_c = s cos psi_1 and
  // harmonic_s = s sin psi_1.
  T harmonic_c = T(1), harmonic_s = T(0);
  // Mass data.
  BodyInertia<T> ring, grip, blade;
  T link_mass = T(0);

  SWASHPLATE_CAST_MEMBERS(RotorModel, blades, hub_height, ring_yaw, offset_c, offset_s, ring_ball,
                          driver_ball, driver_c, driver_s, axis, axis_cross, axis_cross2, horn_par,
                          horn_u, horn_w, horn_radius2, link, link2, branch, level_root,
                          paper_topology, paper_horn, paper_ring, separable, az0_sign, az90_sign,
                          cmd_horn_par, cmd_horn_u, cmd_horn_w, cmd_ring_ball, rotation_sign,
                          harmonic_c, harmonic_s, ring, grip, blade, link_mass)
  bool operator==(const RotorModel&) const = default;
};

struct ModelNoInit {};

template <class T>
struct Model {
  int servo_count = 3;
  ServoModel<T> servo[kMaxServos];
  T H = T(0);                // plate centre height at the design pose
  T guide_c = T(1), guide_s = T(0);  // cos, sin of psi_g ({G} -> {0})
  BodyInertia<T> plate;
  RotorModel<T> rotor;
  T gravity = T(0);
  // Scales of the singularity checks: the shortest pushrod, arm and plate radius.
  T scale_rod = T(0), scale_arm = T(0), scale_plate = T(0);
  ServoAngles<T> phi_ref;    // the working servo angles at the design pose
  bool has_mass_data = true;
  // False when the description failed its checks: every call then returns
  // Error::invalid_model instead of computing with impossible data.
  bool valid = false;

  Model() : Model(Params{}) {}
  // Built in double, then cast (a float model keeps the accuracy of the
  // double construction). Check `valid`; build_model() says why not.
  explicit Model(const Params& p);
  // Every member at its default (zero, no mechanism): for a model that is
  // built or cast into next.
  explicit Model(ModelNoInit) noexcept {}

  // The same model in another scalar (no validation, no allocation), each
  // member by its own cast().
  SWASHPLATE_MEMBERS(servo_count, servo, H, guide_c, guide_s, plate, rotor, gravity, scale_rod,
                     scale_arm, scale_plate, phi_ref, has_mass_data, valid)
  template <class U>
  Model<U> cast() const noexcept;
  bool operator==(const Model&) const = default;
};

// What is wrong with a description (build_model's findings). `key` is an
// entry of ParamKey (core/param_keys.def); `index` the servo number (1..4)
// for servo keys, else 0; `component` 0..2 for one element of a vector key
// (-1: the whole key); `amount` a signed amount where one exists (a rod's
// length mismatch in m, > 0 too long; a vector's norm; a count).
enum class ParamKey : std::uint8_t {
#define SWASHPLATE_PARAM_KEY(id, table, name, kind, unit, meaning) id,
#include "swashplate/core/param_keys.def"
#undef SWASHPLATE_PARAM_KEY
};

enum class ParamProblem : std::uint8_t {
  not_finite,        // NaN or infinite
  not_positive,      // must be > 0
  negative,          // must be >= 0
  not_unit,          // a direction that is not a unit vector (amount: its norm)
  parallel,          // a lever along its own axis (amount: |normal part| / |lever|)
  count,             // a count out of range (amount: the count)
  unreachable,       // a rod or link that cannot reach at the design pose (amount: signed mismatch, m)
  travel_order,      // travel_min >= travel_max
  travel_excludes,   // the travel does not contain the reference angle strictly (amount: phi_ref)
  inertia_sign,      // principal moments not all positive (or all zero)
  inertia_triangle,  // principal moments that break I_a + I_b >= I_c
  singular,          // the design pose is singular (amount: |cos| or condition number)
};

struct ParamIssue {
  ParamKey key;
  std::int8_t index = 0;
  std::int8_t component = -1;
  ParamProblem problem;
  double amount = 0;
};

struct ParamIssues {
  static constexpr int capacity = 48;
  int count = 0;
  int dropped = 0;  // issues found beyond the capacity
  ParamIssue issue[capacity];
  void add(ParamKey k, int index, int component, ParamProblem p, double amount = 0) noexcept {
    if (count < capacity)
      issue[count++] = {k, std::int8_t(index), std::int8_t(component), p, amount};
    else
      ++dropped;
  }
  bool empty() const noexcept { return count == 0 && dropped == 0; }
};

// The one model construction. Checks the description (every key in the
// issues above: finite numbers, positive lengths, unit axes, levers not along
// their axes, counts, the design pose reachable and not singular, travels
// containing phi_ref, physical inertias) and precomputes the model in T. On
// failure `out` is still written but marked invalid and the status is
// invalid_model (index: 1 + the first issue's ParamKey); `issues` (optional)
// receives every finding. No heap, no exceptions (the C API builds its float
// model with this).
template <class T>
Status<T> build_model(const BasicParams<T>& p, Model<T>& out, ParamIssues* issues = nullptr) noexcept;

template <class T>
template <class U>
Model<U> Model<T>::cast() const noexcept {
  Model<U> o{ModelNoInit{}};
  cast_members<U>(o.members(), members());
  return o;
}

extern template struct Model<double>;
extern template struct Model<float>;

}  // namespace swashplate
