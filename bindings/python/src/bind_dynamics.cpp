// Inverse dynamics (with the per-body split), the dependent motion, the
// paper's scenario and run_scenario as `simulate`.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/dynamics.hpp"
#include "swashplate/analysis/scenario.hpp"
#include "swashplate/analysis/simulation.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

const std::vector<std::string> kStateInputs = {
    "q (phi_1)",     "q (phi_2)",     "q (phi_3)",      "q (theta_t)",    "qd (phi_1)",
    "qd (phi_2)",    "qd (phi_3)",    "qd (theta_t)",   "qdd (phi_1)",    "qdd (phi_2)",
    "qdd (phi_3)",   "qdd (theta_t)", "seed",           "moments (M_b1)", "moments (M_b2)"};

// Arrays of a batch of inverse dynamics results, filled row by row.
struct DynamicsArrays {
  Array total, without, inertia, gravity, parts;  // (..., 4) and (..., 4 * kPartCount)
  Array pose, x_dot, x_ddot, pitch, pitch_dot, pitch_ddot;

  explicit DynamicsArrays(const Batch& b, bool torques = true) {
    const py::ssize_t np = torques ? 4 * kPartCount : 0;
    total = b.zeros({torques ? 4 : 0});
    without = b.zeros({torques ? 4 : 0});
    inertia = b.zeros({np});
    gravity = b.zeros({np});
    parts = b.zeros({np});
    pose = b.zeros({3});
    x_dot = b.zeros({3});
    x_ddot = b.zeros({3});
    pitch = b.zeros({2});
    pitch_dot = b.zeros({2});
    pitch_ddot = b.zeros({2});
  }

  static void put4(double* o, const Torques<double>& t) { o[0] = t.tau[0], o[1] = t.tau[1], o[2] = t.tau[2], o[3] = t.tau_t; }
  static void put3(double* o, const Vec3<double>& v) { o[0] = v[0], o[1] = v[1], o[2] = v[2]; }
  static void put2(double* o, double a, double b) { o[0] = a, o[1] = b; }

  void write_motion(py::ssize_t k, const DependentMotion<double>& m) {
    put3(pose.mutable_data() + 3 * k, m.pose.vec());
    put3(x_dot.mutable_data() + 3 * k, m.x_dot);
    put3(x_ddot.mutable_data() + 3 * k, m.x_ddot);
    put2(pitch.mutable_data() + 2 * k, m.pitch.b1, m.pitch.b2);
    put2(pitch_dot.mutable_data() + 2 * k, m.pitch_dot[0], m.pitch_dot[1]);
    put2(pitch_ddot.mutable_data() + 2 * k, m.pitch_ddot[0], m.pitch_ddot[1]);
  }

  void write(py::ssize_t k, const InverseDynamics<double>& r) {
    put4(total.mutable_data() + 4 * k, r.total);
    put4(without.mutable_data() + 4 * k, r.without_loads());
    for (int p = 0; p < kPartCount; ++p) {
      const py::ssize_t o = 4 * kPartCount * k + 4 * p;
      put4(inertia.mutable_data() + o, r.inertia[p]);
      put4(gravity.mutable_data() + o, r.gravity[p]);
      put4(parts.mutable_data() + o, r.part(Part(p)));
    }
    write_motion(k, r.motion);
  }

  // {"tau": (..., 3), "tau_t": (...)} viewing 4 numbers at `offset` of `base`.
  static py::dict torques(const Array& base, py::ssize_t offset) {
    py::dict d;
    d["tau"] = view_last(base, offset, 3);
    d["tau_t"] = view_last(base, offset + 3, 0);
    return d;
  }
  static py::dict by_part(const Array& base) {
    py::dict d;
    for (int p = 0; p < kPartCount; ++p) d[to_string(Part(p))] = torques(base, 4 * p);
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
    return d;
  }

