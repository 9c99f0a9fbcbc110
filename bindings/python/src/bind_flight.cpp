// The flight-controller API (docs/flight.md): the limiter (core/limiter.hpp),
// the linearisation and linear law (core/linear_mixer.hpp), the blade pitch
// over a revolution (core/pitch_curve.hpp), the cyclic workspace
// (analysis/cyclic_workspace.hpp), servo sizing (analysis/servo_sizing.hpp)
// and the comparison of the mixers (analysis/mixer_comparison.hpp).
//
// Results are dicts of numpy arrays in SI units and radians; the option
// structs are bound as classes whose defaults are those of the
// default-constructed C++ structs. Array lengths (servos, harmonics, rows)
// are taken from the results, not assumed.
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/analysis/cyclic_workspace.hpp"
#include "swashplate/analysis/mixer_comparison.hpp"
#include "swashplate/analysis/servo_sizing.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/linear_mixer.hpp"
#include "swashplate/core/pitch_curve.hpp"

namespace swashplate::python {

namespace {

using S = Status<double>;
using namespace py::literals;

const std::vector<std::string> kCommandInputs = {"collective", "az0", "az90"};

// ------------------------------------------------------------ small converters

// The first n entries of a vector, the first `rows` rows of a matrix.
template <class V>
Array vector_array(const V& v, py::ssize_t n) {
  Array a(n);
  put_n(a.mutable_data(), v, int(n));
  return a;
}

template <class M>
Array matrix(const M& k, py::ssize_t rows) {
  Array a({rows, py::ssize_t(k.cols())});
  for (py::ssize_t i = 0; i < rows; ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j) a.mutable_data()[i * a.shape(1) + j] = k(i, j);
  return a;
}

void put_command(double* o, const PitchCommand<double>& c) { o[0] = c.collective, o[1] = c.az0, o[2] = c.az90; }

Array command_array(const PitchCommand<double>& c) {
  Array a(3);
  put_command(a.mutable_data(), c);
  return a;
}

// non_finite_input (index: 1 collective, 2 az0, 3 az90) for the functions
// whose core counterpart does not report it.
S check_finite(const PitchCommand<double>& c) {
  const double in[3] = {c.collective, c.az0, c.az90};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(in[i])) return S::fail(Error::non_finite_input, i + 1);
  return S::success();
}

PitchCommand<double> command_of(const py::object& c, const char* what) {
  const Batch b = broadcast({{c, 3, what}});
  if (!b.shape.empty()) raise_input(std::string(what) + " must be one command (3,), not a batch");
  const double* p = b.row(0, 0);
  const PitchCommand<double> cmd{p[0], p[1], p[2]};
  const S s = check_finite(cmd);
  if (!s) raise_status(s, kCommandInputs);
  return cmd;
}

py::dict constraint_dict(const ActiveConstraint& a) {
  py::dict d;
  d["constraint"] = to_string(a.kind);
  d["index"] = int(a.index);
  return d;
}

// The model's servo travel, (n, 2) = [min, max] per servo (rad).
Array travel(const Model<double>& m) {
  const py::ssize_t n = m.servo_count;
  Array a({n, py::ssize_t(2)});
  for (py::ssize_t i = 0; i < n; ++i)
    a.mutable_data()[2 * i] = m.servo[i].travel_min, a.mutable_data()[2 * i + 1] = m.servo[i].travel_max;
  return a;
}

// Arrays of strings (constraint kinds) and small integers, of a given shape.
py::object string_array(const std::vector<const char*>& items, const Shape& shape) {
  py::list l;
  for (const char* s : items) l.append(s);
  py::module_ np = py::module_::import("numpy");
  py::tuple t(shape.size());
  for (std::size_t d = 0; d < shape.size(); ++d) t[d] = shape[d];
  return np.attr("array")(l, "dtype"_a = "U").attr("reshape")(t);
}

template <class Int = int>
py::array_t<Int> int_array(const Shape& shape) {
  py::array_t<Int> a(shape);
  std::fill(a.mutable_data(), a.mutable_data() + a.size(), Int(0));
  return a;
}

py::array_t<bool> bool_array(const Shape& shape) { return int_array<bool>(shape); }

// Raise the status unless it succeeded (a single evaluation).
void check(const S& s, const std::vector<std::string>& inputs = {}) {
  if (!s) raise_status(s, inputs);
}

// ------------------------------------------------------------ option classes

// closure as 'exact' / 'paper', as every closure= argument.
template <class T>
void def_closure(py::class_<T>& cls, const char* doc) {
  cls.def_property(
      "closure", [](const T& t) { return std::string(to_string(t.closure)); },
      [](T& t, const std::string& v) { t.closure = parse_closure(v); }, doc);
}

using Distribution = SizingGrid::Distribution;
Distribution parse_distribution(const std::string& d) {
  Distribution out = Distribution::minimum_norm;
  if (!from_string(d, out))
    raise_input(std::string("distribution must be '") + kDistributionNames[0] + "' or '" + kDistributionNames[1] +
                "', got '" + d + "'");
  return out;
}

// repr listing the fields, as the constructor takes them.
template <class T>
void def_fields_repr(py::class_<T>& cls, std::vector<std::string> fields) {
  cls.def("__repr__", [fields](py::object self) {
    std::string s = std::string(py::str(py::type::handle_of(self).attr("__name__"))) + "(";
    for (std::size_t i = 0; i < fields.size(); ++i)
      s += (i ? ", " : "") + fields[i] + "=" + std::string(py::repr(self.attr(fields[i].c_str())));
    return s + ")";
  });
  def_copy(cls);
}

// Counts and steps must be whole and >= 1 where the C++ struct says so; the
// library checks that (invalid_argument, an InputError).

// The Python class of WorkspaceOptions.
void bind_workspace_options(py::module_& m) {
  using py::arg;
  const WorkspaceOptions d{};
  py::class_<WorkspaceOptions> c(m, "WorkspaceOptions",
                                 "Grid and search of cyclic_workspace / cyclic_limit / collective_range\n"
                                 "(analysis/cyclic_workspace.hpp). Angles in rad; the defaults are the library's.");
  c.def(py::init([](double collective_max, int collective_steps, int directions, double search_max,
                    double scan_step, double tolerance, const std::string& closure) {
          WorkspaceOptions o;
          o.collective_max = collective_max, o.collective_steps = collective_steps, o.directions = directions;
          o.search_max = search_max, o.scan_step = scan_step, o.tolerance = tolerance;
          o.closure = parse_closure(closure);
          return o;
        }),
        py::kw_only(), arg("collective_max") = d.collective_max, arg("collective_steps") = d.collective_steps,
        arg("directions") = d.directions, arg("search_max") = d.search_max, arg("scan_step") = d.scan_step,
        arg("tolerance") = d.tolerance, arg("closure") = std::string(to_string(d.closure)))
      .def_readwrite("collective_max", &WorkspaceOptions::collective_max, "grid theta_0 in [-max, max] (rad)")
      .def_readwrite("collective_steps", &WorkspaceOptions::collective_steps, "collective values, both ends")
      .def_readwrite("directions", &WorkspaceOptions::directions, "cyclic directions psi = 2 pi k / directions")
      .def_readwrite("search_max", &WorkspaceOptions::search_max, "largest cyclic magnitude tried (rad)")
      .def_readwrite("scan_step", &WorkspaceOptions::scan_step, "coarse scan step before the bisection (rad)")
      .def_readwrite("tolerance", &WorkspaceOptions::tolerance, "bisection width (rad of cyclic magnitude)");
  def_closure(c, "closure of the exact mixer: 'exact' or 'paper'");
  def_fields_repr(c, {"collective_max", "collective_steps", "directions", "search_max", "scan_step", "tolerance",
                      "closure"});
}

// The Python class of CompareOptions.
void bind_compare_options(py::module_& m) {
  using py::arg;
  const CompareOptions d{};
  py::class_<CompareOptions> c(m, "CompareOptions",
                               "Command grid of compare_mixers (analysis/mixer_comparison.hpp): collective in\n"
                               "[-collective_max, collective_max], cyclic magnitude in [0, cyclic_max] (both ends),\n"
                               "directions 2 pi k / directions. Angles in rad; the defaults are the library's.");
  c.def(py::init([](double collective_max, int collective_steps, double cyclic_max, int cyclic_steps,
                    int directions, const std::string& closure) {
          CompareOptions o;
          o.collective_max = collective_max, o.collective_steps = collective_steps;
          o.cyclic_max = cyclic_max, o.cyclic_steps = cyclic_steps, o.directions = directions;
          o.closure = parse_closure(closure);
          return o;
        }),
        py::kw_only(), arg("collective_max") = d.collective_max, arg("collective_steps") = d.collective_steps,
        arg("cyclic_max") = d.cyclic_max, arg("cyclic_steps") = d.cyclic_steps, arg("directions") = d.directions,
        arg("closure") = std::string(to_string(d.closure)))
      .def_readwrite("collective_max", &CompareOptions::collective_max, "rad")
      .def_readwrite("collective_steps", &CompareOptions::collective_steps, "odd: includes theta_0 = 0")
      .def_readwrite("cyclic_max", &CompareOptions::cyclic_max, "rad")
      .def_readwrite("cyclic_steps", &CompareOptions::cyclic_steps, "cyclic magnitudes, both ends")
      .def_readwrite("directions", &CompareOptions::directions, "cyclic directions");
  def_closure(c, "closure of the exact mixer and of the coefficients: 'exact' or 'paper'");
  def_fields_repr(c, {"collective_max", "collective_steps", "cyclic_max", "cyclic_steps", "directions", "closure"});
}

// The Python class of SizingGrid.
void bind_sizing_grid(py::module_& m) {
  using py::arg;
  const SizingGrid d{};
  py::class_<SizingGrid> c(m, "SizingGrid",
                           "Grid of steady states of size_servos (analysis/servo_sizing.hpp): commands\n"
                           "(collective x cyclic x direction), rotor speeds (rpm), azimuths, blade moments\n"
                           "each in [-blade_moment_max, blade_moment_max] (N m), optional servo rates (rad/s)\n"
                           "and accelerations (rad/s^2). The defaults are the library's.");
  c.def(py::init([](double collective_max, int collective_steps, double cyclic_max, int cyclic_steps,
                    int directions, double rpm_min, double rpm_max, int rpm_steps, int azimuths,
                    double blade_moment_max, int moment_steps, double servo_rate_max, double servo_accel_max,
                    const std::string& closure, const std::string& distribution, int threads) {
          SizingGrid g;
          g.collective_max = collective_max, g.collective_steps = collective_steps;
          g.cyclic_max = cyclic_max, g.cyclic_steps = cyclic_steps, g.directions = directions;
          g.rpm_min = rpm_min, g.rpm_max = rpm_max, g.rpm_steps = rpm_steps, g.azimuths = azimuths;
          g.blade_moment_max = blade_moment_max, g.moment_steps = moment_steps;
          g.servo_rate_max = servo_rate_max, g.servo_accel_max = servo_accel_max;
          g.closure = parse_closure(closure);
          g.distribution = parse_distribution(distribution);
          g.threads = threads;
          return g;
        }),
        py::kw_only(), arg("collective_max") = d.collective_max, arg("collective_steps") = d.collective_steps,
        arg("cyclic_max") = d.cyclic_max, arg("cyclic_steps") = d.cyclic_steps, arg("directions") = d.directions,
        arg("rpm_min") = d.rpm_min, arg("rpm_max") = d.rpm_max, arg("rpm_steps") = d.rpm_steps,
        arg("azimuths") = d.azimuths, arg("blade_moment_max") = d.blade_moment_max,
        arg("moment_steps") = d.moment_steps, arg("servo_rate_max") = d.servo_rate_max,
        arg("servo_accel_max") = d.servo_accel_max, arg("closure") = std::string(to_string(d.closure)),
        arg("distribution") = std::string(to_string(d.distribution)), arg("threads") = d.threads)
      .def_readwrite("collective_max", &SizingGrid::collective_max, "rad")
      .def_readwrite("collective_steps", &SizingGrid::collective_steps)
      .def_readwrite("cyclic_max", &SizingGrid::cyclic_max, "rad")
      .def_readwrite("cyclic_steps", &SizingGrid::cyclic_steps)
      .def_readwrite("directions", &SizingGrid::directions)
      .def_readwrite("rpm_min", &SizingGrid::rpm_min, "rpm")
      .def_readwrite("rpm_max", &SizingGrid::rpm_max, "rpm")
      .def_readwrite("rpm_steps", &SizingGrid::rpm_steps)
      .def_readwrite("azimuths", &SizingGrid::azimuths, "rotor azimuths, every 2 pi / azimuths")
      .def_readwrite("blade_moment_max", &SizingGrid::blade_moment_max, "N m")
      .def_readwrite("moment_steps", &SizingGrid::moment_steps, "values of each blade moment, both ends")
      .def_readwrite("servo_rate_max", &SizingGrid::servo_rate_max, "rad/s (0: servos still)")
      .def_readwrite("servo_accel_max", &SizingGrid::servo_accel_max, "rad/s^2 (0: no acceleration)")
      .def_readwrite("threads", &SizingGrid::threads, "worker threads");
  def_closure(c, "closure: 'exact' or 'paper'");
  c.def_property(
      "distribution", [](const SizingGrid& g) { return std::string(to_string(g.distribution)); },
      [](SizingGrid& g, const std::string& v) { g.distribution = parse_distribution(v); },
      "4 servos: 'minimum_norm' (the torques of inverse_dynamics) or 'first_three' (servos 1-3\n"
      "carry the load alone, tau_4 = 0), for comparison");
  def_fields_repr(c, {"collective_max", "collective_steps", "cyclic_max", "cyclic_steps", "directions", "rpm_min",
                      "rpm_max", "rpm_steps", "azimuths", "blade_moment_max", "moment_steps", "servo_rate_max",
                      "servo_accel_max", "closure", "distribution", "threads"});
}

// The Python class of LinearMixer<double>.
void bind_linear_mixer_class(py::module_& m) {
  using py::arg;
  py::class_<LinearMixer<double>> c(m, "LinearMixer",
                                    "The linear law at a command (linearize(), core/linear_mixer.hpp):\n"
                                    "phi = phi_about + k (command - about).");
  using L = LinearMixer<double>;
  c.def_property_readonly("closure", [](const L& l) { return std::string(to_string(l.closure)); },
                          "closure the coefficients were taken from")
      .def_property_readonly("about", [](const L& l) { return command_array(l.about); },
                             "the linearisation command (collective, az0, az90), rad")
      .def_property_readonly("phi_about", [](const L& l) { return vector_array(l.phi_about.phi, l.servo_count); },
                             "phi* = mix(about) (n,), rad")
      .def_readonly("servo_count", &L::servo_count, "n")
      .def_property_readonly("k", [](const L& l) { return matrix(l.k, l.servo_count); },
                             "(n, 3): columns d phi / d theta_0, d theta_az0, d theta_az90 (rad/rad)")
      .def_property_readonly(
          "flight_coefficients", [](const L& l) { return matrix(l.flight_coefficients(), l.servo_count); },
          "(n, 3): the same law for (theta_0, c_0, c_90), columns k_c + k_0 + k_90, k_0, k_90")
      .def_property_readonly("arm", [](const L& l) { return vector_array(l.arm, l.servo_count); },
                             "the arm radii rho_i (n,), the arm correction's scale (m)")
      .def("__repr__", [](const L& l) {
        return "<swashplate.LinearMixer " + std::to_string(l.servo_count) + " servos, about (" +
               num(l.about.collective) + ", " + num(l.about.az0) + ", " + num(l.about.az90) + ") rad, " +
               to_string(l.closure) + ">";
      });
  def_copy(c);
}

void bind_options(py::module_& m) {
  bind_workspace_options(m);
  bind_compare_options(m);
  bind_sizing_grid(m);
  bind_linear_mixer_class(m);
}

ArmCorrection parse_arm(const std::string& a) {
  ArmCorrection out = ArmCorrection::none;
  if (!from_string(a, out))
    raise_input(std::string("arm must be '") + kArmCorrectionNames[0] + "', '" + kArmCorrectionNames[1] + "' or '" +
                kArmCorrectionNames[2] + "', got '" + a + "'");
  return out;
}

// ------------------------------------------------------------ result dicts

// Cyclic limits as arrays of a given shape.
py::dict limits_dict(const std::vector<CyclicLimit>& rows, const Shape& shape) {
  Array collective(shape), direction(shape), max_cyclic(shape);
  py::array_t<bool> feasible = bool_array(shape), unbounded = bool_array(shape);
  py::array_t<int> index = int_array(shape);
  std::vector<const char*> kind(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const CyclicLimit& r = rows[k];
    collective.mutable_data()[k] = r.collective;
    direction.mutable_data()[k] = r.direction;
    max_cyclic.mutable_data()[k] = r.max_cyclic;
    feasible.mutable_data()[k] = r.collective_feasible;
    unbounded.mutable_data()[k] = r.unbounded;
    index.mutable_data()[k] = r.active.index;
    kind[k] = to_string(r.active.kind);
  }
  py::dict d;
  d["collective"] = collective;
  d["direction"] = direction;
  d["collective_feasible"] = feasible;
  d["max_cyclic"] = max_cyclic;
  d["unbounded"] = unbounded;
  d["constraint"] = string_array(kind, shape);
  d["index"] = index;
  return d;
}

py::dict collective_range_dict(const CollectiveRange& r) {
  py::dict d;
  d["min"] = r.min;
  d["max"] = r.max;
  d["at_min"] = constraint_dict(r.at_min);
  d["at_max"] = constraint_dict(r.at_max);
  return d;
}

py::dict extreme_dict(const DirectionExtreme& e) {
  py::dict d = constraint_dict(e.active);
  d["max_cyclic"] = e.max_cyclic;
  d["direction"] = e.direction;
  return d;
}

// One law of the comparison over all rows, arrays of shape `shape`; n servos.
py::dict law_rows(const std::vector<MixerComparisonRow>& rows, LawResult MixerComparisonRow::*law, const Shape& shape,
                  int n) {
  py::array_t<std::uint8_t> status = int_array<std::uint8_t>(shape);
  py::array_t<bool> within = bool_array(shape);
  Array phi(with_core(shape, {n})), pose(with_core(shape, {3})), delivered(with_core(shape, {3})),
      error(with_core(shape, {3})), error_max(shape), binding(shape);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const LawResult& r = rows[k].*law;
    status.mutable_data()[k] = std::uint8_t(r.status.error);
    within.mutable_data()[k] = r.within_travel;
    put_n(phi.mutable_data() + n * k, r.phi.phi, n);
    put_pose(pose.mutable_data() + 3 * k, r.pose);
    put_command(delivered.mutable_data() + 3 * k, r.delivered);
    put_command(error.mutable_data() + 3 * k, r.error);
    error_max.mutable_data()[k] = r.error_max;
    binding.mutable_data()[k] = r.binding;
  }
  py::dict d;
  d["status"] = status;
  d["within_travel"] = within;
  d["phi"] = phi;
  d["pose"] = pose;
  d["delivered"] = delivered;
  d["error"] = error;
  d["error_max"] = error_max;
  d["binding"] = binding;
  return d;
}

