// Shared machinery of the Python bindings (see common.hpp).
#include "common.hpp"

#include "swashplate/io/describe.hpp"
#include "swashplate/io/numbers.hpp"
#include "swashplate/io/ranges.hpp"
#include "swashplate/io/templates.hpp"
#include "swashplate/io/validate.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace swashplate::python {

namespace {

// Created once by register_errors(); deliberately leaked (they live as long
// as the interpreter, and must not be released after it is gone).
PyObject* g_kinematics_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_params_error = nullptr;
PyObject* g_params_warning = nullptr;

const char* const kStatusAttributes =
    "Attributes: code (swashplate.Error, None when the error is not a core status), index\n"
    "(the core's index: rod, blade, rocker, servo or input, 1-based; 0 when it has none),\n"
    "amount (how much: the signed length mismatch of a rod in m, > 0 too long; the signed\n"
    "servo excess in rad, > 0 above the maximum; a condition number; a residual), row (the\n"
    "failing row of a batch in C order, None for a single evaluation).";

PyObject* new_error(const char* name, const std::string& doc, PyObject* base) {
  PyObject* cls = PyErr_NewExceptionWithDoc(name, doc.c_str(), base, nullptr);
  if (!cls) throw py::error_already_set();
  py::handle h(cls);
  h.attr("code") = py::none();
  h.attr("index") = 0;
  h.attr("amount") = 0.0;
  h.attr("row") = py::none();
  return cls;
}

std::string shape_text(const Shape& s) {
  std::string t = "(";
  for (std::size_t i = 0; i < s.size(); ++i) t += (i ? ", " : "") + std::to_string(s[i]);
  return t + (s.size() == 1 ? ",)" : ")");
}

std::string row_text(py::ssize_t row, const Shape& shape) {
  if (row < 0) return "";
  if (shape.size() <= 1) return "row " + std::to_string(row) + ": ";
  Shape idx(shape.size());
  py::ssize_t k = row;
  for (std::size_t d = shape.size(); d-- > 0;) {
    idx[d] = k % shape[d];
    k /= shape[d];
  }
  return "at index " + shape_text(idx) + ": ";
}

}  // namespace

ModelArg::ModelArg(const py::object& model) {
  if (model.is_none()) {
    // never destroyed: outlives the interpreter
    static const auto* table1 = new std::shared_ptr<const PyModel>(std::make_shared<PyModel>(Params::table1()));
    held_ = *table1;
    return;
  }
  if (py::isinstance<PyModel>(model)) {
    held_ = model.cast<std::shared_ptr<PyModel>>();
    return;
  }
  if (py::isinstance<Params>(model) || is_path(model)) {
    auto pm = std::make_shared<PyModel>(is_path(model) ? params_from_file(model, false) : model.cast<const Params&>());
    if (!pm->model.valid) raise_invalid_params(pm->params);
    held_ = std::move(pm);
    return;
  }
  throw py::type_error("model must be a swashplate.Model, a swashplate.Params, a parameter file's path (str or "
                       "os.PathLike) or None, got " +
                       std::string(py::str(py::type::handle_of(model).attr("__name__"))));
}

bool is_path(py::handle obj) {
  if (PyUnicode_Check(obj.ptr()) || PyBytes_Check(obj.ptr())) return true;
  static PyObject* path_like = py::object(py::module_::import("os").attr("PathLike")).release().ptr();  // kept
  const int r = PyObject_IsInstance(obj.ptr(), path_like);
  if (r < 0) throw py::error_already_set();
  return r == 1;
}

void raise_params_file_error(const std::vector<ParamsFileError>& errs) {
  std::string msg = "invalid parameter file:";
  py::list list;
  for (const ParamsFileError& e : errs) {
    msg += "\n  " + e.what();
    list.append(py::make_tuple(e.key, e.what()));
  }
  py::handle cls(g_params_error);
  py::object ex = cls(msg);
  ex.attr("issues") = list;
  PyErr_SetObject(g_params_error, ex.ptr());
  throw py::error_already_set();
}

namespace {
// What a parameter reader found, as params_from_file reports it.
Params checked_read(bool ok, const Params& p, const std::vector<ParamsFileError>& errs,
                    const std::vector<ParamsFileError>& warnings, bool strict) {
  if (!ok) raise_params_file_error(errs);
  if (strict && !warnings.empty()) raise_params_file_error(warnings);
  for (const ParamsFileError& w : warnings)
    if (PyErr_WarnEx(g_params_warning, w.what().c_str(), 1) < 0) throw py::error_already_set();
  return p;
}
}  // namespace