  py::dict dict() const {
    py::dict d;
    d["tau"] = view_last(total, 0, 3);
    d["tau_t"] = view_last(total, 3, 0);
    d["simplified"] = torques(parts, 4 * int(Part::loads));
    d["without_loads"] = torques(without, 0);
    d["parts"] = by_part(parts);
    d["inertia"] = by_part(inertia);
    d["gravity"] = by_part(gravity);
    d["motion"] = motion();
    return d;
  }
};

MechanismState<double> state_at(const Batch& b, py::ssize_t k) {
  MechanismState<double> s;
  for (int i = 0; i < 4; ++i) {
    s.q[i] = b.row(0, k)[i];
    s.qd[i] = b.row(1, k)[i];
    s.qdd[i] = b.row(2, k)[i];
  }
  return s;
}

// Where each row's plate pose is tracked from: continuation from the
// reference (direct_kinematics, as batch_inverse_dynamics does: the rows are
// independent; the default), the row's `seed`, or the previous row's pose
// (series=True: a time series in C order, the first row from the reference).
enum class Seeding { independent, given, series };

Seeding seeding(const py::object& seed, bool series) {
  if (!seed.is_none() && series) raise_input("give either seed or series=True, not both");
  return !seed.is_none() ? Seeding::given : series ? Seeding::series : Seeding::independent;
}

// The pose row k starts from (`seed`: row k of the seed argument, or null).
S start_pose(const Model<double>& m, Seeding how, const double* q, const double* seed, const PlatePose<double>& last,
             PlatePose<double>& start) {
  switch (how) {
    case Seeding::given: start = PlatePose<double>{seed[0], seed[1], seed[2]}; return S::success();
    case Seeding::series: start = last; return S::success();
    case Seeding::independent: break;
  }
  ServoAngles<double> phi;
  phi.phi = Vec3<double>(q[0], q[1], q[2]);
  return direct_kinematics(m, phi, start);
}

const char* const kSeedDoc =
    "The plate pose of each row is tracked by Newton from a start: by default the rows are\n"
    "independent, each started by continuation from the reference configuration\n"
    "(direct_kinematics, the working assembly mode); `seed` (..., 3) starts each row from\n"
    "the given pose; series=True treats the rows as a time series (C order), each\n"
    "started from the previous row's pose, the first from the reference pose (as\n"
    "simulate does; faster, but only for rows that follow each other closely).";

std::string wave_repr(const WaveTerm& w) {
  return "WaveTerm(amplitude=" + num(w.amplitude) + ", w1=" + num(w.w1) + ", p1=" + num(w.p1) + ", w2=" + num(w.w2) +
         ", p2=" + num(w.p2) + ")";
}

}  // namespace