py::dict law_summary(const LawSummary& s) {
  py::dict d;
  d["error_max"] = s.error_max;
  d["row"] = s.row;
  d["rows"] = s.rows;
  d["outside_travel"] = s.outside_travel;
  d["collective_from_cyclic"] = s.collective_from_cyclic;
  d["cyclic_from_collective"] = s.cyclic_from_collective;
  d["binding_max"] = s.binding_max;
  return d;
}

struct LawMember {
  const char* name;
  LawResult MixerComparisonRow::*row;
  LawSummary MixerComparison::*summary;
};
const LawMember kLaws[] = {
    {"exact", &MixerComparisonRow::exact, &MixerComparison::exact},
    {"linear", &MixerComparisonRow::linear, &MixerComparison::linear},
    {"linear_arm", &MixerComparisonRow::linear_arm, &MixerComparison::linear_arm},
    {"linear_arm_horn", &MixerComparisonRow::linear_arm_horn, &MixerComparison::linear_arm_horn},
};

py::dict comparison_dict(const MixerComparison& c, const Model<double>& m) {
  const CompareOptions& o = c.options;
  const Shape shape{o.collective_steps, o.cyclic_steps, o.directions};
  Array command(with_core(shape, {3})), cyclic(shape), direction(shape);
  py::array_t<bool> reachable = bool_array(shape);
  for (std::size_t k = 0; k < c.rows.size(); ++k) {
    const MixerComparisonRow& r = c.rows[k];
    put_command(command.mutable_data() + 3 * k, r.command);
    cyclic.mutable_data()[k] = r.cyclic;
    direction.mutable_data()[k] = r.direction;
    reachable.mutable_data()[k] = r.reachable;
  }
  py::dict rows, summary;
  rows["command"] = command;
  rows["cyclic"] = cyclic;
  rows["direction"] = direction;
  rows["reachable"] = reachable;
  for (const LawMember& l : kLaws) {
    rows[l.name] = law_rows(c.rows, l.row, shape, m.servo_count);
    summary[l.name] = law_summary(c.*(l.summary));
  }
  const py::ssize_t nd = py::ssize_t(c.plate_drop.size());
  Array dc(Shape{nd}), he(Shape{nd}), hl(Shape{nd, 2}), ha(Shape{nd, 2}), hh(Shape{nd, 2});
  py::array_t<long> samples = int_array<long>(Shape{nd});
  for (py::ssize_t k = 0; k < nd; ++k) {
    const PlateDrop& p = c.plate_drop[std::size_t(k)];
    dc.mutable_data()[k] = p.cyclic;
    he.mutable_data()[k] = p.h_exact;
    hl.mutable_data()[2 * k] = p.h_linear_min, hl.mutable_data()[2 * k + 1] = p.h_linear_max;
    ha.mutable_data()[2 * k] = p.h_arm_min, ha.mutable_data()[2 * k + 1] = p.h_arm_max;
    hh.mutable_data()[2 * k] = p.h_arm_horn_min, hh.mutable_data()[2 * k + 1] = p.h_arm_horn_max;
    samples.mutable_data()[k] = p.samples;
  }
  py::dict drop;
  drop["cyclic"] = dc;
  drop["h_exact"] = he;
  drop["h_linear"] = hl;
  drop["h_arm"] = ha;
  drop["h_arm_horn"] = hh;
  drop["samples"] = samples;
  py::dict d;
  d["options"] = o;
  d["law"] = c.law;
  d["servo_travel"] = travel(m);
  d["rows"] = rows;
  d["summary"] = summary;
  d["plate_drop"] = drop;
  return d;
}

