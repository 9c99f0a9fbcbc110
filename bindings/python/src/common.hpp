// Shared machinery of the Python bindings: the model argument, the closure=
// and errors= options, numpy broadcasting of batched inputs, the loop that
// runs a core function over every row (without the GIL), and the translation
// of a failed swashplate::Status into a Python exception: InputError for the
// codes whose exit class is `input` (core/errors.def: the caller's mistake,
// exit 2 at the command line), KinematicsError for the mechanism's (exit 3).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <algorithm>
#include <array>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "swashplate/analysis/outcome.hpp"
#include "swashplate/core/model.hpp"
#include "swashplate/core/params.hpp"
#include "swashplate/core/status.hpp"
#include "swashplate/core/types.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/ranges.hpp"

namespace swashplate::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using Shape = std::vector<py::ssize_t>;

// The Python `Model`: the parameters it was built from and the core model.
struct PyModel {
  Params params;
  Model<double> model;
  explicit PyModel(const Params& p) : params(p), model(p) {}
};

// ---------------------------------------------------------------- annotations
// An argument taken as any Python object (the body converts and checks it,
// with the errors documented for it) and shown in help() and in the signature
// line pybind11 writes as the types the body accepts: Typed<Tag> is a
// py::object whose pybind11 name is Tag::name (a class's name comes from its
// registration, "swashplate._swashplate.Model"). tests/python/test_stubs.py
// checks that no argument shows `object` and that each is what the stubs say.
template <class Tag>
class Typed : public py::object {
 public:
  using py::object::object;
  Typed() = default;
  Typed(const py::object& o) : py::object(o) {}  // NOLINT: any object is one
  static bool check_(py::handle) { return true; }
};

namespace tags {
using py::detail::const_name;
using py::detail::make_caster;
struct ArrayLike {
  static constexpr auto name = const_name("numpy.typing.ArrayLike");
};
struct ArrayLikeOrNone {
  static constexpr auto name = const_name("numpy.typing.ArrayLike | None");
};
// A path as os.fsdecode takes it (Params.from_file), and a text file's path or None.
struct Path {
  static constexpr auto name = const_name("str | bytes | os.PathLike[str] | os.PathLike[bytes]");
};
struct TextPathOrNone {
  static constexpr auto name = const_name("str | os.PathLike[str] | None");
};
// A class's instance or None.
template <class T>
struct OrNone {
  static constexpr auto name = make_caster<T>::name + const_name(" | None");
};
// {name: standard deviation (a number, or a string with a unit)} or None.
struct TolerancesOrNone {
  static constexpr auto name = const_name("dict[str, float | str] | None");
};
}  // namespace tags

using ArrayLike = Typed<tags::ArrayLike>;
using ArrayLikeOrNone = Typed<tags::ArrayLikeOrNone>;
using PathArg = Typed<tags::Path>;
using TextPathOrNone = Typed<tags::TextPathOrNone>;
template <class T>
using OrNone = Typed<tags::OrNone<T>>;
using TolerancesOrNone = Typed<tags::TolerancesOrNone>;

// A `model=` argument: None (the Table 1 model, built once), a Model, a
// Params (a model built for this call; ParamsError when it fails validate()),
// or a parameter file's path (is_path; read by params_from_file, as
// Params.from_file reads it, for this call).
class ModelArg {
 public:
  explicit ModelArg(const py::object& model);
  const Model<double>& get() const { return held_->model; }
  const Params& params() const { return held_->params; }

 private:
  std::shared_ptr<const PyModel> held_;
};

namespace tags {
// What ModelArg takes (a Model, a Params, a path or None), and Model(...) (a Params, a path or None).
struct ModelLike {
  static constexpr auto name = make_caster<PyModel>::name + const_name(" | ") + make_caster<Params>::name +
                               const_name(" | str | bytes | os.PathLike[str] | os.PathLike[bytes] | None");
};
struct ParamsLike {
  static constexpr auto name =
      make_caster<Params>::name + const_name(" | str | bytes | os.PathLike[str] | os.PathLike[bytes] | None");
};
}  // namespace tags
using ModelLike = Typed<tags::ModelLike>;
using ParamsLike = Typed<tags::ParamsLike>;

