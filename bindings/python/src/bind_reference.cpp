// swashplate._reference: the Simbody reference model (include/swashplate/
// reference.hpp, target swashplate_reference), built only when that target
// exists. Python's `swashplate.reference` wraps it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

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

// The arrays of a batch of reference results (n servos, nb blades).
struct Results {
  int n, nb;
  Array pose, x_dot, x_ddot, theta_b, theta_b_dot, theta_b_ddot, phi, tau, pose_force, tau_t, tau_hub, tau_ring;
  Array binding, position_error, velocity_error, acceleration_error;

  Results(const Batch& b, int servos, int blades)
      : n(servos),
        nb(blades),
        pose(b.zeros({3})),
        x_dot(b.zeros({3})),
        x_ddot(b.zeros({3})),
        theta_b(b.zeros({blades})),
        theta_b_dot(b.zeros({blades})),
        theta_b_ddot(b.zeros({blades})),
        phi(b.zeros({servos})),
        tau(b.zeros({servos})),
        pose_force(b.zeros({3})),
        tau_t(b.zeros()),
        tau_hub(b.zeros()),
        tau_ring(b.zeros()),
        binding(b.zeros()),
        position_error(b.zeros()),
        velocity_error(b.zeros()),
        acceleration_error(b.zeros()) {}

  void write(py::ssize_t k, const ref::Result& r) {
    auto put = [k](Array& a, const double* v, int count) {
      double* o = a.mutable_data() + k * py::ssize_t(count);
      for (int i = 0; i < count; ++i) o[i] = v[i];
    };
    const double x[3] = {r.h, r.alpha, r.beta};
    put(pose, x, 3);
    put(x_dot, r.x_dot, 3);
    put(x_ddot, r.x_ddot, 3);
    put(theta_b, r.pitch, nb);
    put(theta_b_dot, r.pitch_dot, nb);
    put(theta_b_ddot, r.pitch_ddot, nb);
    put(phi, r.phi, n);
    put(tau, r.tau, n);
    put(pose_force, r.pose_force, 3);
    put(tau_t, &r.tau_t, 1);
    put(tau_hub, &r.tau_hub, 1);
    put(tau_ring, &r.tau_ring, 1);
    put(binding, &r.binding, 1);
    put(position_error, &r.position_error, 1);
    put(velocity_error, &r.velocity_error, 1);
    put(acceleration_error, &r.acceleration_error, 1);
  }