// The states of the worst cases of n servos on n_b blades.
py::dict state_arrays(const std::vector<const SizingState*>& states, int n, int nb) {
  const Shape shape{py::ssize_t(states.size())};
  Array command(with_core(shape, {3})), cyclic(shape), direction(shape), rpm(shape), azimuth(shape),
      loads(with_core(shape, {nb})), phi(with_core(shape, {n})), rate(with_core(shape, {n})), accel(with_core(shape, {n}));
  for (std::size_t k = 0; k < states.size(); ++k) {
    const SizingState& s = *states[k];
    put_command(command.mutable_data() + 3 * k, s.command);
    cyclic.mutable_data()[k] = s.cyclic;
    direction.mutable_data()[k] = s.direction;
    rpm.mutable_data()[k] = s.rpm;
    azimuth.mutable_data()[k] = s.azimuth;
    put_n(loads.mutable_data() + nb * k, s.loads.moment, nb);
    put_n(phi.mutable_data() + n * k, s.phi.phi, n);
    put_n(rate.mutable_data() + n * k, s.servo_rate, n);
    put_n(accel.mutable_data() + n * k, s.servo_accel, n);
  }
  py::dict d;
  d["command"] = command;
  d["cyclic"] = cyclic;
  d["direction"] = direction;
  d["rpm"] = rpm;
  d["azimuth"] = azimuth;
  d["loads"] = loads;
  d["phi"] = phi;
  d["servo_rate"] = rate;
  d["servo_accel"] = accel;
  return d;
}

