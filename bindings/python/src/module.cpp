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

  // One value per entry of the core's table (core/errors.def), with its meaning.
  py::enum_<Error> error(m, "Error", "Failure codes of the core (swashplate::Error, core/errors.def).");
  for (int k = 0; k < swashplate::kErrorCount; ++k) {
    const Error e = Error(k);
    error.value(swashplate::error_id(e), e, swashplate::error_meaning(e));
  }

  // For the tests of the error table (tests/python/test_error_table.py): the
  // exception a failed Status of `code` becomes (InputError or KinematicsError
  // by its exit class), with the library's describe() as its message.
  m.def(
      "_status_exception",
      [](Error code, int index, double amount) {
        const swashplate::Status<double> s = swashplate::Status<double>::fail(code, index, amount);
        return swashplate::python::status_exception(code, swashplate::python::describe(s, {}), index, amount);
      },
      py::arg("code"), py::arg("index") = 0, py::arg("amount") = 0.0);

  swashplate::python::bind_params(m);
  swashplate::python::expose_plate_kinematics(m);
  swashplate::python::expose_direct_kinematics(m);
  swashplate::python::expose_rotor_kinematics(m);
  swashplate::python::expose_mixer(m);
  swashplate::python::expose_linear_mixer(m);
  swashplate::python::expose_tilt(m);
  swashplate::python::bind_dynamics(m);
  swashplate::python::bind_flight(m);
  swashplate::python::bind_points(m);
  swashplate::python::bind_tolerance(m);
}
