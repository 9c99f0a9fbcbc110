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

  template <class U>
  ServoModel<U> cast() const noexcept {
    ServoModel<U> o;
    o.pivot = cast_to<U>(pivot);
    o.axis = cast_to<U>(axis);
    o.centre = cast_to<U>(centre);
    o.u = cast_to<U>(u);
    o.w = cast_to<U>(w);
    o.radius2 = cast_to<U>(radius2);
    o.ball = cast_to<U>(ball);
    o.rod = cast_to<U>(rod);
    o.rod2 = cast_to<U>(rod2);
    o.branch = cast_to<U>(branch);
    o.travel_min = cast_to<U>(travel_min);
    o.travel_max = cast_to<U>(travel_max);
    o.phi_ref = cast_to<U>(phi_ref);
    o.mass = cast_to<U>(mass);
    o.inertia = cast_to<U>(inertia);
    o.centre_m = cast_to<U>(centre_m);
    o.u_m = cast_to<U>(u_m);
    o.w_m = cast_to<U>(w_m);
    o.rod_mass = cast_to<U>(rod_mass);
    return o;
  }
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

  template <class U>
  BodyInertia<U> cast() const noexcept {
    return {cast_to<U>(mass), cast_to<U>(com), cast_to<U>(tensor)};
  }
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

  template <class U>
  RotorModel<U> cast() const noexcept {
    RotorModel<U> o;
    o.blades = blades;
    o.hub_height = cast_to<U>(hub_height);
    o.ring_yaw = ring_yaw;
    cast_into<U>(offset_c, o.offset_c);
    cast_into<U>(offset_s, o.offset_s);
    o.ring_ball = cast_to<U>(ring_ball);
    o.driver_ball = cast_to<U>(driver_ball);
    o.driver_c = cast_to<U>(driver_c);
    o.driver_s = cast_to<U>(driver_s);
    o.axis = cast_to<U>(axis);
    o.axis_cross = cast_to<U>(axis_cross);
    o.axis_cross2 = cast_to<U>(axis_cross2);
    o.horn_par = cast_to<U>(horn_par);
    o.horn_u = cast_to<U>(horn_u);
    o.horn_w = cast_to<U>(horn_w);
    o.horn_radius2 = cast_to<U>(horn_radius2);
    o.link = cast_to<U>(link);
    o.link2 = cast_to<U>(link2);
    o.branch = cast_to<U>(branch);
    o.level_root = cast_to<U>(level_root);
    o.paper_topology = paper_topology;
    o.paper_horn = cast_to<U>(paper_horn);
    o.paper_ring = cast_to<U>(paper_ring);
    o.separable = separable;
    o.az0_sign = cast_to<U>(az0_sign);
    o.az90_sign = cast_to<U>(az90_sign);
    o.cmd_horn_par = cast_to<U>(cmd_horn_par);
    o.cmd_horn_u = cast_to<U>(cmd_horn_u);
    o.cmd_horn_w = cast_to<U>(cmd_horn_w);
    o.cmd_ring_ball = cast_to<U>(cmd_ring_ball);
    o.rotation_sign = cast_to<U>(rotation_sign);
    o.harmonic_c = cast_to<U>(harmonic_c);
    o.harmonic_s = cast_to<U>(harmonic_s);
    o.ring = cast_to<U>(ring);
    o.grip = cast_to<U>(grip);
    o.blade = cast_to<U>(blade);
    o.link_mass = cast_to<U>(link_mass);
    return o;
  }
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
  o.servo_count = servo_count;
  cast_into<U>(servo, o.servo);
  o.H = cast_to<U>(H);
  o.guide_c = cast_to<U>(guide_c);
  o.guide_s = cast_to<U>(guide_s);
  o.plate = cast_to<U>(plate);
  o.rotor = cast_to<U>(rotor);
  o.gravity = cast_to<U>(gravity);
  o.scale_rod = cast_to<U>(scale_rod);
  o.scale_arm = cast_to<U>(scale_arm);
  o.scale_plate = cast_to<U>(scale_plate);
  o.phi_ref = cast_to<U>(phi_ref);
  o.has_mass_data = has_mass_data;
  o.valid = valid;
  return o;
}

extern template struct Model<double>;
extern template struct Model<float>;

}  // namespace swashplate