py::dict sizing_dict(const ServoSizing& r, const Model<double>& m) {
  const py::ssize_t n = r.servo_count;
  Array torque(Shape{n}), kgcm(Shape{n});
  py::array_t<bool> found = bool_array(Shape{n});
  std::vector<const SizingState*> states;
  for (py::ssize_t i = 0; i < n; ++i) {
    torque.mutable_data()[i] = r.servo[i].torque;
    kgcm.mutable_data()[i] = r.servo[i].torque_kgcm;
    found.mutable_data()[i] = r.servo[i].found;
    states.push_back(&r.servo[i].state);
  }
  py::dict d;
  d["grid"] = r.grid;
  d["found"] = found;
  d["torque"] = torque;
  d["torque_kgcm"] = kgcm;
  d["state"] = state_arrays(states, r.servo_count, m.rotor.blades);
  d["commands"] = r.commands;
  d["unreachable_commands"] = r.unreachable_commands;
  d["states"] = r.states;
  d["failed"] = r.failed;
  if (r.failed > 0) {
    d["first_failure"] = status_exception(r.first_failure.error, describe(r.first_failure, {}), r.first_failure.index,
                                          r.first_failure.amount);
  } else {
    d["first_failure"] = py::none();
  }
  return d;
}

py::dict harmonics_dict(const PitchHarmonics<double>& h) {
  py::dict d;
  d["samples"] = h.samples;
  d["harmonics"] = h.harmonics;
  d["collective"] = h.collective;
  d["cyclic_cos"] = h.cyclic_cos;
  d["cyclic_sin"] = h.cyclic_sin;
  d["cyclic_amplitude"] = h.cyclic_amplitude;
  d["cyclic_phase"] = h.cyclic_phase;
  d["amplitude"] = vector_array(h.amplitude, h.harmonics + 1);
  d["higher_rms"] = h.higher_rms;
  d["min"] = h.min;
  d["max"] = h.max;
  return d;
}

