// core/direct_kinematics.hpp in Python: servo angles -> pose (the working
// mode, tracking), every assembly mode, the resultant, the closure residuals
// and the 4-servo binding. Batched: leading dimensions broadcast.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

// closure_residual and binding: f(model, pose, phi, out) per row, writing n
// numbers (per_servo) or one (a scalar result).
template <class F>
py::object pose_phi(const py::object& pose, const py::object& phi, const ModelLike& model, bool per_row_servos, F&& f) {
  const ModelArg model_arg(model);
  const Model<double>& md = model_arg.get();
  const int n = md.servo_count;
  const Batch b = broadcast({{pose, 3, "pose"}, {phi, n, "phi"}});
  Array out = per_row_servos ? b.zeros({n}) : b.zeros();
  run_rows(b, ErrorMode::raise, join({pose_inputs(), per_servo("phi", n)}), [&](py::ssize_t k) {
    S s = check_finite(b.row(0, k), 3, 1);
    if (s) s = check_finite(b.row(1, k), n, 4);
    if (s) f(md, pose_at(b.row(0, k)), servo_at(b.row(1, k), n), out.mutable_data() + (per_row_servos ? n : 1) * k);
    return s;
  });
  return scalar_or_array(out);
}

void def_direct_kinematics(py::module_& m) {
  using py::arg;
  m.def(
      "direct_kinematics",
      [](const ArrayLike& phi, const ModelLike& model, const std::string& errors, bool return_binding,
         bool ignore_travel) {
        Call call(model, errors);
        const Model<double>& md = call.model();
        const int n = md.servo_count;
        const Batch b = broadcast({{phi, n, "phi"}});
        Array out = b.zeros({3}), bind = b.zeros();
        call.rows(b, per_servo("phi", n), [&](py::ssize_t k) {
          PlatePose<double> x;
          const ServoAngles<double> a = servo_at(b.row(0, k), n);
          // As `swash fk`: angles beyond the travel are refused before the
          // continuation, which past ~80 deg of arm lands on the other branch
          // (non-finite angles are the core's to report, non_finite_input).
          S s = S::success();
          if (!ignore_travel && check_finite(b.row(0, k), n, 1)) s = check_travel(md, a);
          if (s) s = direct_kinematics(md, a, x);
          if (s) {
            put_pose(out.mutable_data() + 3 * k, x);
            bind.mutable_data()[k] = binding(md, x, a);
          }
          return s;
        });
        py::object result = out;
        if (return_binding) result = py::make_tuple(out, scalar_or_array(bind));
        return call.finish(result);
      },
      arg("phi"), py::kw_only(), arg("model") = py::none(), arg("errors") = "raise", arg("return_binding") = false,
      arg("ignore_travel") = false,
      "Direct kinematics of the plate side, working assembly mode (continuation from the design\n"
      "pose): servo angles (..., n) -> pose (..., 3). With 4 servos the pose is over-determined:\n"
      "the least-squares pose (minimising sum (|B_i - C_i| - l_i)^2). return_binding=True also\n"
      "returns the binding (...), the largest |rod-length mismatch| there (m; ~0 for 3 servos).\n"
      "Angles beyond a servo's travel raise KinematicsError servo_travel_exceeded (the servo\n"
      "furthest beyond, as mix and `swash fk` name it); ignore_travel=True computes the pose\n"
      "anyway (far beyond the travel the continuation may land on another assembly mode, so\n"
      "servo_angles(pose) need not return phi).");
}

void def_track_pose(py::module_& m) {
  using py::arg;
  m.def(
      "track_pose",
      [](const ArrayLike& phi, const ArrayLikeOrNone& seed, const ModelLike& model, int max_iterations,
         const std::string& errors, bool return_iterations) {
        Call call(model, errors);
        const Model<double>& md = call.model();
        if (max_iterations < 1) raise_input("max_iterations must be at least 1");
        const int n = md.servo_count;
        const bool chain = seed.is_none();
        const Batch b = chain ? broadcast({{phi, n, "phi"}}) : broadcast({{phi, n, "phi"}, {seed, 3, "seed"}});
        Array out = b.zeros({3});
        py::array_t<int> iters(b.shape);
        std::fill(iters.mutable_data(), iters.mutable_data() + iters.size(), 0);
        PlatePose<double> last{};
        call.rows(b, join({per_servo("phi", n), {"seed"}}), [&](py::ssize_t k) {
          const PlatePose<double> start = chain ? last : pose_at(b.row(1, k));
          PlatePose<double> x;
          int its = 0;
          const S s = track_pose(md, servo_at(b.row(0, k), n), start, x, max_iterations, &its);
          if (s) {
            put_pose(out.mutable_data() + 3 * k, x);
            iters.mutable_data()[k] = its;
            last = x;
          }
          return s;
        });
        py::object result = out;
        if (return_iterations) result = py::make_tuple(out, iters);
        return call.finish(result);
      },
      arg("phi"), arg("seed") = py::none(), py::kw_only(), arg("model") = py::none(), arg("max_iterations") = 20,
      arg("errors") = "raise", arg("return_iterations") = false,
      "Newton (3 servos) or Gauss-Newton (4) on the closures from a seed pose: servo angles\n"
      "(..., n) -> pose (..., 3). seed (..., 3) broadcasts against phi; seed=None treats the rows\n"
      "as a time series (C order): each row starts from the previous row's pose, the first from\n"
      "the design pose. return_iterations=True also returns the Newton steps per row.");
}

