// Inverse dynamics (with the per-body split), the dependent motion, the
// prescribed scenarios and run_scenario as `simulate`, for any mechanism:
// servo arrays have the model's n entries, blade arrays its n_b.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/analysis/commanded_motion.hpp"
#include "swashplate/analysis/scenario.hpp"
#include "swashplate/analysis/simulation.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/core/plate_kinematics.hpp"
#include "swashplate/io/commands_file.hpp"
#include "swashplate/io/numbers.hpp"
#include "swashplate/io/read_file.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

// The inputs in the order of the core's non_finite_input index
// (core/dynamics.cpp): q = (phi, azimuth), its rates, its accelerations, the
// seed, the blade moments.
std::vector<std::string> state_inputs(const Model<double>& m) {
  const int n = m.servo_count;
  return join({per_servo("phi", n), {"azimuth"}, per_servo("phi_dot", n), {"azimuth_rate"},
               per_servo("phi_ddot", n), {"azimuth_accel"}, {"seed"}, per_blade("moments", m.rotor.blades)});
}

// Arrays of a batch of inverse dynamics results, filled row by row. A
// Torques is stored as n + 4 numbers: tau_1..n, tau_t, pose_force (3).
struct DynamicsArrays {
  int n, nb, w;
  Array total, without, inertia, gravity, parts;  // (..., w) and (..., kPartCount * w)
  Array pose, x_dot, x_ddot, pitch, pitch_dot, pitch_ddot, binding;

  DynamicsArrays(const Batch& b, const Model<double>& m, bool torques = true)
      : n(m.servo_count), nb(m.rotor.blades), w(m.servo_count + 4) {
    const py::ssize_t tw = torques ? w : 0, pw = torques ? py::ssize_t(kPartCount) * w : 0;
    total = b.zeros({tw});
    without = b.zeros({tw});
    inertia = b.zeros({pw});
    gravity = b.zeros({pw});
    parts = b.zeros({pw});
    pose = b.zeros({3});
    x_dot = b.zeros({3});
    x_ddot = b.zeros({3});
    pitch = b.zeros({nb});
    pitch_dot = b.zeros({nb});
    pitch_ddot = b.zeros({nb});
    binding = b.zeros();
  }

  void put(double* o, const Torques<double>& t) const {
    put_n(o, t.tau, n);
    o[n] = t.tau_t;
    put_n(o + n + 1, t.pose_force, 3);
  }

  void write_motion(py::ssize_t k, const DependentMotion<double>& m) {
    put_pose(pose.mutable_data() + 3 * k, m.pose);
    put_n(x_dot.mutable_data() + 3 * k, m.x_dot, 3);
    put_n(x_ddot.mutable_data() + 3 * k, m.x_ddot, 3);
    put_n(pitch.mutable_data() + nb * k, m.pitch.theta, nb);
    put_n(pitch_dot.mutable_data() + nb * k, m.pitch_dot, nb);
    put_n(pitch_ddot.mutable_data() + nb * k, m.pitch_ddot, nb);
    binding.mutable_data()[k] = m.binding;
  }

  void write(py::ssize_t k, const InverseDynamics<double>& r) {
    put(total.mutable_data() + w * k, r.total);
    put(without.mutable_data() + w * k, r.without_loads());
    for (int p = 0; p < kPartCount; ++p) {
      const py::ssize_t o = py::ssize_t(kPartCount) * w * k + w * p;
      put(inertia.mutable_data() + o, r.inertia[p]);
      put(gravity.mutable_data() + o, r.gravity[p]);
      put(parts.mutable_data() + o, r.part(Part(p)));
    }
    write_motion(k, r.motion);
  }

  // {"tau": (..., n), "tau_t": (...), "pose_force": (..., 3)} viewing a Torques at `offset` of `base`.
  py::dict torques(const Array& base, py::ssize_t offset) const {
    py::dict d;
    d["tau"] = view_last(base, offset, n);
    d["tau_t"] = view_last(base, offset + n, 0);
    d["pose_force"] = view_last(base, offset + n + 1, 3);
    return d;
  }
  py::dict by_part(const Array& base) const {
    py::dict d;
    for (int p = 0; p < kPartCount; ++p) d[to_string(Part(p))] = torques(base, py::ssize_t(w) * p);
    return d;
  }

