// core/rotor_kinematics.hpp in Python: blade pitches from the pose and the
// rotor azimuth, their Jacobian and bias, both closures. Batched.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

void def_blade_pitch(py::module_& m) {
  using py::arg;
  const std::vector<std::string> pose_azimuth = join({pose_inputs(), {"azimuth"}});
  m.def(
      "blade_pitch",
      [pose_azimuth](const ArrayLike& pose, const ArrayLike& azimuth, const std::string& closure,
                     const ModelLike& model, const std::string& errors) {
        Call call(model, closure, errors);
        const Model<double>& md = call.model();
        const Closure c = call.closure();
        const int nb = md.rotor.blades;
        const Batch b = broadcast({{pose, 3, "pose"}, {azimuth, 0, "azimuth"}});
        Array out = b.zeros({nb});
        call.rows(b, pose_azimuth, [&](py::ssize_t k) {
          BladePitch<double> th;
          const S s = blade_pitch(md, pose_at(b.row(0, k)), *b.row(1, k), c, th);
          if (s) put_n(out.mutable_data() + nb * k, th.theta, nb);
          return s;
        });
        return call.finish(out);
      },
      arg("pose"), arg("azimuth"), py::kw_only(), arg("closure") = to_string(Closure::exact), arg("model") = py::none(),
      arg("errors") = "raise",
      "Blade pitches from the plate pose (..., 3) and the rotor azimuth theta_t (...), closed\n"
      "form: (..., n_b) = (theta_b1..theta_bn_b), blade k at azimuth theta_t + 2 pi (k - 1) / n_b.\n"
      "closure: 'exact' (the 3-D closure) or 'paper' (the paper's planar closure, eq. 24: the\n"
      "paper's rotor topology only, else InputError closure_unsupported).");
}

void def_rotor_jacobian(py::module_& m) {
  using py::arg;
  const std::vector<std::string> pose_azimuth = join({pose_inputs(), {"azimuth"}});
  m.def(
      "rotor_jacobian",
      [pose_azimuth](const ArrayLike& pose, const ArrayLike& azimuth, const std::string& closure,
                     const ModelLike& model, const std::string& errors) {
        Call call(model, closure, errors);
        const Model<double>& md = call.model();
        const Closure c = call.closure();
        const int nb = md.rotor.blades;
        const Batch b = broadcast({{pose, 3, "pose"}, {azimuth, 0, "azimuth"}});
        Array out = b.zeros({nb, 4});
        call.rows(b, pose_azimuth, [&](py::ssize_t k) {
          RotorJacobian<double> J;
          const S s = rotor_jacobian(md, pose_at(b.row(0, k)), *b.row(1, k), c, J);
          if (s)
            for (int i = 0; i < nb; ++i)
              for (int j = 0; j < 4; ++j) out.mutable_data()[4 * nb * k + 4 * i + j] = J(i, j);
          return s;
        });
        return call.finish(out);
      },
      arg("pose"), arg("azimuth"), py::kw_only(), arg("closure") = to_string(Closure::exact), arg("model") = py::none(),
      arg("errors") = "raise",
      "The rotor Jacobian J_R (..., n_b, 4): theta_b_dot = J_R (h_dot, alpha_dot, beta_dot,\n"
      "theta_t_dot).");
}

void def_rotor_bias(py::module_& m) {
  using py::arg;
  const std::vector<std::string> pose_azimuth = join({pose_inputs(), {"azimuth"}});
  m.def(
      "rotor_bias",
      [pose_azimuth](const ArrayLike& pose, const ArrayLike& azimuth, const ArrayLike& x_dot,
                     const ArrayLike& azimuth_rate, const std::string& closure, const ModelLike& model,
                     const std::string& errors) {
        Call call(model, closure, errors);
        const Model<double>& md = call.model();
        const Closure c = call.closure();
        const int nb = md.rotor.blades;
        const Batch b = broadcast(
            {{pose, 3, "pose"}, {azimuth, 0, "azimuth"}, {x_dot, 3, "x_dot"}, {azimuth_rate, 0, "azimuth_rate"}});
        Array out = b.zeros({nb});
        call.rows(b, join({pose_azimuth, {"x_dot or azimuth_rate"}}), [&](py::ssize_t k) {
          BladeVector<double> xi;
          const S s = rotor_bias(md, pose_at(b.row(0, k)), *b.row(1, k), c, vec3_at(b.row(2, k)), *b.row(3, k), xi);
          if (s) put_n(out.mutable_data() + nb * k, xi, nb);
          return s;
        });
        return call.finish(out);
      },
      arg("pose"), arg("azimuth"), arg("x_dot"), arg("azimuth_rate"), py::kw_only(), arg("closure") = to_string(Closure::exact),
      arg("model") = py::none(), arg("errors") = "raise",
      "Rotor acceleration bias xi (..., n_b): theta_b_ddot = J_R (x_ddot, theta_t_ddot) + xi, for\n"
      "pose rates x_dot (..., 3) and rotor speed azimuth_rate (...; < 0 for a rotor turning\n"
      "clockwise seen from above).");
}

}  // namespace

void expose_rotor_kinematics(py::module_& m) {
  def_blade_pitch(m);
  def_rotor_jacobian(m);
  def_rotor_bias(m);
}

}  // namespace swashplate::python
