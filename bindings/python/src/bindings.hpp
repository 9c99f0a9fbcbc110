// The parts of the _swashplate module, one source file each: expose_<header>.cpp
// binds core/<header>.hpp (pinocchio's expose-<algorithm>.cpp); the bind_*.cpp
// files still bind several headers each.
#pragma once

#include <pybind11/pybind11.h>

namespace swashplate::python {

void bind_params(pybind11::module_& m);               // Params, Model, errors
void expose_plate_kinematics(pybind11::module_& m);   // pose -> servo angles, Jacobian, bias, pose rates
void expose_direct_kinematics(pybind11::module_& m);  // servo angles -> pose, assembly modes, binding
void expose_rotor_kinematics(pybind11::module_& m);   // blade pitches, their Jacobian and bias
void expose_mixer(pybind11::module_& m);              // pitch command -> pose -> servo angles
void expose_linear_mixer(pybind11::module_& m);       // the design command
void expose_tilt(pybind11::module_& m);               // tilt angles, pose from tilts, slope
void bind_dynamics(pybind11::module_& m);    // inverse dynamics, Scenario, simulate
void bind_flight(pybind11::module_& m);      // limiter, linear law, pitch curve, workspace, sizing, comparison
void bind_points(pybind11::module_& m);      // the mechanism's points at a state (drawing, export)
void bind_tolerance(pybind11::module_& m);   // tolerances of a measured description, calibration from readings

}  // namespace swashplate::python
