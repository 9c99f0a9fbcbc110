// core/mixer.hpp in Python: a pitch command (three-point or first-harmonic)
// -> plate pose -> servo angles. Batched.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;

const std::vector<std::string> kCommand = {"collective", "az0", "az90"};
const std::vector<std::string> kHarmonic = {"collective", "lateral", "longitudinal"};

const char* const kCommandDoc =
    "Either three arrays collective, az0, az90 that broadcast, or the first argument alone: a\n"
    "number is a collective with zero cyclic (az0 = az90 = collective, a level plate, as\n"
    "`swash ik --collective` alone), an array (..., 3) one command (theta_0, theta_az0,\n"
    "theta_az90) per row; a (3,) array is one command, so a batch of collectives with zero\n"
    "cyclic is mix(c, c, c) (rad).";
const char* const kHarmonicDoc =
    "The first-harmonic command of flight controllers (docs/model.md eq. 4.6): blade 1's pitch over\n"
    "one revolution has mean `collective` and first harmonic s (lateral cos psi - longitudinal sin psi),\n"
    "psi blade 1's azimuth (counter-clockwise from the nose seen from above), s = +1 for a ccw rotor,\n"
    "-1 for a cw one (the file's rotation): lateral > 0 rolls right, longitudinal > 0 pitches nose up.\n"
    "Either three arrays that broadcast (a missing lateral or longitudinal is 0), or the first\n"
    "argument alone: a number is a collective with zero cyclic (as `swash ik --collective`\n"
    "alone), an array (..., 3) one command (collective, lateral, longitudinal) per row; a (3,)\n"
    "array is one command, so a batch of collectives with zero cyclic is\n"
    "mix_harmonic(c, lateral=0) (rad).";

template <class Command>
constexpr CommandKind kind_of() {
  return std::is_same_v<Command, HarmonicCommand<double>> ? CommandKind::harmonic : CommandKind::three_point;
}

// plate_pose / mix for one kind of command (PitchCommand or HarmonicCommand).
template <class Command>
py::object pose_of(const py::object& a, const py::object& b, const py::object& c, const std::string& closure,
                   const ModelLike& model, const std::string& errors, const std::vector<std::string>& inputs) {
  Call call(model, closure, errors);
  const Model<double>& md = call.model();
  const Closure cl = call.closure();
  const Batch bt = command_batch(a, b, c, inputs, kind_of<Command>());
  Array out = bt.zeros({3});
  call.rows(bt, inputs, [&](py::ssize_t k) {
    PlatePose<double> x;
    const std::array<double, 3> v = command_values(bt, k);
    const S s = plate_pose(md, Command{v[0], v[1], v[2]}, cl, x);
    if (s) put_pose(out.mutable_data() + 3 * k, x);
    return s;
  });
  return call.finish(out);
}

template <class Command>
py::object mix_of(const py::object& a, const py::object& b, const py::object& c, const std::string& closure,
                  const ModelLike& model, const std::string& errors, bool return_pose,
                  const std::vector<std::string>& inputs) {
  Call call(model, closure, errors);
  const Model<double>& md = call.model();
  const Closure cl = call.closure();
  const Batch bt = command_batch(a, b, c, inputs, kind_of<Command>());
  const int n = md.servo_count;
  Array out = bt.zeros({n}), poses = bt.zeros({3});
  call.rows(bt, inputs, [&](py::ssize_t k) {
    ServoAngles<double> phi;
    PlatePose<double> x;
    const std::array<double, 3> v = command_values(bt, k);
    const S s = mix(md, Command{v[0], v[1], v[2]}, cl, phi, &x);
    if (s) {
      put_n(out.mutable_data() + n * k, phi.phi, n);
      put_pose(poses.mutable_data() + 3 * k, x);
    }
    return s;
  });
  py::object result = out;
  if (return_pose) result = py::make_tuple(out, poses);
  return call.finish(result);
}

