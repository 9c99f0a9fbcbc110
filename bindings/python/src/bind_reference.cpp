// swashplate._reference: the Simbody reference model (include/swashplate/
// reference.hpp, target swashplate_reference), built only when that target
// exists. Python's `swashplate.reference` wraps it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>

#include "common.hpp"
#include "swashplate/reference/simbody_model.hpp"

namespace swashplate::python {
namespace {

namespace ref = swashplate::reference;

ref::Guess parse_guess(const std::string& g) {
  if (g == "previous") return ref::Guess::previous;
  if (g == "reference") return ref::Guess::reference;
  raise_input("guess must be 'previous' or 'reference', got '" + g + "'");
}

// The arrays of a batch of reference results.
struct Results {
  Array pose, x_dot, x_ddot, theta_b, theta_b_dot, theta_b_ddot, tau, tau_t, tau_hub, tau_ring;
  Array position_error, velocity_error, acceleration_error;

  explicit Results(const Batch& b)
      : pose(b.zeros({3})),
        x_dot(b.zeros({3})),
        x_ddot(b.zeros({3})),
        theta_b(b.zeros({2})),
        theta_b_dot(b.zeros({2})),
        theta_b_ddot(b.zeros({2})),
        tau(b.zeros({3})),
        tau_t(b.zeros()),
        tau_hub(b.zeros()),
        tau_ring(b.zeros()),
        position_error(b.zeros()),
        velocity_error(b.zeros()),
        acceleration_error(b.zeros()) {}

  void write(py::ssize_t k, const ref::Result& r) {
    auto put = [k](Array& a, std::initializer_list<double> v) {
      double* o = a.mutable_data() + k * py::ssize_t(v.size());
      for (double x : v) *o++ = x;
    };
    put(pose, {r.h, r.alpha, r.beta});
    put(x_dot, {r.x_dot[0], r.x_dot[1], r.x_dot[2]});
    put(x_ddot, {r.x_ddot[0], r.x_ddot[1], r.x_ddot[2]});
    put(theta_b, {r.theta_b1, r.theta_b2});
    put(theta_b_dot, {r.pitch_dot[0], r.pitch_dot[1]});
    put(theta_b_ddot, {r.pitch_ddot[0], r.pitch_ddot[1]});
    put(tau, {r.tau[0], r.tau[1], r.tau[2]});
    put(tau_t, {r.tau_t});
    put(tau_hub, {r.tau_hub});
    put(tau_ring, {r.tau_ring});
    put(position_error, {r.position_error});
    put(velocity_error, {r.velocity_error});
    put(acceleration_error, {r.acceleration_error});
  }

  py::dict dict() const {
    py::dict d;
    d["pose"] = pose;
    d["x_dot"] = x_dot;
    d["x_ddot"] = x_ddot;
    d["theta_b"] = theta_b;
    d["theta_b_dot"] = theta_b_dot;
    d["theta_b_ddot"] = theta_b_ddot;
    d["tau"] = tau;
    d["tau_t"] = scalar_or_array(tau_t);
    d["tau_hub"] = scalar_or_array(tau_hub);
    d["tau_ring"] = scalar_or_array(tau_ring);
    d["position_error"] = scalar_or_array(position_error);
    d["velocity_error"] = scalar_or_array(velocity_error);
    d["acceleration_error"] = scalar_or_array(acceleration_error);
    return d;
  }
};

}  // namespace
}  // namespace swashplate::python

