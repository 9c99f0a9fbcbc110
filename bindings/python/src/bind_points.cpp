// The points of the mechanism at a state (core/mechanism_points.hpp), batched:
// what swashplate.drawing draws, every coordinate from the library.
#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/mechanism_points.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

void put3(double* o, const Vec3<double>& v) { o[0] = v[0], o[1] = v[1], o[2] = v[2]; }
void put33(double* o, const Mat3<double>& R) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) o[3 * r + c] = R(r, c);
}

// The arrays of mechanism_points over a batch: put() writes row k, into()
// hands them to the returned dict under their Python names.
struct PointArrays {
  int n, nb;
  Array pivot, axis, centre, arm, ball, residual, phi;
  Array O, normal, Q, R_NR, R_R, guide, guide_radial, driver, driver_radial;
  Array psi, theta, u, span, D, E, grip;

  PointArrays(const Batch& b, int n_, int nb_)
      : n(n_), nb(nb_), pivot(b.zeros({n, 3})), axis(b.zeros({n, 3})), centre(b.zeros({n, 3})),
        arm(b.zeros({n, 3})), ball(b.zeros({n, 3})), residual(b.zeros({n})), phi(b.zeros({n})), O(b.zeros({3})),
        normal(b.zeros({3})), Q(b.zeros({3})), R_NR(b.zeros({3, 3})), R_R(b.zeros({3, 3})), guide(b.zeros({3})),
        guide_radial(b.zeros({3})), driver(b.zeros({3})), driver_radial(b.zeros({3})), psi(b.zeros({nb})),
        theta(b.zeros({nb})), u(b.zeros({nb, 3})), span(b.zeros({nb, 3})), D(b.zeros({nb, 3})), E(b.zeros({nb, 3})),
        grip(b.zeros({nb, 3, 3})) {}

  void put(py::ssize_t k, const MechanismPoints<double>& p, const ServoAngles<double>& a) {
    for (int i = 0; i < n; ++i) {
      const ServoPoints<double>& sp = p.servo[i];
      const py::ssize_t j = 3 * (n * k + i);
      put3(pivot.mutable_data() + j, sp.pivot);
      put3(axis.mutable_data() + j, sp.axis);
      put3(centre.mutable_data() + j, sp.centre);
      put3(arm.mutable_data() + j, sp.arm_ball);
      put3(ball.mutable_data() + j, sp.plate_ball);
      residual.mutable_data()[n * k + i] = sp.residual;
      phi.mutable_data()[n * k + i] = a[i];
    }
    put3(O.mutable_data() + 3 * k, p.plate_centre);
    put3(normal.mutable_data() + 3 * k, p.plate_normal);
    put3(Q.mutable_data() + 3 * k, p.hub_centre);
    put33(R_NR.mutable_data() + 9 * k, p.plate_rotation);
    put33(R_R.mutable_data() + 9 * k, p.ring_rotation);
    put3(guide.mutable_data() + 3 * k, p.guide_point);
    put3(guide_radial.mutable_data() + 3 * k, p.guide_radial);
    put3(driver.mutable_data() + 3 * k, p.driver_point);
    put3(driver_radial.mutable_data() + 3 * k, p.driver_radial);
    for (int j = 0; j < nb; ++j) {
      const BladePoints<double>& bp = p.blade[j];
      const py::ssize_t r = nb * k + j;
      psi.mutable_data()[r] = bp.azimuth;
      theta.mutable_data()[r] = bp.pitch;
      put3(u.mutable_data() + 3 * r, bp.axis);
      put3(span.mutable_data() + 3 * r, bp.span);
      put3(D.mutable_data() + 3 * r, bp.ring_ball);
      put3(E.mutable_data() + 3 * r, bp.horn_ball);
      put33(grip.mutable_data() + 9 * r, bp.grip);
    }
  }

  void into(py::dict& d) const {
    d["phi"] = phi;
    d["pivot"] = pivot;
    d["axis"] = axis;
    d["centre"] = centre;
    d["arm_ball"] = arm;
    d["plate_ball"] = ball;
    d["residual"] = residual;
    d["plate_centre"] = O;
    d["plate_normal"] = normal;
    d["hub_centre"] = Q;
    d["plate_rotation"] = R_NR;
    d["ring_rotation"] = R_R;
    d["guide_point"] = guide;
    d["guide_radial"] = guide_radial;
    d["driver_point"] = driver;
    d["driver_radial"] = driver_radial;
    d["blade_azimuth"] = psi;
    d["theta_b"] = theta;
    d["feathering_axis"] = u;
    d["blade_direction"] = span;
    d["ring_ball"] = D;
    d["horn_ball"] = E;
    d["grip"] = grip;
  }
};

}  // namespace