  py::dict motion() const {
    py::dict d;
    d["pose"] = pose;
    d["x_dot"] = x_dot;
    d["x_ddot"] = x_ddot;
    d["theta_b"] = pitch;
    d["theta_b_dot"] = pitch_dot;
    d["theta_b_ddot"] = pitch_ddot;
    d["binding"] = scalar_or_array(binding);
    return d;
  }

  py::dict dict() const {
    py::dict d = torques(total, 0);
    d["simplified"] = torques(parts, py::ssize_t(w) * int(Part::loads));
    d["without_loads"] = torques(without, 0);
    d["parts"] = by_part(parts);
    d["inertia"] = by_part(inertia);
    d["gravity"] = by_part(gravity);
    d["motion"] = motion();
    return d;
  }
};

// The batched state: phi, phi_dot, phi_ddot (..., n), azimuth, azimuth_rate,
// azimuth_accel (...), then the optional moments (..., n_b) and seed (..., 3).
struct StateBatch {
  Batch b;
  int n;
  std::size_t moments = 0, seed = 0;  // argument positions (0: not given)

  StateBatch(const Model<double>& m, const py::object& phi, const ArrayLike& phi_dot, const ArrayLike& phi_ddot,
             const ArrayLike& azimuth, const ArrayLike& azimuth_rate, const ArrayLike& azimuth_accel,
             const py::object& moments_arg, const py::object& seed_arg)
      : n(m.servo_count) {
    std::vector<Arg> args{{phi, n, "phi"},         {phi_dot, n, "phi_dot"},           {phi_ddot, n, "phi_ddot"},
                          {azimuth, 0, "azimuth"}, {azimuth_rate, 0, "azimuth_rate"}, {azimuth_accel, 0, "azimuth_accel"}};
    if (!moments_arg.is_none()) {
      moments = args.size();
      args.push_back({moments_arg, m.rotor.blades, "moments"});
    }
    if (!seed_arg.is_none()) {
      seed = args.size();
      args.push_back({seed_arg, 3, "seed"});
    }
    b = broadcast(args);
  }

  MechanismState<double> state(py::ssize_t k) const {
    MechanismState<double> s;
    s.phi = servo_at(b.row(0, k), n).phi;
    s.phi_dot = servo_at(b.row(1, k), n).phi;
    s.phi_ddot = servo_at(b.row(2, k), n).phi;
    s.azimuth = *b.row(3, k);
    s.azimuth_rate = *b.row(4, k);
    s.azimuth_accel = *b.row(5, k);
    return s;
  }
  BladeMoments<double> loads(py::ssize_t k, int blades) const {
    BladeMoments<double> l;
    if (moments) put_n(l.moment.data(), b.row(moments, k), blades);
    return l;
  }
};

// Where each row's plate pose is found: by continuation from the design pose
// (direct_kinematics, as batch_inverse_dynamics does: the rows are
// independent; the default), by tracking from the row's `seed` pose, or from
// the previous row (series=True: a time series in C order, the first row by
// continuation).
enum class Seeding { independent, given, series };

Seeding seeding(const ArrayLikeOrNone& seed, bool series) {
  if (!seed.is_none() && series) raise_input("give either seed or series=True, not both");
  return !seed.is_none() ? Seeding::given : series ? Seeding::series : Seeding::independent;
}

// The tracking seed of row k (null: continuation). A given pose is a previous
// sample on the working mode with the servo angles of that pose.
S tracking_seed(const Model<double>& m, Seeding how, const StateBatch& sb, py::ssize_t k, bool have_last,
                const TrackingSeed<double>& last, TrackingSeed<double>& out, const TrackingSeed<double>*& use) {
  use = nullptr;
  if (how == Seeding::series && have_last) {
    out = last;
    use = &out;
  } else if (how == Seeding::given) {
    const double* p = sb.b.row(sb.seed, k);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      return S::fail(Error::non_finite_input, 1 + 3 * (m.servo_count + 1));
    out.pose = out.guess = pose_at(p);
    const S s = servo_angles(m, out.pose, out.phi);
    if (!s) return s;
    use = &out;
  }
  return S::success();
}

