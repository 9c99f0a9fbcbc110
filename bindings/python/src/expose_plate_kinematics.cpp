// core/plate_kinematics.hpp in Python: the plate side's inverse kinematics
// (servo angles of a pose), the servo Jacobian and bias, and the pose rates
// and accelerations. Batched: leading dimensions broadcast, loops in C++.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/plate_kinematics.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

// The servo angles of a pose: given (phi not None) or by inverse kinematics.
S phi_for(const Model<double>& m, const PlatePose<double>& x, const double* given, ServoAngles<double>& phi) {
  if (given) {
    phi = servo_at(given, m.servo_count);
    return S::success();
  }
  return servo_angles(m, x, phi);
}

// The plate-side functions of a pose, some rates and optional servo angles:
// inputs (pose (..., 3), rates..., [phi (..., n)]). Row k's loops are
// evaluated once, from the given phi or, when phi is None, from the pose's
// inverse kinematics. Inputs are numbered as the core numbers them: pose 1-3,
// phi 4..3+n, then the rates.
struct PlateBatch {
  Batch b;
  bool given;
  std::vector<std::string> inputs;
  std::vector<int> width;  // of each rate

  PlateBatch(const Model<double>& m, const py::object& pose, std::vector<Arg> rate_args, const py::object& phi)
      : given(!phi.is_none()) {
    const int n = m.servo_count;
    inputs = join({pose_inputs(), per_servo("phi", n)});
    for (const Arg& a : rate_args) {
      inputs.insert(inputs.end(), std::size_t(a.width), a.name);
      width.push_back(a.width);
    }
    std::vector<Arg> args{{pose, 3, "pose"}};
    args.insert(args.end(), rate_args.begin(), rate_args.end());
    if (given) args.push_back({phi, n, "phi"});
    b = broadcast(args);
  }

  const double* rate(int j, py::ssize_t k) const { return b.row(std::size_t(1 + j), k); }

  S loops(const Model<double>& m, py::ssize_t k, PlateLoops<double>& L) const {
    const int n = m.servo_count;
    const double* p = b.row(0, k);
    const double* given_phi = given ? b.row(1 + width.size(), k) : nullptr;
    S s = check_finite(p, 3, 1);
    if (s && given_phi) s = check_finite(given_phi, n, 4);
    int index = 4 + n;
    for (std::size_t j = 0; s && j < width.size(); index += width[j], ++j) s = check_finite(rate(int(j), k), width[j], index);
    const PlatePose<double> x = pose_at(p);
    ServoAngles<double> ph;
    if (s) s = phi_for(m, x, given_phi, ph);
    if (s) evaluate_loops(m, geom::trig(x), ph, L);
    return s;
  }
};

void def_servo_angles(py::module_& m) {
  using py::arg;
  m.def(
      "servo_angles",
      [](const ArrayLike& pose, const ModelLike& model, const std::string& errors) {
        Call call(model, errors);
        const Model<double>& md = call.model();
        const int n = md.servo_count;
        const Batch b = broadcast({{pose, 3, "pose"}});
        Array out = b.zeros({n});
        call.rows(b, pose_inputs(), [&](py::ssize_t k) {
          ServoAngles<double> phi;
          const S s = servo_angles(md, pose_at(b.row(0, k)), phi);
          if (s) put_n(out.mutable_data() + n * k, phi.phi, n);
          return s;
        });
        return call.finish(out);
      },
      arg("pose"), py::kw_only(), arg("model") = py::none(), arg("errors") = "raise",
      "Inverse kinematics of the plate side, closed form on the working branch: plate pose\n"
      "(..., 3) = (h, alpha, beta) -> servo angles (..., n). Does not check the servo travel.");
}

void def_servo_jacobian(py::module_& m) {
  using py::arg;
  m.def(
      "servo_jacobian",
      [](const ArrayLike& pose, const ArrayLikeOrNone& phi, const ModelLike& model, const std::string& errors,
         bool return_condition) {
        Call call(model, errors);
        const Model<double>& md = call.model();
        const int n = md.servo_count;
        const PlateBatch pb(md, pose, {}, phi);
        Array out = pb.b.zeros({n, 3});
        Array cond = pb.b.zeros();
        call.rows(pb.b, pb.inputs, [&](py::ssize_t k) {
          PlateLoops<double> L;
          S s = pb.loops(md, k, L);
          if (!s) return s;
          ServoJacobian<double> J;
          double kappa = 0;
          s = servo_jacobian(L, md, J, &kappa);
          if (s) {
            for (int i = 0; i < n; ++i)
              for (int j = 0; j < 3; ++j) out.mutable_data()[3 * n * k + 3 * i + j] = J(i, j);
            cond.mutable_data()[k] = kappa;
          }
          return s;
        });
        py::object result = out;
        if (return_condition) result = py::make_tuple(out, scalar_or_array(cond));
        return call.finish(result);
      },
      arg("pose"), arg("phi") = py::none(), py::kw_only(), arg("model") = py::none(), arg("errors") = "raise",
      arg("return_condition") = false,
      "The servo Jacobian J = d phi / d x (..., n, 3): phi_dot = J x_dot, x = (h, alpha, beta).\n"
      "phi=None: the servo angles of the pose by inverse kinematics. return_condition=True also\n"
      "returns the scaled condition number per row.");
}

