// Kinematics: NR-SM inverse/direct kinematics, Jacobian and bias; R-SM blade
// pitch, Jacobian and bias; the mixer; the paper's tilt angles. Every
// function takes whole batches (leading dimensions broadcast) and loops in C++.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/tilt.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

PlatePose<double> pose_at(const double* p) { return {p[0], p[1], p[2]}; }
ServoAngles<double> phi_at(const double* p) {
  ServoAngles<double> a;
  a.phi = Vec3<double>(p[0], p[1], p[2]);
  return a;
}
Vec3<double> vec3_at(const double* p) { return {p[0], p[1], p[2]}; }
void put(double* o, const PlatePose<double>& x) { o[0] = x.h, o[1] = x.alpha, o[2] = x.beta; }
void put(double* o, const Vec3<double>& v) { o[0] = v[0], o[1] = v[1], o[2] = v[2]; }

// Non-finite check for inputs the core does not check itself: `index` is the
// 1-based position reported (as the core does).
S check_finite(const double* p, int n, int index) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) return S::fail(Error::non_finite_input, index + i);
  return S::success();
}

const std::vector<std::string> kPose = {"pose (h)", "pose (alpha)", "pose (beta)"};
const std::vector<std::string> kPhi = {"phi", "phi", "phi"};

std::vector<std::string> names(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

// The servo angles of a pose: given (phi not None) or by inverse kinematics.
S phi_for(const Model<double>& m, const PlatePose<double>& x, const double* given, ServoAngles<double>& phi) {
  if (given) {
    phi = phi_at(given);
    return S::success();
  }
  return servo_angles(m, x, phi);
}

// The NR-SM functions of a pose, some rates (..., 3) and optional servo
// angles: inputs (pose, rates..., [phi]). Row k's loops are evaluated once,
// from the given phi or, when phi is None, from the pose's inverse kinematics.
struct NrBatch {
  Batch b;
  bool given;
  std::vector<std::string> inputs;  // as the core numbers them: pose 1-3, phi 4-6, rates 7...
  int rates;

  NrBatch(const py::object& pose, std::vector<Arg> rate_args, const py::object& phi)
      : given(!phi.is_none()), inputs(names_of(rate_args)), rates(int(rate_args.size())) {
    std::vector<Arg> args{{pose, 3, "pose"}};
    args.insert(args.end(), rate_args.begin(), rate_args.end());
    if (given) args.push_back({phi, 3, "phi"});
    b = broadcast(args);
  }

  const double* rate(int j, py::ssize_t k) const { return b.row(std::size_t(1 + j), k); }

  S loops(const Model<double>& m, py::ssize_t k, NrLoops<double>& L) const {
    const double* p = b.row(0, k);
    S s = check_finite(p, 3, 1);
    if (s && given) s = check_finite(b.row(std::size_t(1 + rates), k), 3, 4);
    for (int j = 0; s && j < rates; ++j) s = check_finite(rate(j, k), 3, 7 + 3 * j);
    const PlatePose<double> x = pose_at(p);
    ServoAngles<double> ph;
    if (s) s = phi_for(m, x, given ? b.row(std::size_t(1 + rates), k) : nullptr, ph);
    if (s) evaluate_loops(m, geom::trig(x), ph, L);
    return s;
  }

 private:
  static std::vector<std::string> names_of(const std::vector<Arg>& rate_args) {
    std::vector<std::string> n = names({kPose, kPhi});
    for (const Arg& a : rate_args) n.insert(n.end(), 3, a.name);
    return n;
  }
};

const std::vector<std::string> kCommand = {"collective", "az0", "az90"};

}  // namespace

