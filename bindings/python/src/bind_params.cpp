// Params (mirroring the C++ struct field by field), Model, validate().
#include <pybind11/stl.h>

#include <cerrno>
#include <cstdio>
#include <filesystem>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/io/params_file.hpp"

namespace swashplate::python {

namespace {

// ParamsError for a parameter file: .issues are (key, message) pairs, the
// message lists every problem as file:line:col: key: message.
[[noreturn]] void raise_params_file_error(const std::vector<ParamsFileError>& errs) {
  std::string msg = "invalid parameter file:";
  py::list list;
  for (const ParamsFileError& e : errs) {
    msg += "\n  " + e.what();
    list.append(py::make_tuple(e.key, e.what()));
  }
  py::object cls = py::module_::import("swashplate._swashplate").attr("ParamsError");
  py::object ex = cls(msg);
  ex.attr("issues") = list;
  PyErr_SetObject(cls.ptr(), ex.ptr());
  throw py::error_already_set();
}

}  // namespace


namespace {

py::array_t<double> points(const Vec3<double> (&p)[3]) {
  py::array_t<double> a({3, 3});
  auto w = a.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) w(i, k) = p[i][k];
  return a;
}

py::array_t<double> triple(const double (&v)[3]) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_data()[i] = v[i];
  return a;
}

}  // namespace