template <class T>
T options_or_default(const py::object& o) {
  return o.is_none() ? T{} : o.cast<T>();
}

// An offline analysis analysis(model, options, out) run without the GIL;
// its failure raised.
template <class Out, class Options>
Out run_offline(const Model<double>& m, const py::object& options,
                Status<double> (*analysis)(const Model<double>&, const Options&, Out&)) {
  const Options o = options_or_default<Options>(options);
  Out out;
  S s;
  {
    py::gil_scoped_release release;
    s = analysis(m, o, out);
  }
  check(s);
  return out;
}

// core/limiter.hpp: whether a command is feasible, and the exact cyclic limit.
void bind_limiter(py::module_& m) {
  using py::arg;
  m.def(
      "command_feasible",
      [](const ArrayLike& collective, const ArrayLikeOrNone& az0, const ArrayLikeOrNone& az90, const std::string& closure,
         const ModelLike& model, bool details) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Closure v = parse_closure(closure);
        const Batch b = command_batch(collective, az0, az90);
        const int n = md.servo_count;
        py::array_t<bool> feasible = bool_array(b.shape);
        Array phi = b.zeros({n});
        py::array_t<int> index = int_array(b.shape);
        std::vector<const char*> kind(std::size_t(b.rows));
        run_rows(b, ErrorMode::raise, kCommandInputs, [&](py::ssize_t k) {
          const PitchCommand<double> c = command_at(b, k);
          if (const S f = check_finite(c); !f) return f;
          ServoAngles<double> p;
          ActiveConstraint why;
          feasible.mutable_data()[k] = command_feasible<double>(md, c, v, &p, &why);
          put_n(phi.mutable_data() + n * k, p.phi, n);
          index.mutable_data()[k] = why.index;
          kind[std::size_t(k)] = to_string(why.kind);
          return S::success();
        });
        if (!details) return b.shape.empty() ? py::object(py::bool_(*feasible.data())) : py::object(feasible);
        py::dict d;
        d["feasible"] = b.shape.empty() ? py::object(py::bool_(*feasible.data())) : py::object(feasible);
        d["phi"] = phi;
        d["constraint"] = b.shape.empty() ? py::object(py::str(kind[0])) : string_array(kind, b.shape);
        d["index"] = b.shape.empty() ? py::object(py::int_(*index.data())) : py::object(index);
        return py::object(d);
      },
      arg("collective"), arg("az0") = py::none(), arg("az90") = py::none(), py::kw_only(), arg("closure") = to_string(Closure::exact),
      arg("model") = py::none(), arg("details") = false,
      "Whether the exact mixer reaches each command (core/limiter.hpp): a pose exists, the lower\n"
      "rods reach and every servo angle is inside its travel. Commands as for plate_pose.\n"
      "Returns a bool (array); details=True returns a dict with 'feasible', 'phi' (..., n) (the\n"
      "mixer's servo angles whenever it succeeds, zero otherwise), 'constraint' (the violated\n"
      "one: 'none', 'servo_min', 'servo_max', 'lower_rod', 'upper_rod', 'other') and 'index'.");

  m.def(
      "limit_command",
      [](const ArrayLike& collective, const ArrayLikeOrNone& az0, const ArrayLikeOrNone& az90, const std::string& closure,
         const ModelLike& model, int iterations, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Closure v = parse_closure(closure);
        const ErrorMode mode = parse_errors(errors);
        if (iterations < 1 || iterations > kLimiterMaxIterations)
          raise_input("iterations must be in [1, " + std::to_string(kLimiterMaxIterations) + "], got " +
                      std::to_string(iterations));
        const Batch b = command_batch(collective, az0, az90);
        const int n = md.servo_count;
        Array command = b.zeros({3}), servo = b.zeros({n}), cs = b.zeros(), ys = b.zeros();
        py::array_t<bool> limited = bool_array(b.shape), clamped = bool_array(b.shape);
        py::array_t<int> index = int_array(b.shape), cindex = int_array(b.shape);
        std::vector<const char*> kind(std::size_t(b.rows), "none"), ckind(std::size_t(b.rows), "none");
        Mask ok;
        run_rows(b, mode, kCommandInputs, [&](py::ssize_t k) {
          LimitedCommand<double> r;
          const S s = limit_command(md, command_at(b, k), v, r, iterations);
          if (!s) return s;
          put_command(command.mutable_data() + 3 * k, r.command);
          put_n(servo.mutable_data() + n * k, r.servo.phi, n);
          cs.mutable_data()[k] = r.collective_scale;
          ys.mutable_data()[k] = r.cyclic_scale;
          limited.mutable_data()[k] = r.limited;
          clamped.mutable_data()[k] = r.collective_clamped;
          index.mutable_data()[k] = r.active.index;
          cindex.mutable_data()[k] = r.collective_active.index;
          kind[std::size_t(k)] = to_string(r.active.kind);
          ckind[std::size_t(k)] = to_string(r.collective_active.kind);
          return s;
        }, &ok);
        const bool one = b.shape.empty();
        auto flag = [one](const py::array_t<bool>& a) { return one ? py::object(py::bool_(*a.data())) : py::object(a); };
        auto whole = [one](const py::array_t<int>& a) { return one ? py::object(py::int_(*a.data())) : py::object(a); };
        auto kinds = [&](const std::vector<const char*>& v) {
          return one ? py::object(py::str(v[0])) : string_array(v, b.shape);
        };
        py::dict d;
        d["command"] = command;
        d["servo"] = servo;
        d["collective_scale"] = scalar_or_array(cs);
        d["cyclic_scale"] = scalar_or_array(ys);
        d["limited"] = flag(limited);
        d["collective_clamped"] = flag(clamped);
        d["constraint"] = kinds(kind);
        d["index"] = whole(index);
        d["collective_constraint"] = kinds(ckind);
        d["collective_index"] = whole(cindex);
        return finish(d, mode, ok);
      },
      arg("collective"), arg("az0") = py::none(), arg("az90") = py::none(), py::kw_only(), arg("closure") = to_string(Closure::exact),
      arg("model") = py::none(), arg("iterations") = kLimiterIterations<double>, arg("errors") = "raise",
      "The real-time limiter (core/limiter.hpp): each command brought into the reachable set,\n"
      "the collective scaled toward 0 if it alone is infeasible, then the cyclic along its ray,\n"
      "each by `iterations` bisection steps. Commands as for plate_pose. Returns a dict:\n"
      "'command' (..., 3) the reachable command, 'servo' (..., n) its servo angles,\n"
      "'collective_scale' and 'cyclic_scale' (out / in), 'limited', 'collective_clamped',\n"
      "'constraint' and 'index' (the constraint met at the returned boundary point), and\n"
      "'collective_constraint', 'collective_index' (the collective's, when it was clamped).");
}

