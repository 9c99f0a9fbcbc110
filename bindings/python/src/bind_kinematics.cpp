// Kinematics of any mechanism: the plate side (servo angles, direct
// kinematics, assembly modes, Jacobian and bias, pose rates), the rotor side
// (blade pitches, Jacobian and bias), the mixer (three-point and
// first-harmonic commands) and the tilt angles. Every function takes whole
// batches (leading dimensions broadcast) and loops in C++; servo arrays have
// the model's n entries, blade arrays its n_b.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/core/rotor_kinematics.hpp"
#include "swashplate/core/tilt.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

// Non-finite check for inputs the core does not check itself: `index` is the
// 1-based position reported (as the core does).
S check_finite(const double* p, int n, int index) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) return S::fail(Error::non_finite_input, index + i);
  return S::success();
}

const std::vector<std::string> kPose = {"pose (h)", "pose (alpha)", "pose (beta)"};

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
    inputs = join({kPose, per_servo("phi", n)});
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

const std::vector<std::string> kCommand = {"collective", "az0", "az90"};
const std::vector<std::string> kHarmonic = {"collective", "lateral", "longitudinal"};

const char* const kCommandDoc =
    "Either one array of commands (..., 3) = (theta_0, theta_az0, theta_az90) or three arrays\n"
    "collective, az0, az90 that broadcast (rad).";
const char* const kHarmonicDoc =
    "The first-harmonic command of flight controllers (docs/model.md eq. 4.6): blade 1's pitch over\n"
    "one revolution has mean `collective` and first harmonic s (lateral cos psi - longitudinal sin psi),\n"
    "psi blade 1's azimuth (counter-clockwise from the nose seen from above), s = +1 for a ccw rotor,\n"
    "-1 for a cw one (the file's rotation): lateral > 0 rolls right, longitudinal > 0 pitches nose up.\n"
    "Either one array (..., 3) = (collective, lateral, longitudinal) or three arrays that broadcast (rad).";

// plate_pose / mix for one kind of command (PitchCommand or HarmonicCommand).
template <class Command>
py::object pose_of(const py::object& a, const py::object& b, const py::object& c, const std::string& closure,
                   const py::object& model, const std::string& errors, const std::vector<std::string>& inputs) {
  const ModelArg model_arg(model);
  const Model<double>& md = model_arg.get();
  const Closure cl = parse_closure(closure);
  const ErrorMode mode = parse_errors(errors);
  const Batch bt = command_batch(a, b, c, inputs);
  Array out = bt.zeros({3});
  Mask ok;
  run_rows(bt, mode, inputs, [&](py::ssize_t k) {
    PlatePose<double> x;
    const std::array<double, 3> v = command_values(bt, k);
    const S s = plate_pose(md, Command{v[0], v[1], v[2]}, cl, x);
    if (s) put_pose(out.mutable_data() + 3 * k, x);
    return s;
  }, &ok);
  return finish(out, mode, ok);
}

template <class Command>
py::object mix_of(const py::object& a, const py::object& b, const py::object& c, const std::string& closure,
                  const py::object& model, const std::string& errors, bool return_pose,
                  const std::vector<std::string>& inputs) {
  const ModelArg model_arg(model);
  const Model<double>& md = model_arg.get();
  const Closure cl = parse_closure(closure);
  const ErrorMode mode = parse_errors(errors);
  const Batch bt = command_batch(a, b, c, inputs);
  const int n = md.servo_count;
  Array out = bt.zeros({n}), poses = bt.zeros({3});
  Mask ok;
  run_rows(bt, mode, inputs, [&](py::ssize_t k) {
    ServoAngles<double> phi;
    PlatePose<double> x;
    const std::array<double, 3> v = command_values(bt, k);
    const S s = mix(md, Command{v[0], v[1], v[2]}, cl, phi, &x);
    if (s) {
      put_n(out.mutable_data() + n * k, phi.phi, n);
      put_pose(poses.mutable_data() + 3 * k, x);
    }
    return s;
  }, &ok);
  py::object result = out;
  if (return_pose) result = py::make_tuple(out, poses);
  return finish(result, mode, ok);
}

}  // namespace