void bind_kinematics(py::module_& m) {
  using py::arg;

  // ------------------------------------------------------------ NR-SM
  m.def(
      "servo_angles",
      [](const py::object& pose, const py::object& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const Batch b = broadcast({{pose, 3, "pose"}});
        Array out = b.zeros({3});
        double* o = out.mutable_data();
        Mask ok;
        run_rows(b, mode, kPose, [&](py::ssize_t k) {
          ServoAngles<double> phi;
          const S s = servo_angles(md, pose_at(b.row(0, k)), phi);
          if (s) put(o + 3 * k, phi.phi);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), py::kw_only(), arg("model") = py::none(), arg("errors") = "raise",
      "NR-SM inverse kinematics (paper eq. 7, 12): plate pose (..., 3) = (h, alpha, beta)\n"
      "-> servo angles (..., 3) = (phi_1, phi_2, phi_3), closed form, reference branch.");

  m.def(
      "direct_kinematics",
      [](const py::object& phi, const py::object& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const Batch b = broadcast({{phi, 3, "phi"}});
        Array out = b.zeros({3});
        double* o = out.mutable_data();
        Mask ok;
        run_rows(b, mode, kPhi, [&](py::ssize_t k) {
          PlatePose<double> x;
          const S s = direct_kinematics(md, phi_at(b.row(0, k)), x);
          if (s) put(o + 3 * k, x);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("phi"), py::kw_only(), arg("model") = py::none(), arg("errors") = "raise",
      "NR-SM direct kinematics, working assembly mode (continuation from the reference\n"
      "configuration): servo angles (..., 3) -> pose (..., 3). Rows are independent.");

  m.def(
      "track_pose",
      [](const py::object& phi, const py::object& seed, const py::object& model, int max_iterations,
         const std::string& errors, bool return_iterations) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        if (max_iterations < 1) raise_input("max_iterations must be at least 1");
        const bool chain = seed.is_none();
        const Batch b = chain ? broadcast({{phi, 3, "phi"}}) : broadcast({{phi, 3, "phi"}, {seed, 3, "seed"}});
        Array out = b.zeros({3});
        py::array_t<int> iters(b.shape);
        std::fill(iters.mutable_data(), iters.mutable_data() + iters.size(), 0);
        double* o = out.mutable_data();
        int* it = iters.mutable_data();
        PlatePose<double> last{};
        Mask ok;
        run_rows(b, mode, names({kPhi, {"seed"}}), [&](py::ssize_t k) {
          const PlatePose<double> start = chain ? last : pose_at(b.row(1, k));
          PlatePose<double> x;
          int n = 0;
          const S s = track_pose(md, phi_at(b.row(0, k)), start, x, max_iterations, &n);
          if (s) {
            put(o + 3 * k, x);
            it[k] = n;
            last = x;
          }
          return s;
        }, &ok);
        py::object result = out;
        if (return_iterations) result = py::make_tuple(out, iters);
        return finish(result, mode, ok);
      },
      arg("phi"), arg("seed") = py::none(), py::kw_only(), arg("model") = py::none(), arg("max_iterations") = 20,
      arg("errors") = "raise", arg("return_iterations") = false,
      "Newton on the three closures from a seed pose: servo angles (..., 3) -> pose (..., 3).\n"
      "seed (..., 3) broadcasts against phi; seed=None treats the rows as a time series (C\n"
      "order): each row starts from the previous row's pose, the first from the reference\n"
      "pose x = 0. return_iterations=True also returns the Newton steps per row.");

  m.def(
      "assembly_modes",
      [](const py::object& phi, const py::object& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Batch b = broadcast({{phi, 3, "phi"}});
        std::vector<AssemblyModes<double>> modes(std::size_t(b.rows));
        run_rows(b, ErrorMode::raise, kPhi,
                 [&](py::ssize_t k) { return assembly_modes(md, phi_at(b.row(0, k)), modes[std::size_t(k)]); });
        py::list all;
        for (const AssemblyModes<double>& am : modes) {
          py::array_t<double> poses({py::ssize_t(am.count), py::ssize_t(3)});
          for (int i = 0; i < am.count; ++i) put(poses.mutable_data() + 3 * i, am.mode[i]);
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
      "Every real assembly mode of the NR-SM at servo angles phi (3,): a dict with 'poses'\n"
      "(k, 3), 'working_first' (poses[0] is the working mode) and 'polynomial_degree'.\n"
      "A batch (N, 3) gives a list of such dicts (flat, C order).");

  m.def(
      "assembly_resultant",
      [](const py::object& phi, const py::object& alpha, const py::object& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Batch b = broadcast({{phi, 3, "phi"}, {alpha, 0, "alpha"}});
        Array out = b.zeros();
        double* o = out.mutable_data();
        run_rows(b, ErrorMode::raise, {"phi", "phi", "phi", "alpha"}, [&](py::ssize_t k) {
          S s = check_finite(b.row(0, k), 3, 1);
          if (s) s = check_finite(b.row(1, k), 1, 4);
          if (s) o[k] = assembly_resultant(md, phi_at(b.row(0, k)), *b.row(1, k));
          return s;
        });
        return scalar_or_array(out);
      },
      arg("phi"), arg("alpha"), py::kw_only(), arg("model") = py::none(),
      "Samples of the resultant Res(alpha) whose zeros are the alphas of the assembly modes.");

  m.def(
      "closure_residual",
      [](const py::object& pose, const py::object& phi, const py::object& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Batch b = broadcast({{pose, 3, "pose"}, {phi, 3, "phi"}});
        Array out = b.zeros({3});
        double* o = out.mutable_data();
        run_rows(b, ErrorMode::raise, names({kPose, kPhi}), [&](py::ssize_t k) {
          S s = check_finite(b.row(0, k), 3, 1);
          if (s) s = check_finite(b.row(1, k), 3, 4);
          if (s) put(o + 3 * k, closure_residual(md, pose_at(b.row(0, k)), phi_at(b.row(1, k))));
          return s;
        });
        return scalar_or_array(out);
      },
      arg("pose"), arg("phi"), py::kw_only(), arg("model") = py::none(),
      "Closure residuals (|B_i - C_i|^2 - l_BC^2) / (2 l_BC) in metres (..., 3); zero when assembled.");

  m.def(
      "nr_jacobian",
      [](const py::object& pose, const py::object& phi, const py::object& model, const std::string& errors,
         bool return_condition) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const NrBatch nb(pose, {}, phi);
        Array out = nb.b.zeros({3, 3});
        Array cond = nb.b.zeros();
        double* o = out.mutable_data();
        double* c = cond.mutable_data();
        Mask ok;
        run_rows(nb.b, mode, nb.inputs, [&](py::ssize_t k) {
          NrLoops<double> L;
          S s = nb.loops(md, k, L);
          if (!s) return s;
          Mat3<double> J;
          double kappa = 0;
          s = nr_jacobian(L, J, &kappa);
          if (s) {
            for (int i = 0; i < 3; ++i)
              for (int j = 0; j < 3; ++j) o[9 * k + 3 * i + j] = J(i, j);
            c[k] = kappa;
          }
          return s;
        }, &ok);
        py::object result = out;
        if (return_condition) result = py::make_tuple(out, scalar_or_array(cond));
        return finish(result, mode, ok);
      },
      arg("pose"), arg("phi") = py::none(), py::kw_only(), arg("model") = py::none(), arg("errors") = "raise",
      arg("return_condition") = false,
      "Manipulator Jacobian J_NR (..., 3, 3): phi_dot = J_NR x_dot, x = (h, alpha, beta)\n"
      "(paper eq. 40). phi=None: the servo angles of the pose by inverse kinematics.\n"
      "return_condition=True also returns the scaled condition number per row.");

  m.def(
      "nr_bias",
      [](const py::object& pose, const py::object& x_dot, const py::object& phi, const py::object& model,
         const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const NrBatch nb(pose, {{x_dot, 3, "x_dot"}}, phi);
        Array out = nb.b.zeros({3});
        double* o = out.mutable_data();
        Mask ok;
        run_rows(nb.b, mode, nb.inputs, [&](py::ssize_t k) {
          NrLoops<double> L;
          S s = nb.loops(md, k, L);
          Vec3<double> xi;
          if (s) s = nr_bias(L, vec3_at(nb.rate(0, k)), xi);
          if (s) put(o + 3 * k, xi);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("x_dot"), arg("phi") = py::none(), py::kw_only(), arg("model") = py::none(),
      arg("errors") = "raise",
      "Acceleration bias xi (..., 3): phi_ddot = J_NR x_ddot + xi for pose rates x_dot\n"
      "(paper eq. 49-53). phi=None: by inverse kinematics.");

  m.def(
      "nr_pose_rates",
      [](const py::object& pose, const py::object& phi_dot, const py::object& phi, const py::object& model,
         const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const NrBatch nb(pose, {{phi_dot, 3, "phi_dot"}}, phi);
        Array out = nb.b.zeros({3});
        double* o = out.mutable_data();
        Mask ok;
        run_rows(nb.b, mode, nb.inputs, [&](py::ssize_t k) {
          NrLoops<double> L;
          S s = nb.loops(md, k, L);
          Vec3<double> xd;
          if (s) s = nr_pose_rates(L, vec3_at(nb.rate(0, k)), xd);
          if (s) put(o + 3 * k, xd);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("phi_dot"), arg("phi") = py::none(), py::kw_only(), arg("model") = py::none(),
      arg("errors") = "raise",
      "Inverse velocity problem: servo rates (..., 3) -> pose rates x_dot (..., 3).");

  m.def(
      "nr_pose_accelerations",
      [](const py::object& pose, const py::object& phi_dot, const py::object& phi_ddot, const py::object& phi,
         const py::object& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const NrBatch nb(pose, {{phi_dot, 3, "phi_dot"}, {phi_ddot, 3, "phi_ddot"}}, phi);
        Array xd_out = nb.b.zeros({3}), xdd_out = nb.b.zeros({3});
        double* o1 = xd_out.mutable_data();
        double* o2 = xdd_out.mutable_data();
        Mask ok;
        run_rows(nb.b, mode, nb.inputs, [&](py::ssize_t k) {
          NrLoops<double> L;
          S s = nb.loops(md, k, L);
          Vec3<double> xd, xdd;
          if (s) s = nr_pose_accelerations(L, vec3_at(nb.rate(0, k)), vec3_at(nb.rate(1, k)), xd, xdd);
          if (s) {
            put(o1 + 3 * k, xd);
            put(o2 + 3 * k, xdd);
          }
          return s;
        }, &ok);
        return finish(py::make_tuple(xd_out, xdd_out), mode, ok);
      },
      arg("pose"), arg("phi_dot"), arg("phi_ddot"), arg("phi") = py::none(), py::kw_only(),
      arg("model") = py::none(), arg("errors") = "raise",
      "Inverse acceleration problem: servo rates and accelerations -> (x_dot, x_ddot), each (..., 3).");

  // ------------------------------------------------------------ R-SM
  m.def(
      "blade_pitch",
      [](const py::object& pose, const py::object& azimuth, const std::string& variant, const py::object& model,
         const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Variant v = parse_variant(variant);
        const ErrorMode mode = parse_errors(errors);
        const Batch b = broadcast({{pose, 3, "pose"}, {azimuth, 0, "azimuth"}});
        Array out = b.zeros({2});
        double* o = out.mutable_data();
        Mask ok;
        run_rows(b, mode, names({kPose, {"azimuth"}}), [&](py::ssize_t k) {
          BladePitch<double> th;
          const S s = blade_pitch(md, pose_at(b.row(0, k)), *b.row(1, k), v, th);
          if (s) o[2 * k] = th.b1, o[2 * k + 1] = th.b2;
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("azimuth"), py::kw_only(), arg("variant") = "exact", arg("model") = py::none(),
      arg("errors") = "raise",
      "R-SM direct kinematics: pose (..., 3) and rotor azimuth theta_t (...) -> blade pitches\n"
      "(..., 2) = (theta_b1, theta_b2), closed form. variant: 'exact' (3-D closure) or 'paper'\n"
      "(the planar closure of eq. 24).");

  m.def(
      "rotor_jacobian",
      [](const py::object& pose, const py::object& azimuth, const std::string& variant, const py::object& model,
         const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Variant v = parse_variant(variant);
        const ErrorMode mode = parse_errors(errors);
        const Batch b = broadcast({{pose, 3, "pose"}, {azimuth, 0, "azimuth"}});
        Array out = b.zeros({2, 4});
        double* o = out.mutable_data();
        Mask ok;
        run_rows(b, mode, names({kPose, {"azimuth"}}), [&](py::ssize_t k) {
          Mat24<double> J;
          const S s = rotor_jacobian(md, pose_at(b.row(0, k)), *b.row(1, k), v, J);
          if (s)
            for (int i = 0; i < 2; ++i)
              for (int j = 0; j < 4; ++j) o[8 * k + 4 * i + j] = J(i, j);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("azimuth"), py::kw_only(), arg("variant") = "exact", arg("model") = py::none(),
      arg("errors") = "raise",
      "Rotor Jacobian J_R (..., 2, 4): theta_b_dot = J_R (h_dot, alpha_dot, beta_dot,\n"
      "theta_t_dot) (paper eq. 44-47).");

  m.def(
      "rotor_bias",
      [](const py::object& pose, const py::object& azimuth, const py::object& x_dot, const py::object& azimuth_rate,
         const std::string& variant, const py::object& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Variant v = parse_variant(variant);
        const ErrorMode mode = parse_errors(errors);
        const Batch b = broadcast(
            {{pose, 3, "pose"}, {azimuth, 0, "azimuth"}, {x_dot, 3, "x_dot"}, {azimuth_rate, 0, "azimuth_rate"}});
        Array out = b.zeros({2});
        double* o = out.mutable_data();
        Mask ok;
        run_rows(b, mode, names({kPose, {"azimuth", "x_dot or azimuth_rate"}}), [&](py::ssize_t k) {
          Vec2<double> xi;
          const S s = rotor_bias(md, pose_at(b.row(0, k)), *b.row(1, k), v, vec3_at(b.row(2, k)), *b.row(3, k), xi);
          if (s) o[2 * k] = xi[0], o[2 * k + 1] = xi[1];
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("azimuth"), arg("x_dot"), arg("azimuth_rate"), py::kw_only(), arg("variant") = "exact",
      arg("model") = py::none(), arg("errors") = "raise",
      "Rotor acceleration bias xi (..., 2): theta_b_ddot = J_R (x_ddot, theta_t_ddot) + xi\n"
      "(paper eq. 51-53), for pose rates x_dot (..., 3) and rotor speed azimuth_rate (...).");

  // ------------------------------------------------------------ mixer
  m.def(
      "plate_pose",
      [](const py::object& collective, const py::object& az0, const py::object& az90, const std::string& variant,
         const py::object& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Variant v = parse_variant(variant);
        const ErrorMode mode = parse_errors(errors);
        const Batch b = command_batch(collective, az0, az90);
        Array out = b.zeros({3});
        double* o = out.mutable_data();
        Mask ok;
        run_rows(b, mode, kCommand, [&](py::ssize_t k) {
          PlatePose<double> x;
          const S s = plate_pose(md, command_at(b, k), v, x);
          if (s) put(o + 3 * k, x);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("collective"), arg("az0") = py::none(), arg("az90") = py::none(), py::kw_only(),
      arg("variant") = "exact", arg("model") = py::none(), arg("errors") = "raise",
      "R-SM inverse kinematics (paper eq. 26-28): pitch command -> plate pose (..., 3).\n"
      "Either plate_pose(commands) with commands (..., 3) = (theta_0, theta_az0, theta_az90)\n"
      "or plate_pose(collective, az0, az90) with three arrays that broadcast.");

  m.def(
      "mix",
      [](const py::object& collective, const py::object& az0, const py::object& az90, const std::string& variant,
         const py::object& model, const std::string& errors, bool return_pose) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Variant v = parse_variant(variant);
        const ErrorMode mode = parse_errors(errors);
        const Batch b = command_batch(collective, az0, az90);
        Array out = b.zeros({3}), poses = b.zeros({3});
        double* o = out.mutable_data();
        double* p = poses.mutable_data();
        Mask ok;
        run_rows(b, mode, kCommand, [&](py::ssize_t k) {
          ServoAngles<double> phi;
          PlatePose<double> x;
          const S s = mix(md, command_at(b, k), v, phi, &x);
          if (s) {
            put(o + 3 * k, phi.phi);
            put(p + 3 * k, x);
          }
          return s;
        }, &ok);
        py::object result = out;
        if (return_pose) result = py::make_tuple(out, poses);
        return finish(result, mode, ok);
      },
      arg("collective"), arg("az0") = py::none(), arg("az90") = py::none(), py::kw_only(),
      arg("variant") = "exact", arg("model") = py::none(), arg("errors") = "raise", arg("return_pose") = false,
      "The servo mixer: pitch command -> servo angles (..., 3) (plate_pose, then servo_angles).\n"
      "Commands as for plate_pose. return_pose=True returns (phi, pose).");

  // ------------------------------------------------------------ tilt
  m.def(
      "tilt_angles",
      [](const py::object& pose) {
        const Batch b = broadcast({{pose, 3, "pose"}});
        Array out = b.zeros({2});
        double* o = out.mutable_data();
        run_rows(b, ErrorMode::raise, kPose, [&](py::ssize_t k) {
          const S s = check_finite(b.row(0, k), 3, 1);
          if (s) {
            const TiltAngles<double> t = tilt_angles(pose_at(b.row(0, k)));
            o[2 * k] = t.sigma_z, o[2 * k + 1] = t.sigma_x;
          }
          return s;
        });
        return scalar_or_array(out);
      },
      arg("pose"),
      "The paper's tilt angles (eq. 18-19): pose (..., 3) -> (sigma_Z, sigma_X) (..., 2),\n"
      "sigma_Z = phi_t(0) = alpha, sigma_X = phi_t(90 deg).");

  m.def(
      "euler_from_tilt",
      [](const py::object& tilt) {
        const Batch b = broadcast({{tilt, 2, "tilt"}});
        Array out = b.zeros({2});
        double* o = out.mutable_data();
        run_rows(b, ErrorMode::raise, {"sigma_z", "sigma_x"}, [&](py::ssize_t k) {
          const S s = check_finite(b.row(0, k), 2, 1);
          if (s) {
            const double* t = b.row(0, k);
            euler_from_tilt(TiltAngles<double>{t[0], t[1]}, o[2 * k], o[2 * k + 1]);
          }
          return s;
        });
        return scalar_or_array(out);
      },
      arg("tilt"),
      "Inverse of tilt_angles (eq. 20): (sigma_Z, sigma_X) (..., 2) -> (alpha, beta) (..., 2).");

  m.def(
      "slope",
      [](const py::object& pose, const py::object& psi) {
        const Batch b = broadcast({{pose, 3, "pose"}, {psi, 0, "psi"}});
        Array out = b.zeros();
        double* o = out.mutable_data();
        run_rows(b, ErrorMode::raise, names({kPose, {"psi"}}), [&](py::ssize_t k) {
          S s = check_finite(b.row(0, k), 3, 1);
          if (s) s = check_finite(b.row(1, k), 1, 4);
          if (s) o[k] = slope(pose_at(b.row(0, k)), *b.row(1, k));
          return s;
        });
        return scalar_or_array(out);
      },
      arg("pose"), arg("psi"),
      "Plate slope phi_t(psi) along the horizontal direction Ry(psi) e_x (paper eq. 17).");
}

}  // namespace swashplate::python