// The next row's seed in a series: this row's pose and servo angles.
void remember(const DependentMotion<double>& dm, const MechanismState<double>& s, TrackingSeed<double>& last) {
  last.pose = last.guess = dm.pose;
  last.phi.phi = s.phi;
}

const DependentMotion<double>& motion_of(const InverseDynamics<double>& r) { return r.motion; }
const DependentMotion<double>& motion_of(const DependentMotion<double>& r) { return r; }

// The rows of a state batch, each solved by solve(state, k, seed, result)
// (seed: null for continuation) with the seeding `how`; write(k, result) for
// the rows that succeed. Returns the mask of errors="mask".
template <class Result, class Solve, class Write>
Mask solve_rows(const Model<double>& md, Seeding how, const StateBatch& sb, ErrorMode mode, Solve&& solve,
                Write&& write) {
  TrackingSeed<double> last, here;
  bool have_last = false;
  Mask ok;
  run_rows(sb.b, mode, state_inputs(md), [&](py::ssize_t k) {
    const TrackingSeed<double>* use = nullptr;
    const MechanismState<double> st = sb.state(k);
    S s = tracking_seed(md, how, sb, k, have_last, last, here, use);
    Result r;
    if (s) s = solve(st, k, use, r);
    if (s) {
      write(k, r);
      remember(motion_of(r), st, last);
      have_last = true;
    }
    return s;
  }, &ok);
  return ok;
}

const char* const kSeedDoc =
    "The plate pose of each row: by default the rows are independent, each found by\n"
    "continuation from the design pose (direct_kinematics, the working assembly mode); `seed`\n"
    "(..., 3) tracks each row from the given pose (a pose on the working mode); series=True\n"
    "treats the rows as a time series (C order), each tracked from the previous row, the first\n"
    "by continuation (as simulate does: faster; a jump to another assembly mode is detected\n"
    "and recovered).";

std::string wave_repr(const WaveTerm& w) {
  return "WaveTerm(amplitude=" + num(w.amplitude) + ", w1=" + num(w.w1) + ", p1=" + num(w.p1) + ", w2=" + num(w.w2) +
         ", p2=" + num(w.p2) + ")";
}

// A scenario usable on this model (InputError otherwise).
void check_scenario(const Scenario& s, const Model<double>& m) {
  if (s.check()[0] != '\0') raise_error(Error::invalid_argument, std::string("invalid scenario: ") + s.check());
  if (s.driven > m.servo_count)
    raise_input("the scenario drives " + std::to_string(s.driven) + " servos, the mechanism has " +
                std::to_string(m.servo_count));
}

// The model of the driven servos alone (run_motion's, for follow_undriven).
Model<double> driven_model(const Model<double>& m, int driven) {
  Model<double> three = m;
  three.servo_count = std::min(driven, m.servo_count);
  return three;
}

// The state arrays of a scenario's samples: phi, phi_dot, phi_ddot (..., n),
// the rotor (...) and the moments (..., n_b).
struct StateArrays {
  int n, nb;
  Array phi, phi_dot, phi_ddot, azimuth, azimuth_rate, azimuth_accel, moments;
  StateArrays(const Batch& b, const Model<double>& m) : n(m.servo_count), nb(m.rotor.blades) {
    phi = b.zeros({n}), phi_dot = b.zeros({n}), phi_ddot = b.zeros({n});
    azimuth = b.zeros(), azimuth_rate = b.zeros(), azimuth_accel = b.zeros();
    moments = b.zeros({nb});
  }
  void write(py::ssize_t k, const MechanismState<double>& s, const BladeMoments<double>& l) {
    put_n(phi.mutable_data() + n * k, s.phi, n);
    put_n(phi_dot.mutable_data() + n * k, s.phi_dot, n);
    put_n(phi_ddot.mutable_data() + n * k, s.phi_ddot, n);
    azimuth.mutable_data()[k] = s.azimuth;
    azimuth_rate.mutable_data()[k] = s.azimuth_rate;
    azimuth_accel.mutable_data()[k] = s.azimuth_accel;
    put_n(moments.mutable_data() + nb * k, l.moment, nb);
  }
  void into(py::dict& d) const {
    d["phi"] = phi;
    d["phi_dot"] = phi_dot;
    d["phi_ddot"] = phi_ddot;
    d["azimuth"] = scalar_or_array(azimuth);
    d["azimuth_rate"] = scalar_or_array(azimuth_rate);
    d["azimuth_accel"] = scalar_or_array(azimuth_accel);
    d["moments"] = moments;
  }
};