// ParamsError for parameters that fail validate(), with .issues.
[[noreturn]] void raise_invalid_params(const Params& p);

// True for what names a file as open() takes it: a str, bytes or any
// os.PathLike (an object with __fspath__).
bool is_path(py::handle obj);

// The parameter file `path` (a str, bytes or os.PathLike: os.fsdecode) read
// as `swash --params FILE` reads it (io/params_file.hpp read_params_file);
// the one reader of Params.from_file, Model(path) and every model= path.
//   - FileNotFoundError when nothing is there; TypeError for another type;
//   - ParamsError listing every problem as "file:line:col: key: message"
//     (ParamsFileError::what(), the CLI's error text), .issues (key, text);
//   - plausibility findings: with strict, a ParamsError as above; without,
//     one swashplate.ParamsWarning each (a UserWarning) whose text is the
//     CLI's warning line after its "swash <command>: warning: " prefix
//     ("file:line:col: key: message"), raised instead when a warnings filter
//     makes it an error.
Params params_from_file(py::handle path, bool strict);
// Parameter-file text read as params_from_file reads a file (Params.from_toml;
// errors and warnings name the file "<string>").
Params params_from_text(const std::string& text, bool strict);

// ParamsError for a parameter file's problems (as params_from_file raises them).
[[noreturn]] void raise_params_file_error(const std::vector<ParamsFileError>& errs);

// closure= "exact" or "paper" (Closure, core/types.hpp: from_string, with an
// InputError naming both); to_string(Closure) is its inverse.
Closure parse_closure(const std::string& c);

// errors="raise" (default): the first failing row raises KinematicsError.
// errors="mask": failing rows are left at zero and a boolean `ok` array is
// returned beside the result.
enum class ErrorMode { raise, mask };
ErrorMode parse_errors(const std::string& e);

// The exception classes, created by register_errors() in _swashplate; another
// extension module (_reference) calls import_errors() to raise the same class.
//   InputError(ValueError): bad input (non-finite numbers, wrong shapes, an
//     unknown option value, a failed Status of exit class `input`);
//   ParamsError(InputError): parameters that describe no mechanism;
//   KinematicsError(ValueError): the mechanism cannot do it (a failed Status
//     of exit class `mechanism`).
// and one warning class:
//   ParamsWarning(UserWarning): a parameter file's plausibility finding.
void register_errors(py::module_& m);
void import_errors();

// Raise swashplate.InputError with a message (code: None).
[[noreturn]] void raise_input(const std::string& message);

// The exception a failed status becomes, not raised (row < 0: a single
// evaluation); raise_status() raises it.
py::object status_exception(Error code, const std::string& message, int index = 0, double amount = 0,
                            py::ssize_t row = -1, const Shape& shape = {});

// Words for a failed status. `inputs` names the inputs in the order of the
// core's 1-based non_finite_input index (e.g. {"h", "alpha", "beta"}).
std::string describe(const Status<double>& s, const std::vector<std::string>& inputs);

// Raise the exception of `s`: KinematicsError or InputError by the code's
// exit class (row < 0: a single evaluation).
[[noreturn]] void raise_status(const Status<double>& s, const std::vector<std::string>& inputs, py::ssize_t row = -1,
                               const Shape& shape = {});

// Raise the exception of a given code (as raise_status) with a message.
[[noreturn]] void raise_error(Error code, const std::string& message, int index = 0, double amount = 0,
                              py::ssize_t row = -1, const Shape& shape = {});