void bind_kinematics(py::module_& m) {
  using py::arg;

  // ------------------------------------------------------------ plate side
  m.def(
      "servo_angles",
      [](const py::object& pose, const py::object& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const int n = md.servo_count;
        const Batch b = broadcast({{pose, 3, "pose"}});
        Array out = b.zeros({n});
        Mask ok;
        run_rows(b, mode, kPose, [&](py::ssize_t k) {
          ServoAngles<double> phi;
          const S s = servo_angles(md, pose_at(b.row(0, k)), phi);
          if (s) put_n(out.mutable_data() + n * k, phi.phi, n);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), py::kw_only(), arg("model") = py::none(), arg("errors") = "raise",
      "Inverse kinematics of the plate side, closed form on the working branch: plate pose\n"
      "(..., 3) = (h, alpha, beta) -> servo angles (..., n). Does not check the servo travel.");

  m.def(
      "direct_kinematics",
      [](const py::object& phi, const py::object& model, const std::string& errors, bool return_binding) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const int n = md.servo_count;
        const Batch b = broadcast({{phi, n, "phi"}});
        Array out = b.zeros({3}), bind = b.zeros();
        Mask ok;
        run_rows(b, mode, per_servo("phi", n), [&](py::ssize_t k) {
          PlatePose<double> x;
          const ServoAngles<double> a = servo_at(b.row(0, k), n);
          const S s = direct_kinematics(md, a, x);
          if (s) {
            put_pose(out.mutable_data() + 3 * k, x);
            bind.mutable_data()[k] = binding(md, x, a);
          }
          return s;
        }, &ok);
        py::object result = out;
        if (return_binding) result = py::make_tuple(out, scalar_or_array(bind));
        return finish(result, mode, ok);
      },
      arg("phi"), py::kw_only(), arg("model") = py::none(), arg("errors") = "raise", arg("return_binding") = false,
      "Direct kinematics of the plate side, working assembly mode (continuation from the design\n"
      "pose): servo angles (..., n) -> pose (..., 3). With 4 servos the pose is over-determined:\n"
      "the least-squares pose (minimising sum (|B_i - C_i| - l_i)^2). return_binding=True also\n"
      "returns the binding (...), the largest |rod-length mismatch| there (m; ~0 for 3 servos).");

  m.def(
      "track_pose",
      [](const py::object& phi, const py::object& seed, const py::object& model, int max_iterations,
         const std::string& errors, bool return_iterations) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        if (max_iterations < 1) raise_input("max_iterations must be at least 1");
        const int n = md.servo_count;
        const bool chain = seed.is_none();
        const Batch b = chain ? broadcast({{phi, n, "phi"}}) : broadcast({{phi, n, "phi"}, {seed, 3, "seed"}});
        Array out = b.zeros({3});
        py::array_t<int> iters(b.shape);
        std::fill(iters.mutable_data(), iters.mutable_data() + iters.size(), 0);
        PlatePose<double> last{};
        Mask ok;
        run_rows(b, mode, join({per_servo("phi", n), {"seed"}}), [&](py::ssize_t k) {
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
        }, &ok);
        py::object result = out;
        if (return_iterations) result = py::make_tuple(out, iters);
        return finish(result, mode, ok);
      },
      arg("phi"), arg("seed") = py::none(), py::kw_only(), arg("model") = py::none(), arg("max_iterations") = 20,
      arg("errors") = "raise", arg("return_iterations") = false,
      "Newton (3 servos) or Gauss-Newton (4) on the closures from a seed pose: servo angles\n"
      "(..., n) -> pose (..., 3). seed (..., 3) broadcasts against phi; seed=None treats the rows\n"
      "as a time series (C order): each row starts from the previous row's pose, the first from\n"
      "the design pose. return_iterations=True also returns the Newton steps per row.");

  m.def(
      "assembly_modes",
      [](const py::object& phi, const py::object& model) {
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

  m.def(
      "assembly_resultant",
      [](const py::object& phi, const py::object& alpha, const py::object& model) {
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

  // closure_residual and binding: f(model, pose, phi, out) per row, writing n
  // numbers (per_servo) or one (a scalar result).
  auto pose_phi = [](const py::object& pose, const py::object& phi, const py::object& model, bool per_row_servos,
                     auto&& f) {
    const ModelArg model_arg(model);
    const Model<double>& md = model_arg.get();
    const int n = md.servo_count;
    const Batch b = broadcast({{pose, 3, "pose"}, {phi, n, "phi"}});
    Array out = per_row_servos ? b.zeros({n}) : b.zeros();
    run_rows(b, ErrorMode::raise, join({kPose, per_servo("phi", n)}), [&](py::ssize_t k) {
      S s = check_finite(b.row(0, k), 3, 1);
      if (s) s = check_finite(b.row(1, k), n, 4);
      if (s) f(md, pose_at(b.row(0, k)), servo_at(b.row(1, k), n), out.mutable_data() + (per_row_servos ? n : 1) * k);
      return s;
    });
    return scalar_or_array(out);
  };

  m.def(
      "closure_residual",
      [pose_phi](const py::object& pose, const py::object& phi, const py::object& model) {
        return pose_phi(pose, phi, model, true, [](const Model<double>& md, const PlatePose<double>& x,
                                                   const ServoAngles<double>& a, double* o) {
          put_n(o, closure_residual(md, x, a), md.servo_count);
        });
      },
      arg("pose"), arg("phi"), py::kw_only(), arg("model") = py::none(),
      "Closure residuals |B_i - C_i| - l_i in metres (..., n): how far each pushrod is from its\n"
      "length (> 0 stretched); zero when assembled.");

  m.def(
      "binding",
      [pose_phi](const py::object& pose, const py::object& phi, const py::object& model) {
        return pose_phi(pose, phi, model, false, [](const Model<double>& md, const PlatePose<double>& x,
                                                const ServoAngles<double>& a, double* o) { *o = binding(md, x, a); });
      },
      arg("pose"), arg("phi"), py::kw_only(), arg("model") = py::none(),
      "The largest |closure residual| (m, (...)): 0 for 3 servos at a solved pose; with 4, how much\n"
      "the plate binds at these servo angles.");

  m.def(
      "servo_jacobian",
      [](const py::object& pose, const py::object& phi, const py::object& model, const std::string& errors,
         bool return_condition) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const int n = md.servo_count;
        const PlateBatch pb(md, pose, {}, phi);
        Array out = pb.b.zeros({n, 3});
        Array cond = pb.b.zeros();
        Mask ok;
        run_rows(pb.b, mode, pb.inputs, [&](py::ssize_t k) {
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
        }, &ok);
        py::object result = out;
        if (return_condition) result = py::make_tuple(out, scalar_or_array(cond));
        return finish(result, mode, ok);
      },
      arg("pose"), arg("phi") = py::none(), py::kw_only(), arg("model") = py::none(), arg("errors") = "raise",
      arg("return_condition") = false,
      "The servo Jacobian J = d phi / d x (..., n, 3): phi_dot = J x_dot, x = (h, alpha, beta).\n"
      "phi=None: the servo angles of the pose by inverse kinematics. return_condition=True also\n"
      "returns the scaled condition number per row.");

  m.def(
      "servo_bias",
      [](const py::object& pose, const py::object& x_dot, const py::object& phi, const py::object& model,
         const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const int n = md.servo_count;
        const PlateBatch pb(md, pose, {{x_dot, 3, "x_dot"}}, phi);
        Array out = pb.b.zeros({n});
        Mask ok;
        run_rows(pb.b, mode, pb.inputs, [&](py::ssize_t k) {
          PlateLoops<double> L;
          S s = pb.loops(md, k, L);
          ServoVector<double> xi;
          if (s) s = servo_bias(L, md, vec3_at(pb.rate(0, k)), xi);
          if (s) put_n(out.mutable_data() + n * k, xi, n);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("x_dot"), arg("phi") = py::none(), py::kw_only(), arg("model") = py::none(),
      arg("errors") = "raise",
      "Acceleration bias xi (..., n): phi_ddot = J x_ddot + xi for pose rates x_dot (..., 3).\n"
      "phi=None: by inverse kinematics.");

  m.def(
      "pose_rates",
      [](const py::object& pose, const py::object& phi_dot, const py::object& phi, const py::object& model,
         const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const int n = md.servo_count;
        const PlateBatch pb(md, pose, {{phi_dot, n, "phi_dot"}}, phi);
        Array out = pb.b.zeros({3});
        Mask ok;
        run_rows(pb.b, mode, pb.inputs, [&](py::ssize_t k) {
          PlateLoops<double> L;
          S s = pb.loops(md, k, L);
          Vec3<double> xd;
          if (s) s = pose_rates(L, md, servo_at(pb.rate(0, k), n).phi, xd);
          if (s) put_n(out.mutable_data() + 3 * k, xd, 3);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("phi_dot"), arg("phi") = py::none(), py::kw_only(), arg("model") = py::none(),
      arg("errors") = "raise",
      "The inverse velocity problem: servo rates (..., n) -> pose rates x_dot (..., 3); with 4\n"
      "servos the least-squares solution (exact for consistent rates).");

  m.def(
      "pose_accelerations",
      [](const py::object& pose, const py::object& phi_dot, const py::object& phi_ddot, const py::object& phi,
         const py::object& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const ErrorMode mode = parse_errors(errors);
        const int n = md.servo_count;
        const PlateBatch pb(md, pose, {{phi_dot, n, "phi_dot"}, {phi_ddot, n, "phi_ddot"}}, phi);
        Array xd_out = pb.b.zeros({3}), xdd_out = pb.b.zeros({3});
        Mask ok;
        run_rows(pb.b, mode, pb.inputs, [&](py::ssize_t k) {
          PlateLoops<double> L;
          S s = pb.loops(md, k, L);
          Vec3<double> xd, xdd;
          if (s) s = pose_accelerations(L, md, servo_at(pb.rate(0, k), n).phi, servo_at(pb.rate(1, k), n).phi, xd, xdd);
          if (s) {
            put_n(xd_out.mutable_data() + 3 * k, xd, 3);
            put_n(xdd_out.mutable_data() + 3 * k, xdd, 3);
          }
          return s;
        }, &ok);
        return finish(py::make_tuple(xd_out, xdd_out), mode, ok);
      },
      arg("pose"), arg("phi_dot"), arg("phi_ddot"), arg("phi") = py::none(), py::kw_only(),
      arg("model") = py::none(), arg("errors") = "raise",
      "The inverse acceleration problem: servo rates and accelerations (..., n) -> (x_dot, x_ddot),\n"
      "each (..., 3).");

  // ------------------------------------------------------------ rotor side
  const std::vector<std::string> pose_azimuth = join({kPose, {"azimuth"}});
  m.def(
      "blade_pitch",
      [pose_azimuth](const py::object& pose, const py::object& azimuth, const std::string& closure,
                     const py::object& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Closure c = parse_closure(closure);
        const ErrorMode mode = parse_errors(errors);
        const int nb = md.rotor.blades;
        const Batch b = broadcast({{pose, 3, "pose"}, {azimuth, 0, "azimuth"}});
        Array out = b.zeros({nb});
        Mask ok;
        run_rows(b, mode, pose_azimuth, [&](py::ssize_t k) {
          BladePitch<double> th;
          const S s = blade_pitch(md, pose_at(b.row(0, k)), *b.row(1, k), c, th);
          if (s) put_n(out.mutable_data() + nb * k, th.theta, nb);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("azimuth"), py::kw_only(), arg("closure") = "exact", arg("model") = py::none(),
      arg("errors") = "raise",
      "Blade pitches from the plate pose (..., 3) and the rotor azimuth theta_t (...), closed\n"
      "form: (..., n_b) = (theta_b1..theta_bn_b), blade k at azimuth theta_t + 2 pi (k - 1) / n_b.\n"
      "closure: 'exact' (the 3-D closure) or 'paper' (the paper's planar closure, eq. 24: the\n"
      "paper's rotor topology only, else InputError closure_unsupported).");

  m.def(
      "rotor_jacobian",
      [pose_azimuth](const py::object& pose, const py::object& azimuth, const std::string& closure,
                     const py::object& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Closure c = parse_closure(closure);
        const ErrorMode mode = parse_errors(errors);
        const int nb = md.rotor.blades;
        const Batch b = broadcast({{pose, 3, "pose"}, {azimuth, 0, "azimuth"}});
        Array out = b.zeros({nb, 4});
        Mask ok;
        run_rows(b, mode, pose_azimuth, [&](py::ssize_t k) {
          RotorJacobian<double> J;
          const S s = rotor_jacobian(md, pose_at(b.row(0, k)), *b.row(1, k), c, J);
          if (s)
            for (int i = 0; i < nb; ++i)
              for (int j = 0; j < 4; ++j) out.mutable_data()[4 * nb * k + 4 * i + j] = J(i, j);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("azimuth"), py::kw_only(), arg("closure") = "exact", arg("model") = py::none(),
      arg("errors") = "raise",
      "The rotor Jacobian J_R (..., n_b, 4): theta_b_dot = J_R (h_dot, alpha_dot, beta_dot,\n"
      "theta_t_dot).");

  m.def(
      "rotor_bias",
      [pose_azimuth](const py::object& pose, const py::object& azimuth, const py::object& x_dot,
                     const py::object& azimuth_rate, const std::string& closure, const py::object& model,
                     const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Closure c = parse_closure(closure);
        const ErrorMode mode = parse_errors(errors);
        const int nb = md.rotor.blades;
        const Batch b = broadcast(
            {{pose, 3, "pose"}, {azimuth, 0, "azimuth"}, {x_dot, 3, "x_dot"}, {azimuth_rate, 0, "azimuth_rate"}});
        Array out = b.zeros({nb});
        Mask ok;
        run_rows(b, mode, join({pose_azimuth, {"x_dot or azimuth_rate"}}), [&](py::ssize_t k) {
          BladeVector<double> xi;
          const S s = rotor_bias(md, pose_at(b.row(0, k)), *b.row(1, k), c, vec3_at(b.row(2, k)), *b.row(3, k), xi);
          if (s) put_n(out.mutable_data() + nb * k, xi, nb);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("pose"), arg("azimuth"), arg("x_dot"), arg("azimuth_rate"), py::kw_only(), arg("closure") = "exact",
      arg("model") = py::none(), arg("errors") = "raise",
      "Rotor acceleration bias xi (..., n_b): theta_b_ddot = J_R (x_ddot, theta_t_ddot) + xi, for\n"
      "pose rates x_dot (..., 3) and rotor speed azimuth_rate (...; < 0 for a rotor turning\n"
      "clockwise seen from above).");

  // ------------------------------------------------------------ mixer
  m.def(
      "plate_pose",
      [](const py::object& collective, const py::object& az0, const py::object& az90, const std::string& closure,
         const py::object& model, const std::string& errors) {
        return pose_of<PitchCommand<double>>(collective, az0, az90, closure, model, errors, kCommand);
      },
      arg("collective"), arg("az0") = py::none(), arg("az90") = py::none(), py::kw_only(),
      arg("closure") = "exact", arg("model") = py::none(), arg("errors") = "raise",
      (std::string("The mixer's first half: three-point pitch command -> plate pose (..., 3). theta_0\n"
                   "fixes h (the pitch a level plate gives blade 1), theta_az0 and theta_az90 are blade 1's\n"
                   "pitch at rotor azimuth 0 and 90 deg. ") + kCommandDoc).c_str());

  m.def(
      "mix",
      [](const py::object& collective, const py::object& az0, const py::object& az90, const std::string& closure,
         const py::object& model, const std::string& errors, bool return_pose) {
        return mix_of<PitchCommand<double>>(collective, az0, az90, closure, model, errors, return_pose, kCommand);
      },
      arg("collective"), arg("az0") = py::none(), arg("az90") = py::none(), py::kw_only(),
      arg("closure") = "exact", arg("model") = py::none(), arg("errors") = "raise", arg("return_pose") = false,
      (std::string("The servo mixer: three-point pitch command -> servo angles (..., n) (plate_pose, then\n"
                   "servo_angles); servo_travel_exceeded outside the travel. return_pose=True returns\n"
                   "(phi, pose). ") + kCommandDoc).c_str());

  m.def(
      "plate_pose_harmonic",
      [](const py::object& collective, const py::object& lateral, const py::object& longitudinal,
         const std::string& closure, const py::object& model, const std::string& errors) {
        return pose_of<HarmonicCommand<double>>(collective, lateral, longitudinal, closure, model, errors, kHarmonic);
      },
      arg("collective"), arg("lateral") = py::none(), arg("longitudinal") = py::none(), py::kw_only(),
      arg("closure") = "exact", arg("model") = py::none(), arg("errors") = "raise",
      (std::string("First-harmonic command -> plate pose (..., 3), by Newton on the discrete Fourier\n"
                   "coefficients of blade 1's pitch. ") + kHarmonicDoc).c_str());

  m.def(
      "mix_harmonic",
      [](const py::object& collective, const py::object& lateral, const py::object& longitudinal,
         const std::string& closure, const py::object& model, const std::string& errors, bool return_pose) {
        return mix_of<HarmonicCommand<double>>(collective, lateral, longitudinal, closure, model, errors, return_pose,
                                               kHarmonic);
      },
      arg("collective"), arg("lateral") = py::none(), arg("longitudinal") = py::none(), py::kw_only(),
      arg("closure") = "exact", arg("model") = py::none(), arg("errors") = "raise", arg("return_pose") = false,
      (std::string("The servo mixer for a first-harmonic command: -> servo angles (..., n).\n"
                   "return_pose=True returns (phi, pose). ") + kHarmonicDoc).c_str());

  m.def(
      "design_command",
      [](const py::object& model) {
        const ModelArg model_arg(model);
        const PitchCommand<double> c = design_command(model_arg.get());
        Array a(Shape{3});
        a.mutable_data()[0] = c.collective, a.mutable_data()[1] = c.az0, a.mutable_data()[2] = c.az90;
        return a;
      },
      py::kw_only(), arg("model") = py::none(),
      "The design command (3,): blade 1's pitch at the design pose as (collective, az0, az90) (a\n"
      "level plate gives the same pitch at every azimuth); mix() of it is phi_ref.");

  // ------------------------------------------------------------ tilt
  m.def(
      "tilt_angles",
      [](const py::object& pose, const py::object& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Batch b = broadcast({{pose, 3, "pose"}});
        Array out = b.zeros({2});
        run_rows(b, ErrorMode::raise, kPose, [&](py::ssize_t k) {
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

  m.def(
      "pose_from_tilt",
      [](const py::object& tilt, const py::object& model) {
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

  m.def(
      "slope",
      [pose_azimuth](const py::object& pose, const py::object& psi, const py::object& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Batch b = broadcast({{pose, 3, "pose"}, {psi, 0, "psi"}});
        Array out = b.zeros();
        run_rows(b, ErrorMode::raise, join({kPose, {"psi"}}), [&](py::ssize_t k) {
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

}  // namespace swashplate::python