void bind_scenario(py::module_& m) {
  using py::arg;
  py::class_<WaveTerm> wave(m, "WaveTerm", "One term amplitude sin(w1 t + p1) cos(w2 t + p2) of a servo trajectory.");
  wave.def(py::init([](double amplitude, double w1, double p1, double w2, double p2) {
             return WaveTerm{amplitude, w1, p1, w2, p2};
           }),
           arg("amplitude") = 0.0, arg("w1") = 0.0, arg("p1") = 0.0, arg("w2") = 0.0, arg("p2") = 0.0)
      .def_readwrite("amplitude", &WaveTerm::amplitude, "rad")
      .def_readwrite("w1", &WaveTerm::w1, "rad/s")
      .def_readwrite("p1", &WaveTerm::p1, "rad")
      .def_readwrite("w2", &WaveTerm::w2, "rad/s")
      .def_readwrite("p2", &WaveTerm::p2, "rad")
      .def("__repr__", &wave_repr);
  def_copy(wave);

  py::class_<ServoTrajectory> traj(m, "ServoTrajectory", "phi_i(t) = offset + sum of at most 4 WaveTerm terms.");
  traj.def(py::init<>())
      .def_readwrite("offset", &ServoTrajectory::offset, "rad")
      .def_property(
          "terms",
          [](py::object self) {
            ServoTrajectory& t = self.cast<ServoTrajectory&>();
            py::list out;
            for (int k = 0; k < t.count; ++k)
              out.append(py::cast(&t.term[k], py::return_value_policy::reference_internal, self));
            return out;
          },
          [](ServoTrajectory& t, const py::sequence& items) {
            const py::ssize_t n = py::len(items);
            if (n > ServoTrajectory::kMaxTerms)
              raise_input("a servo trajectory has at most " + std::to_string(ServoTrajectory::kMaxTerms) +
                          " terms, got " + std::to_string(n));
            WaveTerm copy[ServoTrajectory::kMaxTerms];
            for (py::ssize_t k = 0; k < n; ++k) copy[k] = items[k].cast<WaveTerm>();
            for (py::ssize_t k = 0; k < ServoTrajectory::kMaxTerms; ++k) t.term[k] = k < n ? copy[k] : WaveTerm{};
            t.count = int(n);
          },
          "the terms (a list of live references; assign a list of at most 4 to change them)")
      .def("__repr__", [](const ServoTrajectory& t) {
        std::string s = "ServoTrajectory(offset=" + num(t.offset) + ", terms=[";
        for (int k = 0; k < t.count; ++k) s += std::string(k ? ", " : "") + wave_repr(t.term[k]);
        return s + "])";
      });
  def_copy(traj);

  py::class_<Scenario> sc(m, "Scenario",
                          "A prescribed motion of the driven servos and the rotor with the blade-moment law\n"
                          "M_bk = A_m sin(nu t - 2 pi (k - 1) / n_b) cos(nu t), sampled at t_begin, t_begin + dt,\n"
                          "..., t_end. On a 4-servo plate with 3 driven servos the fourth follows the plate\n"
                          "(its angle from the pose servos 1-3 set: no binding). Scenario() drives 3 servos\n"
                          "that do not move; Scenario.paper() is the paper's example.");
  sc.def(py::init<>()).def_static("paper", &Scenario::paper, "The paper's example (docs/model.md, section 6).");
  def_counted(sc, "servos", &Scenario::servo, &Scenario::driven, 1, kMaxServos,
              "the trajectories of the driven servos 1..len(servos) (a list of live references; assign a\n"
              "sequence of 1 to 4 ServoTrajectory to replace them)");
  sc.def_readwrite("rotor_speed", &Scenario::rotor_speed, "theta_t_dot, rad/s (150 rpm = 5 pi)")
      .def_readwrite("rotor_phase", &Scenario::rotor_phase, "theta_t(0), rad")
      .def_readwrite("moment_amplitude", &Scenario::moment_amplitude, "A_m, N m")
      .def_readwrite("moment_frequency", &Scenario::moment_frequency, "nu, rad/s")
      .def_readwrite("t_begin", &Scenario::t_begin, "s")
      .def_readwrite("t_end", &Scenario::t_end, "s")
      .def_readwrite("dt", &Scenario::dt, "s")
      .def("samples", &Scenario::samples, "Number of samples (both ends included); 0 if check() fails.")
      .def("time", &Scenario::time, arg("k"), "Time of sample k (s).")
      .def(
          "times",
          [](const Scenario& s) {
            const long n = s.samples();
            py::array_t<double> t(n);
            for (long k = 0; k < n; ++k) t.mutable_data()[k] = s.time(k);
            return t;
          },
          "All sample times (s), shape (samples(),).")
      .def("check", [](const Scenario& s) { return std::string(s.check()); },
           "Empty when the scenario makes sense; otherwise why not.")
      .def(
          "sample",
          [](const Scenario& s, const ArrayLike& t, const ModelLike& model) {
            const ModelArg model_arg(model);
            const Model<double>& md = model_arg.get();
            check_scenario(s, md);
            const Model<double> three = driven_model(md, s.driven);
            const Batch b = broadcast({{t, 0, "t"}});
            StateArrays out(b, md);
            run_rows(b, ErrorMode::raise, {"t"}, [&](py::ssize_t k) {
              const double tk = *b.row(0, k);
              if (!std::isfinite(tk)) return S::fail(Error::non_finite_input, 1);
              MechanismState<double> st;
              BladeMoments<double> l;
              sample(s, tk, md.rotor.blades, st, l);
              const S f = follow_undriven<double>(md, three, s.driven, st, nullptr);
              if (f) out.write(k, st, l);
              return f;
            });
            py::dict d;
            out.into(d);
            return d;
          },
          arg("t"), py::kw_only(), arg("model") = py::none(),
          "The state and loads at times t (...) on the model's mechanism: a dict with phi, phi_dot,\n"
          "phi_ddot (..., n), azimuth, azimuth_rate, azimuth_accel (...) and moments (..., n_b), the\n"
          "keyword arguments of inverse_dynamics. Servos the scenario does not drive follow the\n"
          "plate (each row by continuation from the design pose).")
      .def("__repr__", [](const Scenario& s) {
        return "<swashplate.Scenario " + std::to_string(s.driven) + " driven servos, t=[" + num(s.t_begin) + ", " +
               num(s.t_end) + "] s by " + num(s.dt) + " s, rotor " + num(s.rotor_speed) + " rad/s, A_m " +
               num(s.moment_amplitude) + " N m>";
      });
  def_copy(sc);
}

}  // namespace

