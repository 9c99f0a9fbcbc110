// The parts of the _swashplate module, one source file each.
#pragma once

#include <pybind11/pybind11.h>

namespace swashplate::python {

void bind_params(pybind11::module_& m);      // Params, Model, errors
void bind_kinematics(pybind11::module_& m);  // NR-SM, R-SM, mixer, tilt
void bind_dynamics(pybind11::module_& m);    // inverse dynamics, Scenario, simulate
void bind_flight(pybind11::module_& m);      // limiter, linear law, pitch curve, workspace, sizing, comparison
void bind_points(pybind11::module_& m);      // the mechanism's points at a state (drawing, export)
void bind_tolerance(pybind11::module_& m);   // tolerances of a measured description, calibration from readings

}  // namespace swashplate::python