  py::dict dict() const {
    py::dict d;
    d["pose"] = pose;
    d["x_dot"] = x_dot;
    d["x_ddot"] = x_ddot;
    d["theta_b"] = theta_b;
    d["theta_b_dot"] = theta_b_dot;
    d["theta_b_ddot"] = theta_b_ddot;
    d["phi"] = phi;
    d["tau"] = tau;
    d["pose_force"] = pose_force;
    d["tau_t"] = scalar_or_array(tau_t);
    d["tau_hub"] = scalar_or_array(tau_hub);
    d["tau_ring"] = scalar_or_array(tau_ring);
    d["binding"] = scalar_or_array(binding);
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
      "The independent Simbody model of the whole swashplate (any mechanism Params describes:\n"
      "bodies, joints and closures; none of the library's kinematics): a check of the kinematics and of\n"
      "inverse_dynamics, not a real-time component. Use it through swashplate.reference.";

  // Failures raise the KinematicsError class of _swashplate.
  import_errors();

  py::class_<ref::SimbodyMechanism>(m, "SimbodyMechanism",
                                    "The Simbody model of the mechanism built from Params (Table 1 when None) or\n"
                                    "from the parameter file at a path (read as Params.from_file reads it).")
      .def(py::init([](const ParamsLike& p) {
             const swashplate::Params params = p.is_none()   ? swashplate::Params::table1()
                                               : is_path(p) ? params_from_file(p, false)
                                                            : p.cast<swashplate::Params>();
             // Parameters that describe no mechanism are a ParamsError, as everywhere in the package.
             if (!swashplate::Model<double>(params).valid) raise_invalid_params(params);
             return new ref::SimbodyMechanism(params);
           }),
           arg("params") = py::none())
      .def(
          "evaluate",
          [](ref::SimbodyMechanism& mech, const ArrayLike& q, const ArrayLike& qd, const ArrayLike& qdd,
             const ArrayLikeOrNone& moments, const std::string& guess) {
            const ref::Guess first = parse_guess(guess);
            const int n = mech.servo_count(), nb = mech.blades();
            py::object M = moments;
            if (M.is_none()) M = py::array_t<double>(std::vector<py::ssize_t>{nb}, std::vector<double>(nb, 0.0).data());
            const Batch b = broadcast({{q, n + 1, "q"}, {qd, n + 1, "qd"}, {qdd, n + 1, "qdd"}, {M, nb, "moments"}});
            // Non-finite input is the caller's mistake (InputError), named as the core names it.
            const std::vector<std::string> inputs =
                join({per_servo("q", n), {"q (theta_t)"}, per_servo("qd", n), {"qd (theta_t)"}, per_servo("qdd", n),
                      {"qdd (theta_t)"}, per_blade("moments", nb)});
            for (py::ssize_t k = 0; k < b.rows; ++k)
              for (std::size_t i = 0, index = 1; i < 4; ++i)
                for (int j = 0; j < b.width[i]; ++j, ++index)
                  if (!std::isfinite(b.row(i, k)[j]))
                    raise_status(swashplate::Status<double>::fail(swashplate::Error::non_finite_input, int(index)), inputs,
                                 b.shape.empty() ? -1 : k, b.shape);
            Results out(b, n, nb);
            std::string error;
            py::ssize_t failed = -1;
            {
              py::gil_scoped_release release;
              for (py::ssize_t k = 0; k < b.rows; ++k) {
                ref::State s;
                for (int i = 0; i < n; ++i) {
                  s.phi[i] = b.row(0, k)[i];
                  s.phi_dot[i] = b.row(1, k)[i];
                  s.phi_ddot[i] = b.row(2, k)[i];
                }
                s.azimuth = b.row(0, k)[n];
                s.azimuth_rate = b.row(1, k)[n];
                s.azimuth_accel = b.row(2, k)[n];
                for (int j = 0; j < nb; ++j) s.blade_moment[j] = b.row(3, k)[j];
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
          arg("q"), arg("qd"), arg("qdd"), arg("moments") = py::none(), py::kw_only(), arg("guess") = "previous",
          "Assemble and solve states q = (phi_1..phi_n, theta_t), qd, qdd (..., n + 1) with blade\n"
          "moments (..., n_b) about +u_k (None: zero): a dict with pose, x_dot, x_ddot (..., 3),\n"
          "theta_b, theta_b_dot, theta_b_ddot (..., n_b), phi (..., n: the arms as assembled; with 4\n"
          "servos servo 4 follows its rod), tau (..., n; with 4 servos servos 1-3 carry the load and\n"
          "tau[..., 3] = 0), pose_force (..., 3: J^T tau, independent of the distribution), tau_t =\n"
          "tau_hub + tau_ring, binding (4 servos: servo 4's rod mismatch at the requested angle, m) and\n"
          "the closure errors. The rows are a time series (C order): row 0 starts from `guess`\n"
          "('previous': the last assembled state; 'reference': the design pose), every later row from\n"
          "the row before. A failure raises KinematicsError (code not_converged) with Simbody's reason.")
      .def_property_readonly("servo_count", &ref::SimbodyMechanism::servo_count)
      .def_property_readonly("blades", &ref::SimbodyMechanism::blades)
      .def("reference_servo_angles", &ref::SimbodyMechanism::reference_servo_angles,
           "The servo angles at the design pose (h = alpha = beta = 0), as Simbody assembles it.")
      .def("set_pose_force", &ref::SimbodyMechanism::set_pose_force, arg("on"),
           "Whether evaluate also finds pose_force = J^T tau (a second assembly; default on).")
      .def("reset", &ref::SimbodyMechanism::reset,
           "Forget the stored state: the next 'previous' guess is the design pose.")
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
