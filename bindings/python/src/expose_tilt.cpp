// core/tilt.hpp in Python: the paper's tilt angles of a pose, the pose of
// given tilts, and the plate's slope along an azimuth. Batched.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/tilt.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

void def_tilt_angles(py::module_& m) {
  using py::arg;
  m.def(
      "tilt_angles",
      [](const ArrayLike& pose, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Batch b = broadcast({{pose, 3, "pose"}});
        Array out = b.zeros({2});
        run_rows(b, ErrorMode::raise, pose_inputs(), [&](py::ssize_t k) {
          const S s = check_finite(b.row(0, k), 3, 1);
          if (s) {
            const TiltAngles<double> t = tilt_angles(md, pose_at(b.row(0, k)));
            out.mutable_data()[2 * k] = t.sigma_z, out.mutable_data()[2 * k + 1] = t.sigma_x;
          }
          return s;
        });
        return scalar_or_array(out);
      },
      arg("pose"), py::kw_only(), arg("model") = py::none(),
      "The paper's tilt angles: pose (..., 3) -> (sigma_z, sigma_x) (..., 2), the plate's slope\n"
      "along the nose (phi_t(0)) and along the left (phi_t(90 deg)) in {0}.");
}

void def_pose_from_tilt(py::module_& m) {
  using py::arg;
  m.def(
      "pose_from_tilt",
      [](const ArrayLike& tilt, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Batch b = broadcast({{tilt, 2, "tilt"}});
        Array out = b.zeros({2});
        run_rows(b, ErrorMode::raise, {"sigma_z", "sigma_x"}, [&](py::ssize_t k) {
          const S s = check_finite(b.row(0, k), 2, 1);
          if (s) {
            const double* t = b.row(0, k);
            pose_from_tilt(md, TiltAngles<double>{t[0], t[1]}, out.mutable_data()[2 * k], out.mutable_data()[2 * k + 1]);
          }
          return s;
        });
        return scalar_or_array(out);
      },
      arg("tilt"), py::kw_only(), arg("model") = py::none(),
      "Inverse of tilt_angles: (sigma_z, sigma_x) (..., 2) -> (alpha, beta) (..., 2) (for the guide\n"
      "at azimuth 0: alpha = sigma_z, beta = atan(tan sigma_x cos sigma_z), the paper's eq. 20).");
}

void def_slope(py::module_& m) {
  using py::arg;
  const std::vector<std::string> pose_azimuth = join({pose_inputs(), {"azimuth"}});
  m.def(
      "slope",
      [pose_azimuth](const ArrayLike& pose, const ArrayLike& psi, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Batch b = broadcast({{pose, 3, "pose"}, {psi, 0, "psi"}});
        Array out = b.zeros();
        run_rows(b, ErrorMode::raise, join({pose_inputs(), {"psi"}}), [&](py::ssize_t k) {
          S s = check_finite(b.row(0, k), 3, 1);
          if (s) s = check_finite(b.row(1, k), 1, 4);
          if (s) out.mutable_data()[k] = slope(md, pose_at(b.row(0, k)), *b.row(1, k));
          return s;
        });
        return scalar_or_array(out);
      },
      arg("pose"), arg("psi"), py::kw_only(), arg("model") = py::none(),
      "The plate's slope phi_t(psi) along the horizontal direction radial(psi) = Ry(psi) e_x of {0}:\n"
      "atan(-(n . radial(psi)) / n_y), n the plate normal (the paper's eq. 17 for the guide at 0).");
}

}  // namespace

void expose_tilt(py::module_& m) {
  def_tilt_angles(m);
  def_pose_from_tilt(m);
  def_slope(m);
}

}  // namespace swashplate::python