// The analysis layer's Outcome (analysis/outcome.hpp) as the Python
// exception: nothing when ok; with a reason, InputError(why) (code None, as
// the analysis layer's std::invalid_argument became) for a code of the input
// class and the code's exception with the reason as its message otherwise;
// without one, raise_status's.
void check_outcome(const Outcome& o);
// f() (returning an Outcome) without the GIL, checked once it is held again
// (a Python exception needs it).
template <class F>
void run_outcome(F&& f) {
  Outcome o;
  {
    py::gil_scoped_release release;
    o = f();
  }
  check_outcome(o);
}

// ---------------------------------------------------------------- batches
// One argument of a batched call: any array-like whose trailing dimension is
// `width` (0: one number per row).
struct Arg {
  py::handle obj;
  int width;
  const char* name;
};

// Inputs broadcast against each other over their leading dimensions
// (numpy rules) and made C-contiguous doubles.
struct Batch {
  Shape shape;          // the broadcast leading shape ({} for a single evaluation)
  py::ssize_t rows = 1;  // product of shape
  std::vector<Array> in;
  std::vector<int> width;

  const double* row(std::size_t i, py::ssize_t k) const { return in[i].data() + k * (width[i] ? width[i] : 1); }
  // A zero-filled result of shape shape + core.
  Array zeros(std::initializer_list<py::ssize_t> core = {}) const;
};

Batch broadcast(const std::vector<Arg>& args);
inline Batch broadcast(std::initializer_list<Arg> args) { return broadcast(std::vector<Arg>(args)); }

// The two kinds of pitch command (core/types.hpp): three-point (collective,
// az0, az90: blade 1's pitch at azimuth 0 and 90 deg) and first-harmonic
// (collective, lateral, longitudinal cyclic).
enum class CommandKind { three_point, harmonic };

// Commands as three broadcast arguments named `names` (collective, az0, az90
// or collective, lateral, longitudinal), or as `a` alone (the other two None):
//   - a number (a 0-d array): a collective with zero cyclic, as `swash ik
//     --collective` alone: (a, a, a) three-point, (a, 0, 0) harmonic;
//   - an array (..., 3): one command per row, (3,) being one command (not
//     three collectives: give the cyclic arguments for a batch of collectives).
// A harmonic command's missing lateral or longitudinal cyclic is 0; a
// three-point command needs both az0 and az90 (TypeError otherwise).
// command_values reads row k's three numbers.
Batch command_batch(const py::object& a, const py::object& b, const py::object& c,
                    const std::vector<std::string>& names = {"collective", "az0", "az90"},
                    CommandKind kind = CommandKind::three_point);
// command_batch checks every value against the range of a blade pitch
// (io/ranges.def): InputError "collective: 6 rad is beyond +-90 deg ...; did
// you mean degrees?" naming the row of a batch, as the command line does.
std::array<double, 3> command_values(const Batch& b, py::ssize_t k);
// InputError for the first finite value of a three-value batch beyond the range of `q`.
void check_range(const Batch& b, Quantity q, const std::vector<std::string>& names);
inline PitchCommand<double> command_at(const Batch& b, py::ssize_t k) {
  const std::array<double, 3> v = command_values(b, k);
  return {v[0], v[1], v[2]};
}

// Rows of a batch as core values (n: the model's servo count) and back.
inline PlatePose<double> pose_at(const double* p) { return {p[0], p[1], p[2]}; }
inline Vec3<double> vec3_at(const double* p) { return {p[0], p[1], p[2]}; }
inline ServoAngles<double> servo_at(const double* p, int n) {
  ServoAngles<double> a;
  for (int i = 0; i < n; ++i) a.phi[i] = p[i];
  return a;
}
inline void put_pose(double* o, const PlatePose<double>& x) { o[0] = x.h, o[1] = x.alpha, o[2] = x.beta; }
template <class V>
void put_n(double* o, const V& v, int n) {
  for (int i = 0; i < n; ++i) o[i] = v[i];
}