Params params_from_file(py::handle file, bool strict) {
  // str, bytes or any os.PathLike, as open() takes (TypeError otherwise)
  const std::string path = py::str(py::module_::import("os").attr("fsdecode")(file));
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    // A template's name given where a path goes: say how to name a template.
    Params unused{ParamsNoInit{}};
    const std::string what = mechanism_template(path, unused)
                                 ? "no such parameter file (for the template, give Params.template('" + path + "'))"
                                 : "no such parameter file";
    py::object e = py::reinterpret_borrow<py::object>(PyExc_FileNotFoundError)(ENOENT, what, path);
    PyErr_SetObject(PyExc_FileNotFoundError, e.ptr());
    throw py::error_already_set();
  }
  Params p;
  std::vector<ParamsFileError> errs, warnings;
  return checked_read(read_params_file(path, p, errs, &warnings), p, errs, warnings, strict);
}

Params params_from_text(const std::string& text, bool strict) {
  Params p;
  std::vector<ParamsFileError> errs, warnings;
  return checked_read(parse_params(text, "<string>", p, errs, &warnings), p, errs, warnings, strict);
}

void raise_invalid_params(const Params& p) {
  std::string msg = "invalid parameters:";
  py::list list;
  for (const ParamMessage& i : validate(p)) {
    msg += "\n  " + i.key + ": " + i.message;
    list.append(py::make_tuple(i.key, i.message));
  }
  py::handle cls(g_params_error);
  py::object e = cls(msg);
  e.attr("issues") = list;
  PyErr_SetObject(g_params_error, e.ptr());
  throw py::error_already_set();
}

Closure parse_closure(const std::string& c) {
  Closure out = Closure::exact;
  if (!from_string(c, out))
    raise_input(std::string("closure must be '") + kClosureNames[0] + "' or '" + kClosureNames[1] + "', got '" + c + "'");
  return out;
}

ErrorMode parse_errors(const std::string& e) {
  if (e == "raise") return ErrorMode::raise;
  if (e == "mask") return ErrorMode::mask;
  raise_input("errors must be 'raise' or 'mask', got '" + e + "'");
}

void register_errors(py::module_& m) {
  if (!g_kinematics_error) {
    g_kinematics_error = new_error(
        "swashplate.KinematicsError",
        std::string("The mechanism cannot do what was asked: a failed swashplate::Status whose\n"
                    "exit class is `mechanism` (core/errors.def; exit 3 at the command line).\n\n") +
            kStatusAttributes,
        PyExc_ValueError);
    g_input_error = new_error(
        "swashplate.InputError",
        std::string("Bad input, the caller's mistake (exit 2, a usage error, at the command line): a\n"
                    "non-finite number, a wrong shape, an unknown option value, an option out of its\n"
                    "range, or a failed swashplate::Status whose exit class is `input`\n"
                    "(core/errors.def: non_finite_input, invalid_model, invalid_argument).\n\n") +
            kStatusAttributes,
        PyExc_ValueError);
    g_params_error = new_error("swashplate.ParamsError",
                               "Parameters that describe no mechanism (Model(params), a model= Params, a\n"
                               "parameter file): .issues lists the (key, message) pairs. An InputError.",
                               g_input_error);
    py::handle(g_params_error).attr("issues") = py::list();
    g_params_warning = PyErr_NewExceptionWithDoc(
        "swashplate.ParamsWarning",
        "A parameter file's value no real helicopter has (plausibility(): mostly millimetres or\n"
        "grams typed as SI), warned when model= names the file, Model(path) or Params.from_file\n"
        "reads it; the text is the one swash prints after \"swash <command>: warning: \"\n"
        "(\"file:line:col: key: message\"). strict=True (Params.from_file) makes them errors.",
        PyExc_UserWarning, nullptr);
    if (!g_params_warning) throw py::error_already_set();
  }
  m.attr("KinematicsError") = py::handle(g_kinematics_error);
  m.attr("InputError") = py::handle(g_input_error);
  m.attr("ParamsError") = py::handle(g_params_error);
  m.attr("ParamsWarning") = py::handle(g_params_warning);
}

void import_errors() {
  if (g_kinematics_error) return;
  py::module_ core = py::module_::import("swashplate._swashplate");
  // kept, as the ones register_errors() made
  g_kinematics_error = core.attr("KinematicsError").cast<py::object>().release().ptr();
  g_input_error = core.attr("InputError").cast<py::object>().release().ptr();
  g_params_error = core.attr("ParamsError").cast<py::object>().release().ptr();
  g_params_warning = core.attr("ParamsWarning").cast<py::object>().release().ptr();
}