void def_servo_bias(py::module_& m) {
  using py::arg;
  m.def(
      "servo_bias",
      [](const ArrayLike& pose, const ArrayLike& x_dot, const ArrayLikeOrNone& phi, const ModelLike& model,
         const std::string& errors) {
        Call call(model, errors);
        const Model<double>& md = call.model();
        const int n = md.servo_count;
        const PlateBatch pb(md, pose, {{x_dot, 3, "x_dot"}}, phi);
        Array out = pb.b.zeros({n});
        call.rows(pb.b, pb.inputs, [&](py::ssize_t k) {
          PlateLoops<double> L;
          S s = pb.loops(md, k, L);
          ServoVector<double> xi;
          if (s) s = servo_bias(L, md, vec3_at(pb.rate(0, k)), xi);
          if (s) put_n(out.mutable_data() + n * k, xi, n);
          return s;
        });
        return call.finish(out);
      },
      arg("pose"), arg("x_dot"), arg("phi") = py::none(), py::kw_only(), arg("model") = py::none(),
      arg("errors") = "raise",
      "Acceleration bias xi (..., n): phi_ddot = J x_ddot + xi for pose rates x_dot (..., 3).\n"
      "phi=None: by inverse kinematics.");
}

void def_pose_rates(py::module_& m) {
  using py::arg;
  m.def(
      "pose_rates",
      [](const ArrayLike& pose, const ArrayLike& phi_dot, const ArrayLikeOrNone& phi, const ModelLike& model,
         const std::string& errors) {
        Call call(model, errors);
        const Model<double>& md = call.model();
        const int n = md.servo_count;
        const PlateBatch pb(md, pose, {{phi_dot, n, "phi_dot"}}, phi);
        Array out = pb.b.zeros({3});
        call.rows(pb.b, pb.inputs, [&](py::ssize_t k) {
          PlateLoops<double> L;
          S s = pb.loops(md, k, L);
          Vec3<double> xd;
          if (s) s = pose_rates(L, md, servo_at(pb.rate(0, k), n).phi, xd);
          if (s) put_n(out.mutable_data() + 3 * k, xd, 3);
          return s;
        });
        return call.finish(out);
      },
      arg("pose"), arg("phi_dot"), arg("phi") = py::none(), py::kw_only(), arg("model") = py::none(),
      arg("errors") = "raise",
      "The inverse velocity problem: servo rates (..., n) -> pose rates x_dot (..., 3); with 4\n"
      "servos the least-squares solution (exact for consistent rates).");
}

void def_pose_accelerations(py::module_& m) {
  using py::arg;
  m.def(
      "pose_accelerations",
      [](const ArrayLike& pose, const ArrayLike& phi_dot, const ArrayLike& phi_ddot, const ArrayLikeOrNone& phi,
         const ModelLike& model, const std::string& errors) {
        Call call(model, errors);
        const Model<double>& md = call.model();
        const int n = md.servo_count;
        const PlateBatch pb(md, pose, {{phi_dot, n, "phi_dot"}, {phi_ddot, n, "phi_ddot"}}, phi);
        Array xd_out = pb.b.zeros({3}), xdd_out = pb.b.zeros({3});
        call.rows(pb.b, pb.inputs, [&](py::ssize_t k) {
          PlateLoops<double> L;
          S s = pb.loops(md, k, L);
          Vec3<double> xd, xdd;
          if (s) s = pose_accelerations(L, md, servo_at(pb.rate(0, k), n).phi, servo_at(pb.rate(1, k), n).phi, xd, xdd);
          if (s) {
            put_n(xd_out.mutable_data() + 3 * k, xd, 3);
            put_n(xdd_out.mutable_data() + 3 * k, xdd, 3);
          }
          return s;
        });
        return call.finish(py::make_tuple(xd_out, xdd_out));
      },
      arg("pose"), arg("phi_dot"), arg("phi_ddot"), arg("phi") = py::none(), py::kw_only(),
      arg("model") = py::none(), arg("errors") = "raise",
      "The inverse acceleration problem: servo rates and accelerations (..., n) -> (x_dot, x_ddot),\n"
      "each (..., 3).");
}

}  // namespace

void expose_plate_kinematics(py::module_& m) {
  def_servo_angles(m);
  def_servo_jacobian(m);
  def_servo_bias(m);
  def_pose_rates(m);
  def_pose_accelerations(m);
}

}  // namespace swashplate::python