void def_plate_pose(py::module_& m) {
  using py::arg;
  m.def(
      "plate_pose",
      [](const ArrayLike& collective, const ArrayLikeOrNone& az0, const ArrayLikeOrNone& az90, const std::string& closure,
         const ModelLike& model, const std::string& errors) {
        return pose_of<PitchCommand<double>>(collective, az0, az90, closure, model, errors, kCommand);
      },
      arg("collective"), arg("az0") = py::none(), arg("az90") = py::none(), py::kw_only(),
      arg("closure") = to_string(Closure::exact), arg("model") = py::none(), arg("errors") = "raise",
      (std::string("The mixer's first half: three-point pitch command -> plate pose (..., 3). theta_0\n"
                   "fixes h (the pitch a level plate gives blade 1), theta_az0 and theta_az90 are blade 1's\n"
                   "pitch at rotor azimuth 0 and 90 deg. ") + kCommandDoc).c_str());
}

void def_mix(py::module_& m) {
  using py::arg;
  m.def(
      "mix",
      [](const ArrayLike& collective, const ArrayLikeOrNone& az0, const ArrayLikeOrNone& az90, const std::string& closure,
         const ModelLike& model, const std::string& errors, bool return_pose) {
        return mix_of<PitchCommand<double>>(collective, az0, az90, closure, model, errors, return_pose, kCommand);
      },
      arg("collective"), arg("az0") = py::none(), arg("az90") = py::none(), py::kw_only(),
      arg("closure") = to_string(Closure::exact), arg("model") = py::none(), arg("errors") = "raise", arg("return_pose") = false,
      (std::string("The servo mixer: three-point pitch command -> servo angles (..., n) (plate_pose, then\n"
                   "servo_angles); servo_travel_exceeded outside the travel. return_pose=True returns\n"
                   "(phi, pose). ") + kCommandDoc).c_str());
}

void def_plate_pose_harmonic(py::module_& m) {
  using py::arg;
  m.def(
      "plate_pose_harmonic",
      [](const ArrayLike& collective, const ArrayLikeOrNone& lateral, const ArrayLikeOrNone& longitudinal,
         const std::string& closure, const ModelLike& model, const std::string& errors) {
        return pose_of<HarmonicCommand<double>>(collective, lateral, longitudinal, closure, model, errors, kHarmonic);
      },
      arg("collective"), arg("lateral") = py::none(), arg("longitudinal") = py::none(), py::kw_only(),
      arg("closure") = to_string(Closure::exact), arg("model") = py::none(), arg("errors") = "raise",
      (std::string("First-harmonic command -> plate pose (..., 3), by Newton on the discrete Fourier\n"
                   "coefficients of blade 1's pitch. ") + kHarmonicDoc).c_str());
}

void def_mix_harmonic(py::module_& m) {
  using py::arg;
  m.def(
      "mix_harmonic",
      [](const ArrayLike& collective, const ArrayLikeOrNone& lateral, const ArrayLikeOrNone& longitudinal,
         const std::string& closure, const ModelLike& model, const std::string& errors, bool return_pose) {
        return mix_of<HarmonicCommand<double>>(collective, lateral, longitudinal, closure, model, errors, return_pose,
                                               kHarmonic);
      },
      arg("collective"), arg("lateral") = py::none(), arg("longitudinal") = py::none(), py::kw_only(),
      arg("closure") = to_string(Closure::exact), arg("model") = py::none(), arg("errors") = "raise", arg("return_pose") = false,
      (std::string("The servo mixer for a first-harmonic command: -> servo angles (..., n).\n"
                   "return_pose=True returns (phi, pose). ") + kHarmonicDoc).c_str());
}

}  // namespace

void expose_mixer(py::module_& m) {
  def_plate_pose(m);
  def_mix(m);
  def_plate_pose_harmonic(m);
  def_mix_harmonic(m);
}

}  // namespace swashplate::python