void bind_points(py::module_& m) {
  using py::arg;
  m.def(
      "mechanism_points",
      [](const ArrayLike& pose, const ArrayLikeOrNone& phi, const ArrayLike& azimuth, const std::string& closure,
         const ModelLike& model, const std::string& errors) {
        Call call(model, closure, errors);
        const Model<double>& md = call.model();
        const Closure cl = call.closure();
        const int n = md.servo_count, nb = md.rotor.blades;
        const bool given = !phi.is_none();
        std::vector<Arg> args{{pose, 3, "pose"}, {azimuth, 0, "azimuth"}};
        if (given) args.push_back({phi, n, "phi"});
        const Batch b = broadcast(args);
        PointArrays out(b, n, nb);
        MechanismPoints<double> first;
        bool have_first = false;
        const std::vector<std::string> inputs = join({pose_inputs(), per_servo("phi", n), {"azimuth"}});
        call.rows(b, inputs, [&](py::ssize_t k) {
          const PlatePose<double> x = pose_at(b.row(0, k));
          const double az = *b.row(1, k);
          ServoAngles<double> a;
          S s = S::success();
          if (given) {
            a = servo_at(b.row(2, k), n);
          } else {
            // The pose's own servo angles; a non-finite pose is reported by mechanism_points.
            if (std::isfinite(x.h) && std::isfinite(x.alpha) && std::isfinite(x.beta)) s = servo_angles(md, x, a);
          }
          MechanismPoints<double> p;
          if (s) s = mechanism_points(md, x, a, az, cl, p);
          if (!s) return s;
          if (!have_first) first = p, have_first = true;
          out.put(k, p, a);
          return s;
        });
        py::dict d;
        d["closure"] = to_string(cl);
        d["servo_count"] = n;
        d["blades"] = nb;
        // The ring body's yaw as placed (relative under the paper closure) and the drawn radii.
        const RingYaw yaw = placed_ring_yaw(cl, md.rotor.ring_yaw);
        d["ring_yaw"] = to_string(yaw);
        d["driver"] = yaw == RingYaw::driver;
        d["plate_radius"] = have_first ? first.plate_radius : 0.0;
        d["ring_radius"] = have_first ? first.ring_radius : 0.0;
        out.into(d);
        d["rotation"] = to_string(md.rotor.rotation_sign < 0 ? Rotation::cw : Rotation::ccw);
        if (call.mode() == ErrorMode::mask) d["ok"] = call.ok();
        return d;
      },
      arg("pose"), arg("phi") = py::none(), arg("azimuth") = 0.0, py::kw_only(), arg("closure") = to_string(Closure::exact),
      arg("model") = py::none(), arg("errors") = "raise",
      "The points of the mechanism at plate pose (..., 3) = (h, alpha, beta), servo angles phi\n"
      "(..., n) (None: the pose's inverse kinematics) and rotor azimuth theta_t (...), in {0}\n"
      "(X0 nose, Y0 up the shaft, Z0 right), m (core/mechanism_points.hpp). A dict of arrays\n"
      "over the broadcast leading shape: per servo (..., n, 3) 'pivot' A_i, 'axis' a_i,\n"
      "'centre' K_i, 'arm_ball' C_i, 'plate_ball' B_i, (..., n) 'residual' |B_i - C_i| - l_i and\n"
      "'phi'; 'plate_centre' O', 'plate_normal', 'hub_centre' Q, 'guide_point', 'guide_radial',\n"
      "'driver_point', 'driver_radial' (zero without a driver) (..., 3); 'plate_rotation' R_NR,\n"
      "'ring_rotation' R_R (..., 3, 3); per blade (..., n_b) 'blade_azimuth' psi_k and\n"
      "'theta_b', (..., n_b, 3) 'feathering_axis' u_k, 'ring_ball' D_k, 'horn_ball' E_k and\n"
      "(..., n_b, 3) 'blade_direction' s u_k (outward along the blade: s = -1 for a cw rotor), "
      "(..., n_b, 3, 3) 'grip' R_bk; and 'rotation' ('ccw' or 'cw'), 'closure', 'servo_count', 'blades', 'ring_yaw',\n"
      "'driver' (bool), 'plate_radius', 'ring_radius'. errors='mask' adds 'ok'.");
}

}  // namespace swashplate::python