// Input names for the core's non_finite_input index: "what (servo 1)".. "what
// (servo n)", "what (blade 1)"..; join concatenates lists.
std::vector<std::string> per_servo(const std::string& what, int n);
std::vector<std::string> per_blade(const std::string& what, int n);
std::vector<std::string> join(std::initializer_list<std::vector<std::string>> parts);

// Rows that failed under errors="mask" are false.
using Mask = py::array_t<bool>;

// Runs f(k) -> Status<double> for k = 0..rows-1 without the GIL. f must write
// its outputs only when it succeeds. raise: stops at the first failure and
// raises; mask: records it in `ok` and goes on.
template <class F>
void run_rows(const Batch& b, ErrorMode mode, const std::vector<std::string>& inputs, F&& f, Mask* ok = nullptr) {
  std::vector<unsigned char> good(mode == ErrorMode::mask ? std::size_t(b.rows) : 0, 1);
  Status<double> first = Status<double>::success();
  py::ssize_t first_row = -1;
  {
    py::gil_scoped_release release;
    for (py::ssize_t k = 0; k < b.rows; ++k) {
      const Status<double> s = f(k);
      if (s) continue;
      if (mode == ErrorMode::raise) {
        first = s;
        first_row = k;
        break;
      }
      good[std::size_t(k)] = 0;
    }
  }
  if (first_row >= 0) raise_status(first, inputs, b.shape.empty() ? -1 : first_row, b.shape);
  if (mode == ErrorMode::mask && ok) {
    *ok = Mask(b.shape);
    bool* p = ok->mutable_data();
    for (py::ssize_t k = 0; k < b.rows; ++k) p[k] = good[std::size_t(k)] != 0;
  }
}

// The value to return: `result`, or (result, ok) under errors="mask".
// A single evaluation's 0-d array result becomes a Python float (bool for ok).
py::object finish(py::object result, ErrorMode mode, const Mask& ok);

// The set-up every batched function shares, in one place: the model=
// argument, closure= (when it has one) and errors=, parsed in that order;
// the rows' loop (run_rows) with its mask, and the value to return.
class Call {
 public:
  // A function without errors= (one library call, not a batch): raises.
  explicit Call(const py::object& model) : model_(model), mode_(ErrorMode::raise) {}
  Call(const py::object& model, const std::string& errors) : model_(model), mode_(parse_errors(errors)) {}
  Call(const py::object& model, const std::string& closure, const std::string& errors)
      : model_(model), closure_(parse_closure(closure)), mode_(parse_errors(errors)) {}
  const Model<double>& model() const { return model_.get(); }
  const ModelArg& model_arg() const { return model_; }
  Closure closure() const { return closure_; }
  ErrorMode mode() const { return mode_; }
  // run_rows(b, mode, inputs, f) keeping the mask for finish().
  template <class F>
  void rows(const Batch& b, const std::vector<std::string>& inputs, F&& f) {
    run_rows(b, mode_, inputs, std::forward<F>(f), &ok_);
  }
  py::object finish(py::object result) const { return python::finish(std::move(result), mode_, ok_); }
  // One library call f() -> Status<double> without the GIL (an analysis over
  // a whole envelope, not a batch of rows): its std::invalid_argument (an
  // option that makes no sense) raised as InputError, its failure as
  // raise_status raises it, once the GIL is held again.
  template <class F>
  void once(F&& f) const {
    std::string error;
    Status<double> s = Status<double>::success();
    {
      py::gil_scoped_release release;
      try {
        s = f();
      } catch (const std::invalid_argument& e) {
        error = e.what();
      }
    }
    if (!error.empty()) raise_input(error);
    if (!s.ok()) raise_status(s, {});
  }
  // errors="mask": the rows' mask as finish() returns it (a bool for a single evaluation).
  py::object ok() const { return ok_.ndim() == 0 ? py::object(py::bool_(*ok_.data())) : py::object(ok_); }