namespace {

void def_inverse_dynamics(py::module_& m) {
  using py::arg;
  m.def(
      "inverse_dynamics",
      [](const ArrayLike& phi, const ArrayLike& phi_dot, const ArrayLike& phi_ddot, const ArrayLike& azimuth,
         const ArrayLike& azimuth_rate, const ArrayLike& azimuth_accel, const ArrayLikeOrNone& moments,
         const std::string& closure, const ModelLike& model, const ArrayLikeOrNone& seed, bool series,
         const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Closure c = parse_closure(closure);
        const ErrorMode mode = parse_errors(errors);
        const Seeding how = seeding(seed, series);
        const StateBatch sb(md, phi, phi_dot, phi_ddot, azimuth, azimuth_rate, azimuth_accel, moments, seed);
        DynamicsArrays out(sb.b, md);
        const Mask ok = solve_rows<InverseDynamics<double>>(
            md, how, sb, mode,
            [&](const MechanismState<double>& st, py::ssize_t k, const TrackingSeed<double>* use,
                InverseDynamics<double>& r) {
              return inverse_dynamics(md, st, sb.loads(k, md.rotor.blades), c, r, use);
            },
            [&](py::ssize_t k, const InverseDynamics<double>& r) { out.write(k, r); });
        return finish(out.dict(), mode, ok);
      },
      arg("phi"), arg("phi_dot"), arg("phi_ddot"), arg("azimuth"), arg("azimuth_rate"), arg("azimuth_accel") = 0.0,
      arg("moments") = py::none(), py::kw_only(), arg("closure") = to_string(Closure::exact), arg("model") = py::none(),
      arg("seed") = py::none(), arg("series") = false, arg("errors") = "raise",
      (std::string(
           "Inverse dynamics by virtual work (docs/model.md, section 5) at states: servo angles, rates\n"
           "and accelerations phi, phi_dot, phi_ddot (..., n), the rotor azimuth, speed and\n"
           "acceleration (...), the blade moments (..., n_b) in N m about +u_k (None: zero). Returns\n"
           "a dict: 'tau' (..., n) servo torques (N m, + toward increasing phi_i; with 4 servos one\n"
           "distribution of the balancing torques), 'tau_t' (...) shaft torque, 'pose_force' (..., 3) the\n"
           "generalised force Q_x on the pose that tau balances (J^T tau = -Q_x), 'simplified' and\n"
           "'without_loads' ({'tau', 'tau_t', 'pose_force'}: the loads only; inertia and gravity\n"
           "only), 'parts', 'inertia', 'gravity' (per body of PARTS) and 'motion' (pose, x_dot,\n"
           "x_ddot (..., 3), theta_b, theta_b_dot, theta_b_ddot (..., n_b), binding (...)).\n") +
       kSeedDoc)
          .c_str());
}

void def_dependent_motion(py::module_& m) {
  using py::arg;
  m.def(
      "dependent_motion",
      [](const ArrayLike& phi, const ArrayLike& phi_dot, const ArrayLike& phi_ddot, const ArrayLike& azimuth,
         const ArrayLike& azimuth_rate, const ArrayLike& azimuth_accel, const std::string& closure,
         const ModelLike& model, const ArrayLikeOrNone& seed, bool series, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Closure c = parse_closure(closure);
        const ErrorMode mode = parse_errors(errors);
        const Seeding how = seeding(seed, series);
        const StateBatch sb(md, phi, phi_dot, phi_ddot, azimuth, azimuth_rate, azimuth_accel, py::none(), seed);
        DynamicsArrays out(sb.b, md, false);
        const Mask ok = solve_rows<DependentMotion<double>>(
            md, how, sb, mode,
            [&](const MechanismState<double>& st, py::ssize_t, const TrackingSeed<double>* use,
                DependentMotion<double>& dm) { return dependent_motion(md, st, c, dm, use); },
            [&](py::ssize_t k, const DependentMotion<double>& dm) { out.write_motion(k, dm); });
        return finish(out.motion(), mode, ok);
      },
      arg("phi"), arg("phi_dot"), arg("phi_ddot"), arg("azimuth"), arg("azimuth_rate"), arg("azimuth_accel") = 0.0,
      py::kw_only(), arg("closure") = to_string(Closure::exact), arg("model") = py::none(), arg("seed") = py::none(),
      arg("series") = false, arg("errors") = "raise",
      "The dependent motion alone at states as for inverse_dynamics: a dict with pose, x_dot,\n"
      "x_ddot (..., 3), theta_b, theta_b_dot, theta_b_ddot (..., n_b) and binding (...). seed\n"
      "and series as for inverse_dynamics.");
}

void def_simulate(py::module_& m) {
  using py::arg;
  m.def(
      "simulate",
      [](const OrNone<Scenario>& scenario, const std::string& closure, const ModelLike& model, const TextPathOrNone& commands,
         bool loads) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Closure c = parse_closure(closure);
        Scenario s = scenario.is_none() ? Scenario::paper() : scenario.cast<Scenario>();
        if (!loads) s.moment_amplitude = 0;
        check_scenario(s, md);
        // A command history (the CSV of swash simulate --commands): the
        // scenario gives the rotor speed, phase and moment law it leaves out.
        CommandHistory h;
        const bool history = !commands.is_none();
        std::string path;
        if (history) {
          path = py::str(py::module_::import("os").attr("fspath")(commands));
          std::string text, why;
          if (!read_regular_file(path, std::size_t(1) << 28, text, why)) raise_input(path + ": " + why);
          h.default_speed = s.rotor_speed;
          h.azimuth0 = s.rotor_phase;
          h.moment_law = s;
          CommandsFileError err;
          if (!parse_commands(text, path, md.rotor.blades, h, err)) raise_input(err.what());
          if (!loads) h.moments.clear();
        }
        Batch b;
        b.shape = {py::ssize_t(history ? long(h.t.size()) : s.samples())};
        b.rows = b.shape[0];
        DynamicsArrays out(b, md);
        StateArrays state(b, md);
        Array t = b.zeros();
        long failed = -1;
        S st;
        {
          py::gil_scoped_release release;
          const auto sample = [&](const SampleResult<double>& r) {
            t.mutable_data()[r.index] = r.t;
            state.write(r.index, r.state, r.loads);
            out.write(r.index, r.dynamics);
            return true;
          };
          st = history ? run_commands(md, h, c, sample, &failed) : run_scenario(md, s, c, sample, &failed);
        }
        if (!st) {
          const double tf = history ? (failed >= 0 && failed < long(h.t.size()) ? h.t[std::size_t(failed)] : 0.0)
                                    : (failed >= 0 ? s.time(failed) : s.t_begin);
          const std::string when = "t = " + format_g(tf, 6) + " s: ";
          raise_error(st.error, (history ? path + " row " + std::to_string(failed + 1) + " " : std::string()) + when +
                                    describe(st, state_inputs(md)),
                      int(st.index), st.amount, failed, b.shape);
        }
        py::dict d = out.dict();
        d["t"] = t;
        state.into(d);
        d["pose"] = out.pose;
        d["theta_b"] = out.pitch;
        return d;
      },
      arg("scenario") = py::none(), arg("closure") = to_string(Closure::exact), py::kw_only(), arg("model") = py::none(),
      arg("commands") = py::none(), arg("loads") = true,
      "Inverse dynamics along a scenario (Scenario.paper() when None), the plate pose tracked\n"
      "from sample to sample (run_scenario). Returns the dict of inverse_dynamics over the N\n"
      "samples plus 't' (N,), the states 'phi', 'phi_dot', 'phi_ddot' (N, n) (the servos the\n"
      "scenario does not drive follow the plate), 'azimuth', 'azimuth_rate', 'azimuth_accel'\n"
      "(N,), 'moments' (N, n_b), and the shortcuts 'pose' (N, 3) and 'theta_b' (N, n_b).\n"
      "commands: the path of a command history (the CSV of `swash simulate --commands`,\n"
      "docs/cli.md) run instead of the scenario's servo motion, one sample per row; the\n"
      "scenario gives the rotor speed, phase and blade-moment law the file leaves out.\n"
      "loads=False: no blade moments (A_m = 0, moment columns ignored): inertia and gravity.");
}

}  // namespace

void bind_dynamics(py::module_& m) {
  py::tuple names(kPartCount);
  for (int p = 0; p < kPartCount; ++p) names[p] = to_string(Part(p));
  m.attr("PARTS") = names;

  def_inverse_dynamics(m);
  def_dependent_motion(m);
  bind_scenario(m);
  def_simulate(m);
}

}  // namespace swashplate::python