void bind_params(py::module_& m) {
  register_errors(m);

  py::class_<Geometry> geometry(m, "Geometry", "Lengths of MODEL.md in metres (Table 1 by default).");
  geometry.def(py::init<>())
      .def_readwrite("L", &Geometry::L, "rocker length |A_i C_i| (m)")
      .def_readwrite("r", &Geometry::r, "plate radius to the lower balls B_i (m)")
      .def_readwrite("H", &Geometry::H, "reference plate height above the platform (m)")
      .def_readwrite("l_BC", &Geometry::l_BC, "lower rod length |B_i C_i| (m)")
      .def_readwrite("H_R", &Geometry::H_R, "hub centre Q above the reference plate centre (m)")
      .def_readwrite("L_R", &Geometry::L_R, "pitch-horn radius |Q E_i| (m)")
      .def_readwrite("r_R", &Geometry::r_R, "ring radius to the upper balls D_i (m)")
      .def_readwrite("l_ED", &Geometry::l_ED, "upper rod length |E_i D_i| (m)")
      .def("__repr__", [](const Geometry& g) {
        return "Geometry(L=" + num(g.L) + ", r=" + num(g.r) + ", H=" + num(g.H) + ", l_BC=" + num(g.l_BC) +
               ", H_R=" + num(g.H_R) + ", L_R=" + num(g.L_R) + ", r_R=" + num(g.r_R) + ", l_ED=" + num(g.l_ED) + ")";
      });
  def_copy(geometry);

  py::class_<Inertia> inertia(m, "Inertia", "Principal moments about the centre of mass, body frame (kg m^2).");
  inertia.def(py::init<>())
      .def(py::init([](double xx, double yy, double zz) { return Inertia{xx, yy, zz}; }), py::arg("xx"),
           py::arg("yy"), py::arg("zz"))
      .def_readwrite("xx", &Inertia::xx)
      .def_readwrite("yy", &Inertia::yy)
      .def_readwrite("zz", &Inertia::zz)
      .def("__repr__", [](const Inertia& I) {
        return "Inertia(xx=" + num(I.xx) + ", yy=" + num(I.yy) + ", zz=" + num(I.zz) + ")";
      });
  def_copy(inertia);

  py::class_<RockerMass> rocker(m, "RockerMass", "One rocker (input lever): Table 1 mass and CoM distance.");
  rocker.def(py::init<>())
      .def(py::init([](double mass, double com, double inertia_z) { return RockerMass{mass, com, inertia_z}; }),
           py::arg("mass"), py::arg("com"), py::arg("inertia_z"))
      .def_readwrite("mass", &RockerMass::mass, "kg")
      .def_readwrite("com", &RockerMass::com, "CoM distance c_i from the pivot A_i along the rocker (m)")
      .def_readwrite("inertia_z", &RockerMass::inertia_z, "about the CoM, parallel to the rocker axis (kg m^2)")
      .def("__repr__", [](const RockerMass& r) {
        return "RockerMass(mass=" + num(r.mass) + ", com=" + num(r.com) + ", inertia_z=" + num(r.inertia_z) + ")";
      });
  def_copy(rocker);

  py::class_<MassData> mass(m, "MassData", "Mass data of MODEL.md (Table 1 in SI by default).");
  mass.def(py::init<>());
  def_array(mass, "rocker", &MassData::rocker, "the three rockers (a list of live references)");
  mass.def_readwrite("plate_mass", &MassData::plate_mass, "kg")
      .def_readwrite("plate_inertia", &MassData::plate_inertia, "in R_NR (kg m^2)")
      .def_readwrite("ring_mass", &MassData::ring_mass, "kg")
      .def_readwrite("ring_inertia", &MassData::ring_inertia, "in R_R (kg m^2)")
      .def_readwrite("grip_mass", &MassData::grip_mass, "each blade grip (kg)")
      .def_readwrite("grip_com_x", &MassData::grip_com_x, "c_bx in R_bi (m)")
      .def_readwrite("grip_com_z", &MassData::grip_com_z, "c_bz in R_bi (m)")
      .def_readwrite("grip_inertia", &MassData::grip_inertia, "in R_bi (kg m^2)")
      .def_readwrite("blade_mass", &MassData::blade_mass, "not in Table 1 (kg)")
      .def_readwrite("blade_com_z", &MassData::blade_com_z, "c_b, not in Table 1 (m)")
      .def_readwrite("blade_inertia", &MassData::blade_inertia, "in R_bi (kg m^2)")
      .def_readwrite("lower_rod_mass", &MassData::lower_rod_mass, "each of B_iC_i, uniform slender bar (kg)")
      .def_readwrite("upper_rod_mass", &MassData::upper_rod_mass, "each of D_iE_i, uniform slender bar (kg)");
  def_copy(mass);

  py::class_<ServoRange> servo(m, "ServoRange", "Travel of one servo (rocker angle phi_i), rad.");
  servo.def(py::init<>())
      .def(py::init([](double lo, double hi) { return ServoRange{lo, hi}; }), py::arg("min"), py::arg("max"))
      .def_readwrite("min", &ServoRange::min, "rad")
      .def_readwrite("max", &ServoRange::max, "rad")
      .def("__repr__", [](const ServoRange& s) { return "ServoRange(min=" + num(s.min) + ", max=" + num(s.max) + ")"; });
  def_copy(servo);

  py::class_<Params> params(m, "Params",
                            "Mechanism parameters (geometry, mass data, servo travel, gravity) in SI.\n"
                            "Params() is Table 1 of the paper, as Params.table1().");
  params.def(py::init<>())
      .def_static("table1", &Params::table1, "Table 1 of the paper in SI.")
      .def_readwrite("geometry", &Params::geometry)
      .def_readwrite("mass", &Params::mass);
  def_array(params, "servo", &Params::servo, "travel of the three servos (a list of live references)");
  params.def_readwrite("gravity", &Params::gravity, "m/s^2, along -Y0")
      .def(
          "validate",
          [](const Params& p) {
            std::vector<std::pair<std::string, std::string>> out;
            for (const ParamIssue& i : validate(p)) out.emplace_back(i.field, i.message);
            return out;
          },
          "Every problem found, as (field, message) pairs; empty when the mechanism exists.")
      .def_static(
          "from_file",
          [](const py::object& file, bool allow_missing) {
            // str, bytes or any os.PathLike, as open() takes
            const std::string path = py::str(py::module_::import("os").attr("fsdecode")(file));
            std::error_code ec;
            if (!std::filesystem::exists(path, ec)) {
              py::object e = py::reinterpret_borrow<py::object>(PyExc_FileNotFoundError)(
                  ENOENT, "no such parameter file", path);
              PyErr_SetObject(PyExc_FileNotFoundError, e.ptr());
              throw py::error_already_set();
            }
            Params p;
            std::vector<ParamsFileError> errs;
            if (!read_params_file(path, p, errs, ParamsReadOptions{allow_missing})) raise_params_file_error(errs);
            return p;
          },
          py::arg("path"), py::arg("allow_missing") = false,
          "Read a TOML parameter file (docs/params.md), the file `swash --params FILE` takes.\n"
          "Strict by default: a missing key is an error; allow_missing=True keeps Table 1 for\n"
          "the keys the file leaves out. path: a str or any os.PathLike. Raises\n"
          "FileNotFoundError for a missing file, ParamsError naming file:line:column: key.")
      .def_static(
          "from_toml",
          [](const std::string& text, bool allow_missing) {
            Params p;
            std::vector<ParamsFileError> errs;
            if (!parse_params(text, "<string>", p, errs, ParamsReadOptions{allow_missing})) raise_params_file_error(errs);
            return p;
          },
          py::arg("text"), py::arg("allow_missing") = false, "Parse parameter-file text (see from_file).")
      .def(
          "to_toml", [](const Params& p, bool comments) { return params_to_toml(p, comments); },
          py::arg("comments") = true,
          "The parameters as a TOML file that from_file reads back bit for bit (swash params --default).")
      .def("__repr__", [](const Params& p) {
        return "<swashplate.Params L=" + num(p.geometry.L) + " m, r=" + num(p.geometry.r) +
               " m, H=" + num(p.geometry.H) + " m, plate " + num(p.mass.plate_mass) + " kg" +
               (validate(p).empty() ? "" : ", INVALID") + ">";
      });
  def_copy(params);

  py::class_<PyModel, std::shared_ptr<PyModel>>(m, "Model",
                      "The constant model built from Params (Table 1 when None). Raises\n"
                      "swashplate.ParamsError when the parameters fail validate().")
      .def(py::init([](const py::object& p) {
             auto pm = std::make_shared<PyModel>(p.is_none() ? Params::table1() : p.cast<Params>());
             if (!pm->model.valid) raise_invalid_params(pm->params);  // Model<double> ran validate()
             return pm;
           }),
           py::arg("params") = py::none())
      .def_property_readonly("params", [](const PyModel& pm) { return pm.params; },
                             "A copy of the parameters the model was built from.")
      .def_property_readonly("L", [](const PyModel& pm) { return pm.model.L; })
      .def_property_readonly("r", [](const PyModel& pm) { return pm.model.r; })
      .def_property_readonly("H", [](const PyModel& pm) { return pm.model.H; })
      .def_property_readonly("l_BC", [](const PyModel& pm) { return pm.model.l_BC; })
      .def_property_readonly("H_R", [](const PyModel& pm) { return pm.model.H_R; })
      .def_property_readonly("L_R", [](const PyModel& pm) { return pm.model.L_R; })
      .def_property_readonly("r_R", [](const PyModel& pm) { return pm.model.r_R; })
      .def_property_readonly("l_ED", [](const PyModel& pm) { return pm.model.l_ED; })
      .def_property_readonly("gravity", [](const PyModel& pm) { return pm.model.gravity; })
      .def_property_readonly("pivots", [](const PyModel& pm) { return points(pm.model.A); },
                             "Rocker pivots A_1..3 in {0}, rows (m).")
      .def_property_readonly("plate_balls", [](const PyModel& pm) { return points(pm.model.B_plate); },
                             "Lower balls B_1..3 in the plate frame, rows (m).")
      .def_property_readonly("servo_min", [](const PyModel& pm) { return triple(pm.model.servo_min); }, "rad")
      .def_property_readonly("servo_max", [](const PyModel& pm) { return triple(pm.model.servo_max); }, "rad")
      .def("__repr__", [](const PyModel& pm) {
        return "<swashplate.Model L=" + num(pm.model.L) + " m, r=" + num(pm.model.r) + " m, H=" + num(pm.model.H) +
               " m>";
      });

}

}  // namespace swashplate::python