void raise_input(const std::string& message) {
  PyErr_SetString(g_input_error, message.c_str());
  throw py::error_already_set();
}

std::string describe(const Status<double>& s, const std::vector<std::string>& inputs) {
  // The library's one describer (swashplate/io/describe.hpp).
  return swashplate::describe(s, std::span<const std::string>(inputs));
}

py::object status_exception(Error code, const std::string& message, int index, double amount, py::ssize_t row,
                            const Shape& shape) {
  py::handle cls(error_class(code) == ErrorClass::input ? g_input_error : g_kinematics_error);
  py::object e = cls(row_text(row, shape) + message);
  e.attr("code") = py::cast(code);
  e.attr("index") = index;
  e.attr("amount") = amount;
  e.attr("row") = row < 0 ? py::object(py::none()) : py::object(py::int_(row));
  return e;
}

void raise_error(Error code, const std::string& message, int index, double amount, py::ssize_t row,
                 const Shape& shape) {
  py::object e = status_exception(code, message, index, amount, row, shape);
  PyErr_SetObject(py::type::handle_of(e).ptr(), e.ptr());
  throw py::error_already_set();
}

void raise_status(const Status<double>& s, const std::vector<std::string>& inputs, py::ssize_t row,
                  const Shape& shape) {
  raise_error(s.error, describe(s, inputs), int(s.index), double(s.amount), row, shape);
}

std::string num(double v) { return format_shortest(v); }

// ---------------------------------------------------------------- batches

Shape with_core(const Shape& lead, std::initializer_list<py::ssize_t> core) {
  Shape s = lead;
  s.insert(s.end(), core.begin(), core.end());
  return s;
}

Array Batch::zeros(std::initializer_list<py::ssize_t> core) const {
  Array a(with_core(shape, core));
  std::fill(a.mutable_data(), a.mutable_data() + a.size(), 0.0);
  return a;
}

Batch broadcast(const std::vector<Arg>& args) {
  Batch b;
  std::vector<Shape> leads;
  for (const Arg& a : args) {
    Array arr = Array::ensure(a.obj);
    if (!arr) throw py::type_error(std::string(a.name) + " must be an array of numbers");
    Shape s(arr.shape(), arr.shape() + arr.ndim());
    if (a.width > 0) {
      if (s.empty() || s.back() != a.width)
        raise_input(std::string(a.name) + " must have a last dimension of " + std::to_string(a.width) +
                              ", got shape " + shape_text(s));
      s.pop_back();
    }
    leads.push_back(s);
    b.in.push_back(std::move(arr));
    b.width.push_back(a.width);
  }
  // numpy's broadcasting rules over the leading dimensions.
  std::size_t nd = 0;
  for (const Shape& s : leads) nd = std::max(nd, s.size());
  b.shape.assign(nd, 1);
  std::size_t k = 0;
  for (const Arg& a : args) {
    const Shape& s = leads[k++];
    for (std::size_t d = 0; d < s.size(); ++d) {
      py::ssize_t& t = b.shape[nd - s.size() + d];
      if (s[d] == t || s[d] == 1) continue;
      if (t == 1) {
        t = s[d];
        continue;
      }
      std::string names;
      std::size_t j = 0;
      for (const Arg& o : args) {
        names += (j ? ", " : "") + std::string(o.name) + " " + shape_text(leads[j]);
        ++j;
      }
      raise_input("the leading dimensions of the inputs do not broadcast: " + names +
                            std::string(" (argument ") + a.name + ")");
    }
  }
  b.rows = 1;
  for (py::ssize_t n : b.shape) b.rows *= n;
  py::module_ np = py::module_::import("numpy");
  for (std::size_t i = 0; i < b.in.size(); ++i) {
    if (leads[i] == b.shape) continue;
    Shape full = b.shape;
    if (b.width[i] > 0) full.push_back(b.width[i]);
    py::tuple t(full.size());
    for (std::size_t d = 0; d < full.size(); ++d) t[d] = full[d];
    b.in[i] = Array::ensure(np.attr("ascontiguousarray")(np.attr("broadcast_to")(b.in[i], t)));
  }
  return b;
}

