// The compiled core of the `swashplate` Python package (docs/python.md).
#include "bindings.hpp"
#include "common.hpp"

PYBIND11_MODULE(_swashplate, m) {
  namespace py = pybind11;
  using swashplate::Error;
  m.doc() =
      "Exact kinematics and inverse dynamics of the flybar-less swashplate (Liu et al.,\n"
      "Symmetry 2020, 12, 1849), compiled core. SI units and radians throughout; batched\n"
      "inputs broadcast over their leading dimensions and loop in C++.";
  m.attr("__version__") = SWASHPLATE_VERSION_STRING;

  py::enum_<Error>(m, "Error", "Failure codes of the core (swashplate::Error).")
      .value("none", Error::none)
      .value("non_finite_input", Error::non_finite_input)
      .value("invalid_model", Error::invalid_model)
      .value("lower_rod_unreachable", Error::lower_rod_unreachable)
      .value("upper_rod_unreachable", Error::upper_rod_unreachable)
      .value("command_unreachable", Error::command_unreachable)
      .value("rocker_singular", Error::rocker_singular)
      .value("plate_singular", Error::plate_singular)
      .value("blade_singular", Error::blade_singular)
      .value("not_converged", Error::not_converged)
      .value("invalid_argument", Error::invalid_argument)
      .value("degenerate", Error::degenerate)
      .value("servo_travel_exceeded", Error::servo_travel_exceeded)
      .value("non_finite_result", Error::non_finite_result);

  swashplate::python::bind_params(m);
  swashplate::python::bind_kinematics(m);
  swashplate::python::bind_dynamics(m);
}