void def_assembly_modes(py::module_& m) {
  using py::arg;
  m.def(
      "assembly_modes",
      [](const ArrayLike& phi, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const int n = md.servo_count;
        const Batch b = broadcast({{phi, n, "phi"}});
        std::vector<AssemblyModes<double>> modes(std::size_t(b.rows));
        run_rows(b, ErrorMode::raise, per_servo("phi", n),
                 [&](py::ssize_t k) { return assembly_modes(md, servo_at(b.row(0, k), n), modes[std::size_t(k)]); });
        py::list all;
        for (const AssemblyModes<double>& am : modes) {
          py::array_t<double> poses({py::ssize_t(am.count), py::ssize_t(3)});
          for (int i = 0; i < am.count; ++i) put_pose(poses.mutable_data() + 3 * i, am.mode[i]);
          py::dict d;
          d["poses"] = poses;
          d["working_first"] = am.working_first;
          d["polynomial_degree"] = am.polynomial_degree;
          all.append(d);
        }
        if (b.shape.empty()) return py::object(all[0]);
        return py::object(all);
      },
      arg("phi"), py::kw_only(), arg("model") = py::none(),
      "Every real assembly mode of the plate at servo angles phi (n,): a dict with 'poses'\n"
      "(k, 3), 'working_first' (poses[0] is the working mode) and 'polynomial_degree'. With 4\n"
      "servos: the modes of servos 1-3 at which servo 4's rod closes too. A batch (N, n) gives a\n"
      "list of such dicts (flat, C order).");
}

void def_assembly_resultant(py::module_& m) {
  using py::arg;
  m.def(
      "assembly_resultant",
      [](const ArrayLike& phi, const ArrayLike& alpha, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const int n = md.servo_count;
        const Batch b = broadcast({{phi, n, "phi"}, {alpha, 0, "alpha"}});
        Array out = b.zeros();
        run_rows(b, ErrorMode::raise, join({per_servo("phi", n), {"alpha"}}), [&](py::ssize_t k) {
          S s = check_finite(b.row(0, k), n, 1);
          if (s) s = check_finite(b.row(1, k), 1, n + 1);
          if (s) out.mutable_data()[k] = assembly_resultant(md, servo_at(b.row(0, k), n), *b.row(1, k));
          return s;
        });
        return scalar_or_array(out);
      },
      arg("phi"), arg("alpha"), py::kw_only(), arg("model") = py::none(),
      "Samples of the resultant Res(alpha) of servos 1-3 whose zeros contain the alphas of the\n"
      "assembly modes (docs/direct_kinematics.md).");
}

void def_closure_residual(py::module_& m) {
  using py::arg;
  m.def(
      "closure_residual",
      [](const ArrayLike& pose, const ArrayLike& phi, const ModelLike& model) {
        return pose_phi(pose, phi, model, true, [](const Model<double>& md, const PlatePose<double>& x,
                                                   const ServoAngles<double>& a, double* o) {
          put_n(o, closure_residual(md, x, a), md.servo_count);
        });
      },
      arg("pose"), arg("phi"), py::kw_only(), arg("model") = py::none(),
      "Closure residuals |B_i - C_i| - l_i in metres (..., n): how far each pushrod is from its\n"
      "length (> 0 stretched); zero when assembled.");
}

void def_binding(py::module_& m) {
  using py::arg;
  m.def(
      "binding",
      [](const ArrayLike& pose, const ArrayLike& phi, const ModelLike& model) {
        return pose_phi(pose, phi, model, false, [](const Model<double>& md, const PlatePose<double>& x,
                                                const ServoAngles<double>& a, double* o) { *o = binding(md, x, a); });
      },
      arg("pose"), arg("phi"), py::kw_only(), arg("model") = py::none(),
      "The largest |closure residual| (m, (...)): 0 for 3 servos at a solved pose; with 4, how much\n"
      "the plate binds at these servo angles.");
}

}  // namespace

void expose_direct_kinematics(py::module_& m) {
  def_direct_kinematics(m);
  def_track_pose(m);
  def_assembly_modes(m);
  def_assembly_resultant(m);
  def_closure_residual(m);
  def_binding(m);
}

}  // namespace swashplate::python