 private:
  ModelArg model_;
  Closure closure_ = Closure::exact;
  ErrorMode mode_;
  Mask ok_;
};

// A non-finite check for inputs the core does not check itself: `index` is
// the 1-based position reported for p[0] (as the core numbers its inputs).
Status<double> check_finite(const double* p, int n, int index);

// The names of a pose's three inputs, as the core numbers them.
const std::vector<std::string>& pose_inputs();
py::object scalar_or_array(py::object a);

// A view of `base` (shape lead + (..., inner)) selecting `count` consecutive
// items at `offset` of its last axis (count 0: one item, axis dropped; a
// float when nothing is left).
py::object view_last(const Array& base, py::ssize_t offset, py::ssize_t count);

// The shortest text that reads back as v (as Python's repr).
std::string num(double v);

// Shape helpers.
Shape with_core(const Shape& lead, std::initializer_list<py::ssize_t> core);

// ---------------------------------------------------------------- classes
// The first `count` items of a fixed C array of structs (Params::servo with
// Params::servo_count, Scenario::servo with Scenario::driven) seen from Python
// as a list of live references into the owner. Assigning a sequence of
// lo..hi items replaces them and sets the count; the unused slots are reset.
template <class Owner, class Item, std::size_t N>
void def_counted(py::class_<Owner>& cls, const char* name, Item (Owner::*member)[N], int Owner::*count, int lo,
                 int hi, const char* doc) {
  cls.def_property(
      name,
      [member, count](py::object self) {
        Owner& o = self.cast<Owner&>();
        py::list out;
        const int n = std::clamp(o.*count, 0, int(N));
        for (int i = 0; i < n; ++i)
          out.append(py::cast(&(o.*member)[i], py::return_value_policy::reference_internal, self));
        return out;
      },
      [member, count, name, lo, hi](Owner& o, const py::sequence& items) {
        const py::ssize_t n = py::len(items);
        if (n < lo || n > hi)
          raise_input(std::string(name) + " needs " + std::to_string(lo) + " to " + std::to_string(hi) +
                      " items, got " + std::to_string(n));
        Item copy[N];
        for (py::ssize_t i = 0; i < n; ++i) copy[i] = items[i].cast<Item>();
        for (std::size_t i = 0; i < N; ++i) (o.*member)[i] = py::ssize_t(i) < n ? copy[i] : Item{};
        o.*count = int(n);
      },
      doc);
}

// A 3-vector member (Vec3<double>) as a writable numpy view of the owner's
// storage (so p.plate.inertia[1] = 2e-5 edits p), assignable from any
// sequence of 3 numbers.
template <class Owner>
void def_vec3(py::class_<Owner>& cls, const char* name, Vec3<double> Owner::*member, const char* doc) {
  cls.def_property(
      name,
      [member](py::object self) {
        Owner& o = self.cast<Owner&>();
        return py::array_t<double>({py::ssize_t(3)}, {py::ssize_t(sizeof(double))}, (o.*member).data(), self);
      },
      [member, name](Owner& o, const py::object& v) {
        const Array a = Array::ensure(v);
        if (!a || a.ndim() != 1 || a.shape(0) != 3)
          raise_input(std::string(name) + " needs 3 numbers");
        o.*member = Vec3<double>(a.data()[0], a.data()[1], a.data()[2]);
      },
      doc);
}

template <class T>
void def_copy(py::class_<T>& cls) {
  cls.def("copy", [](const T& t) { return T(t); }, "An independent copy.");
  cls.def("__copy__", [](const T& t) { return T(t); });
  cls.def("__deepcopy__", [](const T& t, py::dict) { return T(t); }, py::arg("memo"));
}

}  // namespace swashplate::python

namespace pybind11::detail {
template <class Tag>
struct handle_type_name<swashplate::python::Typed<Tag>> {
  static constexpr auto name = Tag::name;
};
}  // namespace pybind11::detail