// core/linear_mixer.hpp: the linear law about a command, and its evaluation.
void bind_linear_law(py::module_& m) {
  using py::arg;
  m.def(
      "linearize",
      [](const std::string& closure, const ArrayLikeOrNone& about, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Closure v = parse_closure(closure);
        const PitchCommand<double> at =
            about.is_none() ? design_command(model_arg.get()) : command_of(about, "about");
        LinearMixer<double> law;
        check(linearize(model_arg.get(), v, law, at), kCommandInputs);
        return law;
      },
      py::kw_only(), arg("closure") = to_string(Closure::exact), arg("about") = py::none(), arg("model") = py::none(),
      "The linear law flight stacks use, from the exact Jacobian d phi / d command at `about`\n"
      "(a command (3,); None: the design command, design_command(), where phi* = phi_ref)\n"
      "(core/linear_mixer.hpp). Returns a LinearMixer.");

  m.def(
      "linear_mix",
      [](const LinearMixer<double>& law, const ArrayLike& collective, const ArrayLikeOrNone& az0, const ArrayLikeOrNone& az90,
         const std::string& arm, const std::string& errors) {
        const ArmCorrection a = parse_arm(arm);
        const ErrorMode mode = parse_errors(errors);
        const Batch b = command_batch(collective, az0, az90);
        const int n = law.servo_count;
        Array out = b.zeros({n});
        Mask ok;
        run_rows(b, mode, kCommandInputs, [&](py::ssize_t k) {
          const PitchCommand<double> c = command_at(b, k);
          if (const S f = check_finite(c); !f) return f;
          ServoAngles<double> phi;
          const S s = linear_mix(law, c, a, phi);
          if (s) put_n(out.mutable_data() + n * k, phi.phi, n);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("law"), arg("collective"), arg("az0") = py::none(), arg("az90") = py::none(), py::kw_only(),
      arg("arm") = to_string(ArmCorrection::none), arg("errors") = "raise",
      "Servo angles (..., n) of the linear law `law` (linearize()) for commands as for plate_pose.\n"
      "arm: 'none' (phi = the linear law), 'asin' (the arm correction: the law read as the arm\n"
      "ball's height y_i = rho_i sin(phi_i)) or 'asin_sin' (arm and horn correction). With a correction,\n"
      "an arm ball height beyond the arm (|y_i| > rho_i) fails with lower_rod_unreachable.");
}

// core/pitch_curve.hpp: the pitch over a revolution and its harmonics.
void bind_pitch_curve(py::module_& m) {
  using py::arg;
  m.def(
      "pitch_curve",
      [](const ArrayLikeOrNone& command, const ArrayLikeOrNone& pose, int samples, const std::string& mixer,
         const std::string& closure, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const Closure vm = parse_closure(mixer), vc = parse_closure(closure);
        if (command.is_none() == pose.is_none()) raise_input("give either a command or pose=, not both");
        if (samples < 4) raise_input("samples must be at least 4, got " + std::to_string(samples));
        Array pitches(Shape{samples, md.rotor.blades}), az(Shape{samples});
        PitchHarmonics<double> h;
        S s;
        if (!command.is_none()) {
          const PitchCommand<double> c = command_of(command, "command");
          py::gil_scoped_release release;
          s = pitch_curve(md, c, samples, pitches.mutable_data(), h, vm, vc);
        } else {
          const Batch pb = broadcast({{pose, 3, "pose"}});
          if (!pb.shape.empty()) raise_input("pose must be one pose (3,), not a batch");
          const double* p = pb.row(0, 0);
          const PlatePose<double> x{p[0], p[1], p[2]};
          py::gil_scoped_release release;
          s = pitch_curve(md, x, samples, pitches.mutable_data(), h, vc);
        }
        check(s, command.is_none() ? std::vector<std::string>{"pose (h)", "pose (alpha)", "pose (beta)"}
                                   : kCommandInputs);
        for (int k = 0; k < samples; ++k) az.mutable_data()[k] = 2 * kPi * double(k) / double(samples);
        py::dict d = harmonics_dict(h);
        d["azimuth"] = az;
        d["theta_b"] = pitches;
        return d;
      },
      arg("command") = py::none(), py::kw_only(), arg("pose") = py::none(), arg("samples") = 72,
      arg("mixer") = "exact", arg("closure") = to_string(Closure::exact), arg("model") = py::none(),
      "Blade pitch over one revolution (core/pitch_curve.hpp) for a command (3,) (pose by the\n"
      "exact mixer in the closure `mixer`) or a plate pose (pose=, (3,)), at `samples` azimuths\n"
      "2 pi k / samples, through the rotating closure `closure`. Returns a dict: 'azimuth'\n"
      "(samples,), 'theta_b' (samples, n_b) every blade's pitch (blade 1 at the azimuth) and\n"
      "blade 1's Fourier content: 'collective' (a_0),\n"
      "'cyclic_cos' (a_1), 'cyclic_sin' (b_1), 'cyclic_amplitude', 'cyclic_phase', 'amplitude'\n"
      "(harmonics + 1,), 'higher_rms', 'min', 'max', 'samples', 'harmonics'.");
}

// analysis/cyclic_workspace.hpp: the cyclic limit, collective range and workspace.
void bind_workspace(py::module_& m) {
  using py::arg;
  m.def(
      "cyclic_limit",
      [](const ArrayLike& collective, const ArrayLike& direction, const OrNone<WorkspaceOptions>& options,
         const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const WorkspaceOptions o = options_or_default<WorkspaceOptions>(options);
        const Batch b = broadcast({{collective, 0, "collective"}, {direction, 0, "direction"}});
        std::vector<CyclicLimit> rows(std::size_t(b.rows));
        run_rows(b, ErrorMode::raise, {"collective", "direction"}, [&](py::ssize_t k) {
          return cyclic_limit(md, *b.row(0, k), *b.row(1, k), o, rows[std::size_t(k)]);
        });
        py::dict d = limits_dict(rows, b.shape);
        if (b.shape.empty())
          for (auto item : d) d[item.first] = py::array(item.second.cast<py::array>()).attr("item")();
        return d;
      },
      arg("collective"), arg("direction"), arg("options") = py::none(), py::kw_only(), arg("model") = py::none(),
      "The largest cyclic magnitude along each ray (collective theta_0, direction psi; they\n"
      "broadcast) that the servo travel and the rods allow (analysis/cyclic_workspace.hpp):\n"
      "a dict of arrays (...): 'collective', 'direction', 'collective_feasible', 'max_cyclic'\n"
      "(rad), 'unbounded', 'constraint' (violated just beyond the boundary) and 'index'.\n"
      "options: a WorkspaceOptions (None: the defaults).");

  m.def(
      "collective_range",
      [](const OrNone<WorkspaceOptions>& options, const ModelLike& model) {
        const ModelArg model_arg(model);
        return collective_range_dict(run_offline(model_arg.get(), options, &collective_range));
      },
      arg("options") = py::none(), py::kw_only(), arg("model") = py::none(),
      "The collective range at zero cyclic: a dict with 'min', 'max' (rad) and 'at_min',\n"
      "'at_max' ({'constraint', 'index'}: what binds there).");

  m.def(
      "cyclic_workspace",
      [](const OrNone<WorkspaceOptions>& options, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        const CyclicWorkspace w = run_offline(md, options, &cyclic_workspace);
        py::dict d;
        d["options"] = w.options;
        d["servo_travel"] = travel(md);
        d["collective_range"] = collective_range_dict(w.collective);
        d["rows"] = limits_dict(w.rows, Shape{w.options.collective_steps, w.options.directions});
        d["zero"] = limits_dict(w.zero, Shape{py::ssize_t(w.zero.size())});
        d["zero_min"] = extreme_dict(w.zero_min);
        d["zero_max"] = extreme_dict(w.zero_max);
        return d;
      },
      arg("options") = py::none(), py::kw_only(), arg("model") = py::none(),
      "The true cyclic limit over the collective grid x directions (analysis/cyclic_workspace.hpp):\n"
      "a dict with 'options', 'servo_travel' (n, 2), 'collective_range' (as collective_range),\n"
      "'rows' (the cyclic_limit arrays, shape (collective_steps, directions)), 'zero' (at\n"
      "theta_0 = 0 exactly, (directions,)) and 'zero_min', 'zero_max' (the smallest and largest\n"
      "limit over 'zero': 'max_cyclic', 'direction', 'constraint', 'index').");
}

// analysis/servo_sizing.hpp: the worst servo torques and the torques at given states.
void bind_servo_sizing(py::module_& m) {
  using py::arg;
  m.def(
      "size_servos",
      [](const OrNone<SizingGrid>& grid, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        return sizing_dict(run_offline(md, grid, &size_servos), md);
      },
      arg("grid") = py::none(), py::kw_only(), arg("model") = py::none(),
      "The worst torque of each servo over a grid of steady states (analysis/servo_sizing.hpp).\n"
      "grid: a SizingGrid (None: the defaults). Returns a dict: 'grid', per servo (n,): 'found',\n"
      "'torque' (signed, N m), 'torque_kgcm', 'state' (where it occurs: 'command' (n, 3),\n"
      "'cyclic', 'direction', 'rpm', 'azimuth', 'loads' (n, n_b), 'phi', 'servo_rate',\n"
      "'servo_accel' (n, n)); the counts 'commands', 'unreachable_commands', 'states', 'failed'\n"
      "and 'first_failure' (the exception of the first failed state, or None).");

  m.def(
      "sizing_torques",
      [](const ArrayLike& command, const ArrayLike& rpm, const ArrayLike& azimuth, const ArrayLikeOrNone& loads,
         const ArrayLikeOrNone& servo_rate, const ArrayLikeOrNone& servo_accel, const std::string& closure,
         const std::string& distribution, const ModelLike& model, const std::string& errors) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        SizingGrid g;
        g.closure = parse_closure(closure);
        g.distribution = parse_distribution(distribution);
        const ErrorMode mode = parse_errors(errors);
        const int n = md.servo_count, nb = md.rotor.blades;
        // The optional inputs (None: zero) after the three given ones.
        std::vector<Arg> args{{command, 3, "command"}, {rpm, 0, "rpm"}, {azimuth, 0, "azimuth"}};
        std::vector<std::string> names{"command", "rpm", "azimuth"};
        struct Optional {
          const py::object& obj;
          int width;
          const char* name;
          std::size_t at = 0;
        } optional[3] = {{loads, nb, "loads"}, {servo_rate, n, "servo_rate"}, {servo_accel, n, "servo_accel"}};
        for (Optional& o : optional)
          if (!o.obj.is_none()) {
            o.at = args.size();
            args.push_back({o.obj, o.width, o.name});
            names.push_back(o.name);
          }
        const Batch b = broadcast(args);
        Array out = b.zeros({n});
        Mask ok;
        run_rows(b, mode, names, [&](py::ssize_t k) {
          for (std::size_t i = 0; i < args.size(); ++i)
            for (int j = 0; j < std::max(args[i].width, 1); ++j)
              if (!std::isfinite(b.row(i, k)[j])) return S::fail(Error::non_finite_input, int(i) + 1);
          SizingState st;
          const double* c = b.row(0, k);
          st.command = {c[0], c[1], c[2]};
          st.rpm = *b.row(1, k);
          st.azimuth = *b.row(2, k);
          if (optional[0].at) put_n(st.loads.moment.data(), b.row(optional[0].at, k), nb);
          if (optional[1].at) put_n(st.servo_rate.data(), b.row(optional[1].at, k), n);
          if (optional[2].at) put_n(st.servo_accel.data(), b.row(optional[2].at, k), n);
          ServoVector<double> tau;
          const S s = sizing_torques(md, st, g, tau);
          if (s) put_n(out.mutable_data() + n * k, tau, n);
          return s;
        }, &ok);
        return finish(out, mode, ok);
      },
      arg("command"), arg("rpm"), arg("azimuth"), arg("loads") = py::none(), arg("servo_rate") = py::none(),
      arg("servo_accel") = py::none(), py::kw_only(), arg("closure") = to_string(Closure::exact), arg("distribution") = to_string(Distribution::minimum_norm),
      arg("model") = py::none(), arg("errors") = "raise",
      "The servo torques (..., n) (N m) at steady states of size_servos: a command (..., 3) held\n"
      "by the exact mixer, the rotor at `rpm` seen at `azimuth` (rad), blade moments loads\n"
      "(..., n_b) (N m) and servo rates and accelerations (..., n) (None: zero). Inputs\n"
      "broadcast. distribution (4 servos): as SizingGrid.distribution.");
}

// analysis/mixer_comparison.hpp: the linear laws against the exact mixer.
void bind_mixer_comparison(py::module_& m) {
  using py::arg;
  m.def(
      "compare_mixers",
      [](const OrNone<CompareOptions>& options, const ModelLike& model) {
        const ModelArg model_arg(model);
        const Model<double>& md = model_arg.get();
        return comparison_dict(run_offline(md, options, &compare_mixers), md);
      },
      arg("options") = py::none(), py::kw_only(), arg("model") = py::none(),
      "The linear laws against the exact mixer over the command grid (analysis/mixer_comparison.hpp).\n"
      "options: a CompareOptions (None: the defaults). Returns a dict: 'options', 'law' (the\n"
      "LinearMixer at the design command), 'servo_travel' (n, 2), 'rows' (shape (collective_steps,\n"
      "cyclic_steps, directions): 'command' (..., 3), 'cyclic', 'direction', 'reachable', and per\n"
      "law ('exact', 'linear', 'linear_arm', 'linear_arm_horn') a dict of 'status' (the Error\n"
      "values, 0 = ok), 'within_travel', 'phi' (..., n), 'pose', 'delivered', 'error' (..., 3),\n"
      "'error_max', 'binding' (4 servos: the largest rod mismatch at the delivered pose, m)),\n"
      "'summary' (per law: 'error_max', 'row' (flat C-order index into rows, -1: none), 'rows',\n"
      "'outside_travel', 'collective_from_cyclic', 'cyclic_from_collective', 'binding_max') and\n"
      "'plate_drop' ('cyclic', 'h_exact' (m,), 'h_linear', 'h_arm', 'h_arm_horn' (m, 2) = [min,\n"
      "max] over the directions at theta_0 = 0, 'samples').");
}

}  // namespace

void bind_flight(py::module_& m) {
  bind_options(m);
  bind_limiter(m);
  bind_linear_law(m);
  bind_pitch_curve(m);
  bind_workspace(m);
  bind_servo_sizing(m);
  bind_mixer_comparison(m);
}

}  // namespace swashplate::python