Batch command_batch(const py::object& a, const py::object& b, const py::object& c,
                    const std::vector<std::string>& names, CommandKind kind) {
  const bool harmonic = kind == CommandKind::harmonic;
  py::object second = b, third = c;
  const py::object zero = py::float_(0.0);
  if (harmonic && second.is_none() != third.is_none()) (second.is_none() ? second : third) = zero;
  if (second.is_none() != third.is_none())
    throw py::type_error("give either one (..., 3) array of commands, the collective alone or all of " + names[0] +
                         ", " + names[1] + ", " + names[2] + " (a three-point command needs both " + names[1] +
                         " and " + names[2] + ")");
  if (second.is_none()) {
    const Array one = Array::ensure(a);
    if (one && one.ndim() == 0) {
      // A collective alone: zero cyclic (a level plate), as the command line's.
      second = harmonic ? zero : a;
      third = harmonic ? zero : a;
    } else if (one && one.ndim() > 0 && one.shape(one.ndim() - 1) != 3) {
      const std::string cyclic = harmonic ? "lateral=0" : names[1] + " and " + names[2] + " equal to them";
      raise_input("command must be a number (the collective, with zero cyclic) or an array (..., 3) of commands, got "
                  "shape " + shape_text(Shape(one.shape(), one.shape() + one.ndim())) +
                  "; for an array of collectives with zero cyclic give " + cyclic);
    }
  }
  Batch out = second.is_none() ? broadcast({{a, 3, "command"}})
                               : broadcast({{a, 0, names[0].c_str()}, {second, 0, names[1].c_str()},
                                            {third, 0, names[2].c_str()}});
  check_range(out, Quantity::pitch, names);
  return out;
}

void check_range(const Batch& b, Quantity q, const std::vector<std::string>& names) {
  for (py::ssize_t k = 0; k < b.rows; ++k) {
    std::array<double, 3> v{};
    if (b.in.size() == 1) {
      const double* c = b.row(0, k);
      v = {c[0], c[1], c[2]};
    } else {
      v = {*b.row(0, k), *b.row(1, k), *b.row(2, k)};
    }
    for (std::size_t j = 0; j < 3; ++j) {
      // A non-finite value is the core's to report (non_finite_input).
      if (!std::isfinite(v[j]) || within_limit(q, v[j])) continue;
      const py::ssize_t row = b.shape.empty() ? -1 : k;
      py::object e = py::handle(g_input_error)(
          row_text(row, b.shape) + names[j] + ": " + range_error(q, v[j], false) +
          (suggests_person_unit(q, v[j], false) ? " convert with swashplate.radians()" : ""));
      e.attr("amount") = v[j];
      e.attr("row") = row < 0 ? py::object(py::none()) : py::object(py::int_(row));
      PyErr_SetObject(g_input_error, e.ptr());
      throw py::error_already_set();
    }
  }
}

std::array<double, 3> command_values(const Batch& b, py::ssize_t k) {
  if (b.in.size() == 1) {
    const double* c = b.row(0, k);
    return {c[0], c[1], c[2]};
  }
  return {*b.row(0, k), *b.row(1, k), *b.row(2, k)};
}

namespace {
std::vector<std::string> numbered(const std::string& what, const char* item, int n) {
  std::vector<std::string> out;
  for (int i = 1; i <= n; ++i) out.push_back(what + " (" + item + " " + std::to_string(i) + ")");
  return out;
}
}  // namespace

std::vector<std::string> per_servo(const std::string& what, int n) { return numbered(what, "servo", n); }
std::vector<std::string> per_blade(const std::string& what, int n) { return numbered(what, "blade", n); }

std::vector<std::string> join(std::initializer_list<std::vector<std::string>> parts) {
  std::vector<std::string> out;
  for (const auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

py::object scalar_or_array(py::object a) {
  if (py::isinstance<py::array>(a) && a.cast<py::array>().ndim() == 0) return py::float_(a);
  return a;
}

Status<double> check_finite(const double* p, int n, int index) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(p[i])) return Status<double>::fail(Error::non_finite_input, index + i);
  return Status<double>::success();
}

const std::vector<std::string>& pose_inputs() {
  static const std::vector<std::string> names = {"pose (h)", "pose (alpha)", "pose (beta)"};
  return names;
}

py::object finish(py::object result, ErrorMode mode, const Mask& ok) {
  result = scalar_or_array(std::move(result));
  if (mode == ErrorMode::mask) {
    py::object mask = ok.ndim() == 0 ? py::object(py::bool_(*ok.data())) : py::object(ok);
    return py::make_tuple(std::move(result), mask);
  }
  return result;
}

py::object view_last(const Array& base, py::ssize_t offset, py::ssize_t count) {
  const py::ssize_t nd = base.ndim();
  if (nd == 1 && count == 0) return py::float_(base.data()[offset]);
  Shape shape(base.shape(), base.shape() + nd - 1), strides(base.strides(), base.strides() + nd - 1);
  if (count > 0) {
    shape.push_back(count);
    strides.push_back(base.strides()[nd - 1]);
  }
  return py::array(py::dtype::of<double>(), shape, strides, base.data() + offset, base);
}

}  // namespace swashplate::python