void bind_dynamics(py::module_& m) {
  using py::arg;

  py::tuple names(kPartCount);
  for (int p = 0; p < kPartCount; ++p) names[p] = to_string(Part(p));
  m.attr("PARTS") = names;

  m.def(
      "inverse_dynamics",
      [](const py::object& q, const py::object& qd, const py::object& qdd, const py::object& moments,
         const std::string& variant, const py::object& model, const py::object& seed, bool series,
         const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Variant v = parse_variant(variant);
        const ErrorMode mode = parse_errors(errors);
        const Seeding how = seeding(seed, series);
        const Batch b = how != Seeding::given ? broadcast({{q, 4, "q"}, {qd, 4, "qd"}, {qdd, 4, "qdd"}, {moments, 2, "moments"}})
                              : broadcast({{q, 4, "q"},
                                           {qd, 4, "qd"},
                                           {qdd, 4, "qdd"},
                                           {moments, 2, "moments"},
                                           {seed, 3, "seed"}});
        DynamicsArrays out(b);
        PlatePose<double> last{};
        Mask ok;
        run_rows(b, mode, kStateInputs, [&](py::ssize_t k) {
          const double* mb = b.row(3, k);
          PlatePose<double> start;
          S s = start_pose(md, how, b.row(0, k), how == Seeding::given ? b.row(4, k) : nullptr, last, start);
          InverseDynamics<double> r;
          if (s) s = inverse_dynamics(md, state_at(b, k), BladeMoments<double>{mb[0], mb[1]}, v, r, start);
          if (s) {
            out.write(k, r);
            last = r.motion.pose;
          }
          return s;
        }, &ok);
        return finish(out.dict(), mode, ok);
      },
      arg("q"), arg("qd"), arg("qdd"), arg("moments") = py::make_tuple(0.0, 0.0), py::kw_only(),
      arg("variant") = "exact", arg("model") = py::none(), arg("seed") = py::none(), arg("series") = false,
      arg("errors") = "raise",
      (std::string("Inverse dynamics by virtual work (MODEL.md): q, qd, qdd (..., 4) = (phi_1..3, theta_t)\n"
      "and their rates, blade moments (..., 2) = (M_b1, M_b2) in N m about +u_i. Returns a\n"
      "dict: 'tau' (..., 3) actuator torques (N m, + toward increasing phi_i), 'tau_t' (...)\n"
      "shaft torque, 'simplified' and 'without_loads' ({'tau', 'tau_t'}: loads only; inertia\n"
      "and gravity only), 'parts', 'inertia', 'gravity' (per body of PARTS: {'tau', 'tau_t'})\n"
      "and 'motion' (pose, x_dot, x_ddot, theta_b, theta_b_dot, theta_b_ddot).\n") + kSeedDoc).c_str());

  m.def(
      "dependent_motion",
      [](const py::object& q, const py::object& qd, const py::object& qdd, const std::string& variant,
         const py::object& model, const py::object& seed, bool series, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Variant v = parse_variant(variant);
        const ErrorMode mode = parse_errors(errors);
        const Seeding how = seeding(seed, series);
        const Batch b = how != Seeding::given ? broadcast({{q, 4, "q"}, {qd, 4, "qd"}, {qdd, 4, "qdd"}})
                              : broadcast({{q, 4, "q"}, {qd, 4, "qd"}, {qdd, 4, "qdd"}, {seed, 3, "seed"}});
        DynamicsArrays out(b, false);
        PlatePose<double> last{};
        Mask ok;
        run_rows(b, mode, kStateInputs, [&](py::ssize_t k) {
          PlatePose<double> start;
          S s = start_pose(md, how, b.row(0, k), how == Seeding::given ? b.row(3, k) : nullptr, last, start);
          DependentMotion<double> dm;
          if (s) s = dependent_motion(md, state_at(b, k), v, dm, start);
          if (s) {
            out.write_motion(k, dm);
            last = dm.pose;
          }
          return s;
        }, &ok);
        return finish(out.motion(), mode, ok);
      },
      arg("q"), arg("qd"), arg("qdd"), py::kw_only(), arg("variant") = "exact", arg("model") = py::none(),
      arg("seed") = py::none(), arg("series") = false, arg("errors") = "raise",
      "The dependent motion alone at states q, qd, qdd (..., 4): a dict with pose, x_dot,\n"
      "x_ddot (..., 3) and theta_b, theta_b_dot, theta_b_ddot (..., 2). seed and series as\n"
      "for inverse_dynamics.");

  // ------------------------------------------------------------ scenario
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

  py::class_<ServoTrajectory> traj(m, "ServoTrajectory",
                                   "phi_i(t) = offset + sum of at most 4 WaveTerm terms.");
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
                          "A prescribed motion of the servos and the rotor with the blade-moment law\n"
                          "M_b1 = A_m sin(nu t) cos(nu t), M_b2 = A_m sin(nu t - pi) cos(nu t), sampled\n"
                          "at t_begin, t_begin + dt, ..., t_end. Scenario() has no servo motion;\n"
                          "Scenario.paper() is the paper's example.");
  sc.def(py::init<>()).def_static("paper", &Scenario::paper, "The paper's example (MODEL.md, last section).");
  def_array(sc, "servo", &Scenario::servo, "the three servo trajectories (a list of live references)");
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
          [](const Scenario& s, const py::object& t) {
            const Batch b = broadcast({{t, 0, "t"}});
            Array q = b.zeros({4}), qd = b.zeros({4}), qdd = b.zeros({4}), mb = b.zeros({2});
            run_rows(b, ErrorMode::raise, {"t"}, [&](py::ssize_t k) {
              const double tk = *b.row(0, k);
              if (!std::isfinite(tk)) return S::fail(Error::non_finite_input, 1);
              MechanismState<double> st;
              BladeMoments<double> L;
              sample(s, tk, st, L);
              for (int i = 0; i < 4; ++i) {
                q.mutable_data()[4 * k + i] = st.q[i];
                qd.mutable_data()[4 * k + i] = st.qd[i];
                qdd.mutable_data()[4 * k + i] = st.qdd[i];
              }
              mb.mutable_data()[2 * k] = L.b1;
              mb.mutable_data()[2 * k + 1] = L.b2;
              return S::success();
            });
            py::dict d;
            d["q"] = q;
            d["qd"] = qd;
            d["qdd"] = qdd;
            d["moments"] = mb;
            return d;
          },
          arg("t"),
          "The state and loads at times t (...): a dict with q, qd, qdd (..., 4) and moments (..., 2).")
      .def("__repr__", [](const Scenario& s) {
        return "<swashplate.Scenario t=[" + num(s.t_begin) + ", " + num(s.t_end) + "] s by " + num(s.dt) +
               " s, rotor " + num(s.rotor_speed) + " rad/s, A_m " + num(s.moment_amplitude) + " N m>";
      });
  def_copy(sc);

  m.def(
      "simulate",
      [](const py::object& scenario, const std::string& variant, const py::object& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Variant v = parse_variant(variant);
        const Scenario s = scenario.is_none() ? Scenario::paper() : scenario.cast<Scenario>();
        if (s.check()[0] != '\0')
          raise_error(Error::invalid_argument, std::string("invalid scenario: ") + s.check());
        Batch b;
        b.shape = {py::ssize_t(s.samples())};
        b.rows = b.shape[0];
        DynamicsArrays out(b);
        Array t = b.zeros(), q = b.zeros({4}), qd = b.zeros({4}), qdd = b.zeros({4}), mb = b.zeros({2});
        long failed = -1;
        S st;
        {
          py::gil_scoped_release release;
          double* pt = t.mutable_data();
          double* pq = q.mutable_data();
          double* pqd = qd.mutable_data();
          double* pqdd = qdd.mutable_data();
          double* pm = mb.mutable_data();
          st = run_scenario(
              md, s, v,
              [&](const SampleResult<double>& r) {
                const long k = r.index;
                pt[k] = r.t;
                for (int i = 0; i < 4; ++i) {
                  pq[4 * k + i] = r.state.q[i];
                  pqd[4 * k + i] = r.state.qd[i];
                  pqdd[4 * k + i] = r.state.qdd[i];
                }
                pm[2 * k] = r.loads.b1;
                pm[2 * k + 1] = r.loads.b2;
                out.write(k, r.dynamics);
                return true;
              },
              &failed);
        }
        if (!st) {
          char when[64];
          std::snprintf(when, sizeof when, "t = %.6g s: ", failed >= 0 ? s.time(failed) : s.t_begin);
          raise_error(st.error, when + describe(st, kStateInputs), int(st.index), st.amount, failed, b.shape);
        }
        py::dict d = out.dict();
        d["t"] = t;
        d["q"] = q;
        d["qd"] = qd;
        d["qdd"] = qdd;
        d["moments"] = mb;
        d["phi"] = view_last(q, 0, 3);
        d["pose"] = out.pose;
        d["theta_b"] = out.pitch;
        return d;
      },
      arg("scenario") = py::none(), arg("variant") = "exact", py::kw_only(), arg("model") = py::none(),
      "Inverse dynamics along a scenario (Scenario.paper() when None), the plate pose tracked\n"
      "from sample to sample (run_scenario). Returns the dict of inverse_dynamics over the N\n"
      "samples plus 't' (N,), 'q', 'qd', 'qdd' (N, 4), 'moments' (N, 2) and the shortcuts\n"
      "'phi' (N, 3), 'pose' (N, 3), 'theta_b' (N, 2).");
}

}  // namespace swashplate::python