PYBIND11_MODULE(_reference, m) {
  using namespace swashplate::python;
  using py::arg;
  m.doc() =
      "The independent Simbody model of the whole swashplate (MODEL.md bodies, joints and\n"
      "closures; none of the library's kinematics): a check of the kinematics and of\n"
      "inverse_dynamics, not a real-time component. Use it through swashplate.reference.";

  // Failures raise the KinematicsError class of _swashplate.
  import_errors();

  py::class_<ref::SimbodyMechanism>(m, "SimbodyMechanism",
                                    "The Simbody model of the mechanism built from Params (Table 1 when None).")
      .def(py::init([](const py::object& p) {
             const swashplate::Params params = p.is_none() ? swashplate::Params::table1() : p.cast<swashplate::Params>();
             if (!swashplate::validate(params).empty()) raise_invalid_params(params);  // as model= does
             return new ref::SimbodyMechanism(params);
           }),
           arg("params") = py::none())
      .def(
          "evaluate",
          [](ref::SimbodyMechanism& mech, const py::object& q, const py::object& qd, const py::object& qdd,
             const py::object& moments, const std::string& guess) {
            const ref::Guess first = parse_guess(guess);
            const Batch b = broadcast({{q, 4, "q"}, {qd, 4, "qd"}, {qdd, 4, "qdd"}, {moments, 2, "moments"}});
            // Non-finite input is bad input (InputError), as everywhere in the package.
            static const std::vector<std::string> names = {
                "q (phi_1)",   "q (phi_2)",   "q (phi_3)",   "q (theta_t)",   "qd (phi_1)",     "qd (phi_2)",
                "qd (phi_3)",  "qd (theta_t)", "qdd (phi_1)", "qdd (phi_2)",  "qdd (phi_3)",    "qdd (theta_t)",
                "moments (M_b1)", "moments (M_b2)"};
            for (py::ssize_t k = 0; k < b.rows; ++k) {
              int index = 0;
              for (std::size_t a = 0; a < 4; ++a)
                for (int i = 0; i < (a < 3 ? 4 : 2); ++i) {
                  ++index;
                  if (!std::isfinite(b.row(a, k)[i]))
                    raise_status(swashplate::Status<double>::fail(swashplate::Error::non_finite_input, index), names,
                                 b.shape.empty() ? -1 : k, b.shape);
                }
            }
            Results out(b);
            std::string error;
            py::ssize_t failed = -1;
            {
              py::gil_scoped_release release;
              for (py::ssize_t k = 0; k < b.rows; ++k) {
                ref::State s;
                for (int i = 0; i < 4; ++i) {
                  s.q[i] = b.row(0, k)[i];
                  s.qd[i] = b.row(1, k)[i];
                  s.qdd[i] = b.row(2, k)[i];
                }
                s.Mb1 = b.row(3, k)[0];
                s.Mb2 = b.row(3, k)[1];
                ref::Result r;
                if (!mech.evaluate(s, r, &error, k == 0 ? first : ref::Guess::previous)) {
                  failed = k;
                  break;
                }
                out.write(k, r);
              }
            }
            if (failed >= 0)
              raise_error(swashplate::Error::not_converged, "Simbody reference: " + error, 0, 0,
                          b.shape.empty() ? -1 : failed, b.shape);
            return out.dict();
          },
          arg("q"), arg("qd"), arg("qdd"), arg("moments") = py::make_tuple(0.0, 0.0), py::kw_only(),
          arg("guess") = "previous",
          "Assemble and solve states q, qd, qdd (..., 4) with blade moments (..., 2): a dict\n"
          "with pose, x_dot, x_ddot (..., 3), theta_b, theta_b_dot, theta_b_ddot (..., 2), tau\n"
          "(..., 3), tau_t = tau_hub + tau_ring and the closure errors. The rows are a time\n"
          "series (C order): row 0 starts from `guess` ('previous': the last assembled state;\n"
          "'reference': the reference configuration), every later row from the row before.\n"
          "A failure raises KinematicsError (code not_converged) with Simbody's reason.")
      .def("reset", &ref::SimbodyMechanism::reset,
           "Forget the stored state: the next 'previous' guess is the reference configuration.")
      .def(
          "body_coms",
          [](const ref::SimbodyMechanism& mech) {
            py::list out;
            for (const ref::BodyCom& c : mech.body_coms()) {
              py::array_t<double> p(3);
              for (int k = 0; k < 3; ++k) p.mutable_data()[k] = c.com[k];
              out.append(py::make_tuple(c.name, c.mass, p));
            }
            return out;
          },
          "(name, mass, centre of mass in {0}) of every body at the last evaluated state.")
      .def("potential_energy", &ref::SimbodyMechanism::potential_energy, "sum m g y_cm at the last state (J)")
      .def("kinetic_energy", &ref::SimbodyMechanism::kinetic_energy, "at the last state, from Simbody (J)")
      .def("set_assembly_accuracy", &ref::SimbodyMechanism::set_assembly_accuracy, arg("accuracy"),
           "Accuracy asked of the position projection (scaled constraint error).");
}
