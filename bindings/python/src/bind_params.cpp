// The mechanism description (Params and its parts Plate, Servo, Rotor, Blade,
// mirroring the C++ structs of core/params.hpp field by field), parameter
// files, the templates, validate()/plausibility() and the Model.
#include <pybind11/stl.h>

#include <cerrno>
#include <cmath>
#include <filesystem>

#include "bindings.hpp"
#include "common.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/io/params_file.hpp"
#include "swashplate/io/templates.hpp"
#include "swashplate/io/validate.hpp"

namespace swashplate::python {

namespace {

std::vector<std::pair<std::string, std::string>> messages(const std::vector<ParamMessage>& list) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const ParamMessage& m : list) out.emplace_back(m.key, m.message);
  return out;
}

Vec3<double> vec3_of(const py::object& v, const char* name) {
  const Array a = Array::ensure(v);
  if (!a || a.ndim() != 1 || a.shape(0) != 3) raise_input(std::string(name) + " needs 3 numbers");
  return {a.data()[0], a.data()[1], a.data()[2]};
}

std::string vec_text(const Vec3<double>& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; }

RingYaw parse_ring_yaw(const std::string& y) {
  RingYaw out = RingYaw::relative;
  if (!from_string(y, out))
    raise_input(std::string("ring_yaw must be '") + kRingYawNames[0] + "' or '" + kRingYawNames[1] + "', got '" + y + "'");
  return out;
}
Rotation parse_rotation(const std::string& y) {
  Rotation out = Rotation::ccw;
  if (!from_string(y, out))
    raise_input(std::string("rotation must be '") + kRotationNames[0] + "' or '" + kRotationNames[1] +
                "' (seen from above), got '" + y + "'");
  return out;
}

// A servo's azimuth (rad): that of its plate ball (docs/model.md, eq. 2.1).
double azimuth_of(const ServoDescription<double>& s) {
  Params one{ParamsNoInit{}};
  one.servo[0] = s;
  return servo_azimuth(one, 0);
}

Array servo_column(const Model<double>& m, double ServoModel<double>::*field) {
  Array a(Shape{m.servo_count});
  for (int i = 0; i < m.servo_count; ++i) a.mutable_data()[i] = m.servo[i].*field;
  return a;
}

const char* const kVecDoc = " (m; a writable view: p.x[1] = v edits p)";

// The Python class Plate (PlateDescription).
void bind_plate_class(py::module_& m) {
  using py::arg;
  const py::tuple zero3 = py::make_tuple(0.0, 0.0, 0.0);
  py::class_<PlateDescription<double>> plate(
      m, "Plate", "The non-rotating plate (core/params.hpp PlateDescription): its height, guide and mass data.");
  plate
      .def(py::init([](double height, double guide_azimuth, double mass, const ArrayLike& inertia) {
             return PlateDescription<double>{height, guide_azimuth, mass, vec3_of(inertia, "inertia")};
           }),
           py::kw_only(), arg("height") = 0.0, arg("guide_azimuth") = 0.0, arg("mass") = 0.0,
           arg("inertia") = zero3)
      .def_readwrite("height", &PlateDescription<double>::height, "H: plate centre above the origin at the design pose (m)")
      .def_readwrite("guide_azimuth", &PlateDescription<double>::guide_azimuth,
                     "psi_g: azimuth of the anti-rotation guide (rad)")
      .def_readwrite("mass", &PlateDescription<double>::mass, "kg, at O'");
  def_vec3(plate, "inertia", &PlateDescription<double>::inertia,
           "principal moments about O' in the plate frame (kg m^2; a writable view)");
  plate.def("__repr__", [](const PlateDescription<double>& p) {
    return "Plate(height=" + num(p.height) + ", guide_azimuth=" + num(p.guide_azimuth) + ", mass=" + num(p.mass) +
           ", inertia=" + vec_text(p.inertia) + ")";
  });
  def_copy(plate);
}

// The Python class Servo (ServoDescription).
void bind_servo_class(py::module_& m) {
  using py::arg;
  using Sv = ServoDescription<double>;
  const py::tuple zero3 = py::make_tuple(0.0, 0.0, 0.0);
  py::class_<Sv> servo(m, "Servo",
                       "One servo (core/params.hpp ServoDescription): its arm's ball is\n"
                       "C(phi) = pivot + Rot(axis, phi) arm; phi > 0 turns right-handed about `axis`.");
  servo
      .def(py::init([](const ArrayLike& pivot, const ArrayLike& axis, const ArrayLike& arm_, const ArrayLike& ball,
                       double rod, double travel_min, double travel_max, double mass, const ArrayLike& com,
                       double inertia, double rod_mass) {
             return Sv{vec3_of(pivot, "pivot"), vec3_of(axis, "axis"), vec3_of(arm_, "arm"), vec3_of(ball, "ball"),
                       rod, travel_min, travel_max, mass, vec3_of(com, "com"), inertia, rod_mass};
           }),
           py::kw_only(), arg("pivot") = zero3, arg("axis") = zero3, arg("arm") = zero3, arg("ball") = zero3,
           arg("rod") = 0.0, arg("travel_min") = 0.0, arg("travel_max") = 0.0, arg("mass") = 0.0,
           arg("com") = zero3, arg("inertia") = 0.0, arg("rod_mass") = 0.0);
  def_vec3(servo, "pivot", &Sv::pivot, (std::string("A_i: a point on the output axis") + kVecDoc).c_str());
  def_vec3(servo, "axis", &Sv::axis, "a_i: unit vector of the output axis (a writable view)");
  def_vec3(servo, "arm", &Sv::arm, (std::string("c_i: from A_i to the arm's ball at phi = 0") + kVecDoc).c_str());
  def_vec3(servo, "ball", &Sv::ball,
           (std::string("B_i^p: the plate's ball in the plate frame, from O'") + kVecDoc).c_str());
  servo.def_readwrite("rod", &Sv::rod, "l_i: pushrod length (m)")
      .def_readwrite("travel_min", &Sv::travel_min, "rad")
      .def_readwrite("travel_max", &Sv::travel_max, "rad; the travel must contain phi_ref strictly")
      .def_readwrite("mass", &Sv::mass, "arm mass (kg)");
  def_vec3(servo, "com", &Sv::com, (std::string("the arm's centre of mass from A_i at phi = 0") + kVecDoc).c_str());
  servo.def_readwrite("inertia", &Sv::inertia, "arm moment of inertia about its CoM, parallel to the axis (kg m^2)")
      .def_readwrite("rod_mass", &Sv::rod_mass, "pushrod mass, a uniform slender bar (kg)")
      .def_property_readonly("azimuth", &azimuth_of, "the servo's azimuth, that of its plate ball: atan2(-B_z, B_x) (rad)")
      .def("__repr__", [](const Sv& s) {
        return "Servo(pivot=" + vec_text(s.pivot) + ", axis=" + vec_text(s.axis) + ", arm=" + vec_text(s.arm) +
               ", ball=" + vec_text(s.ball) + ", rod=" + num(s.rod) + ", travel_min=" + num(s.travel_min) +
               ", travel_max=" + num(s.travel_max) + ", mass=" + num(s.mass) + ", com=" + vec_text(s.com) +
               ", inertia=" + num(s.inertia) + ", rod_mass=" + num(s.rod_mass) + ")";
      });
  def_copy(servo);

}

// The Python class Blade (BladeDescription).
void bind_blade_class(py::module_& m) {
  using py::arg;
  using Bd = BladeDescription<double>;
  const py::tuple zero3 = py::make_tuple(0.0, 0.0, 0.0);
  py::class_<Bd> blade(m, "Blade",
                       "Blade 1 at theta_t = 0, theta_b = 0 (core/params.hpp BladeDescription); blade k is it\n"
                       "turned by 2 pi (k - 1) / n_b about +Y0.");
  blade.def(py::init([](const ArrayLike& feathering_axis, const ArrayLike& horn, const ArrayLike& ring_ball,
                        double link, double link_mass, double grip_mass, const ArrayLike& grip_com,
                        const ArrayLike& grip_inertia, double blade_mass, const ArrayLike& blade_com,
                        const ArrayLike& blade_inertia) {
              return Bd{vec3_of(feathering_axis, "feathering_axis"), vec3_of(horn, "horn"),
                        vec3_of(ring_ball, "ring_ball"), link, link_mass, grip_mass, vec3_of(grip_com, "grip_com"),
                        vec3_of(grip_inertia, "grip_inertia"), blade_mass, vec3_of(blade_com, "blade_com"),
                        vec3_of(blade_inertia, "blade_inertia")};
            }),
            py::kw_only(), arg("feathering_axis") = zero3, arg("horn") = zero3, arg("ring_ball") = zero3,
            arg("link") = 0.0, arg("link_mass") = 0.0, arg("grip_mass") = 0.0, arg("grip_com") = zero3,
            arg("grip_inertia") = zero3, arg("blade_mass") = 0.0, arg("blade_com") = zero3,
            arg("blade_inertia") = zero3);
  def_vec3(blade, "feathering_axis", &Bd::feathering_axis, "u: unit, through the hub centre Q (a writable view)");
  def_vec3(blade, "horn", &Bd::horn, (std::string("E^0 - Q: the pitch horn's ball") + kVecDoc).c_str());
  def_vec3(blade, "ring_ball", &Bd::ring_ball,
           (std::string("D^R: the ring's ball in the ring frame, from O'") + kVecDoc).c_str());
  blade.def_readwrite("link", &Bd::link, "l_R: pitch link length (m)")
      .def_readwrite("link_mass", &Bd::link_mass, "each pitch link, a uniform slender bar (kg)")
      .def_readwrite("grip_mass", &Bd::grip_mass, "kg");
  def_vec3(blade, "grip_com", &Bd::grip_com, (std::string("in the grip frame, from Q") + kVecDoc).c_str());
  def_vec3(blade, "grip_inertia", &Bd::grip_inertia, "principal moments about the CoM, grip frame (kg m^2)");
  blade.def_readwrite("blade_mass", &Bd::blade_mass, "kg");
  def_vec3(blade, "blade_com", &Bd::blade_com, (std::string("in the grip frame, from Q") + kVecDoc).c_str());
  def_vec3(blade, "blade_inertia", &Bd::blade_inertia, "principal moments about the CoM, grip frame (kg m^2)");
  blade.def("__repr__", [](const Bd& b) {
    return "Blade(feathering_axis=" + vec_text(b.feathering_axis) + ", horn=" + vec_text(b.horn) +
           ", ring_ball=" + vec_text(b.ring_ball) + ", link=" + num(b.link) + ", link_mass=" + num(b.link_mass) +
           ", grip_mass=" + num(b.grip_mass) + ", grip_com=" + vec_text(b.grip_com) +
           ", grip_inertia=" + vec_text(b.grip_inertia) + ", blade_mass=" + num(b.blade_mass) +
           ", blade_com=" + vec_text(b.blade_com) + ", blade_inertia=" + vec_text(b.blade_inertia) + ")";
  });
  def_copy(blade);

}

// The Python class Rotor (RotorDescription).
void bind_rotor_class(py::module_& m) {
  using py::arg;
  using Rd = RotorDescription<double>;
  using Bd = BladeDescription<double>;
  const py::tuple zero3 = py::make_tuple(0.0, 0.0, 0.0);
  py::class_<Rd> rotor(m, "Rotor",
                       "The rotating side (core/params.hpp RotorDescription): n_b equally spaced blades, the hub,\n"
                       "the ring's yaw ('relative': turned by theta_t with the plate; 'driver': a driver pin\n"
                       "at driver_azimuth) and the ring's mass data.");
  rotor
      .def(py::init([](int blades, double hub_height, const std::string& ring_yaw, double driver_azimuth,
                       double ring_mass, const ArrayLike& ring_inertia, const OrNone<Bd>& blade_,
                       const std::string& rotation) {
             Rd r;
             r.rotation = parse_rotation(rotation);
             r.blades = blades, r.hub_height = hub_height, r.ring_yaw = parse_ring_yaw(ring_yaw);
             r.driver_azimuth = driver_azimuth, r.ring_mass = ring_mass;
             r.ring_inertia = vec3_of(ring_inertia, "ring_inertia");
             if (!blade_.is_none()) r.blade = blade_.cast<Bd>();
             return r;
           }),
           py::kw_only(), arg("blades") = 0, arg("hub_height") = 0.0, arg("ring_yaw") = to_string(RingYaw::relative),
           arg("driver_azimuth") = 0.0, arg("ring_mass") = 0.0, arg("ring_inertia") = zero3,
           arg("blade") = py::none(), arg("rotation") = to_string(Rotation::ccw))
      .def_readwrite("blades", &Rd::blades, "n_b, 1 to 8")
      .def_readwrite("hub_height", &Rd::hub_height, "H_R: hub centre Q above O' at the design pose (m)")
      .def_property(
          "ring_yaw", [](const Rd& r) { return std::string(to_string(r.ring_yaw)); },
          [](Rd& r, const std::string& y) { r.ring_yaw = parse_ring_yaw(y); },
          "'relative' (R_R = R_NR Ry(theta_t), the paper's eq. 23) or 'driver' (a driver pin at driver_azimuth)")
      .def_readwrite("driver_azimuth", &Rd::driver_azimuth,
                     "psi_d (rad, counter-clockwise from the nose seen from above, at theta_t = 0), with "
                     "ring_yaw = 'driver'")
      .def_property(
          "rotation", [](const Rd& r) { return std::string(to_string(r.rotation)); },
          [](Rd& r, const std::string& y) { r.rotation = parse_rotation(y); },
          "'ccw' or 'cw' seen from above: blade 1 extends along +u (ccw) or -u (cw); theta_b > 0 is leading "
          "edge up for both")
      .def_readwrite("ring_mass", &Rd::ring_mass, "kg");
  def_vec3(rotor, "ring_inertia", &Rd::ring_inertia, "principal moments about O' in the ring frame (kg m^2)");
  rotor.def_readwrite("blade", &Rd::blade, "blade 1's description (a live reference)")
      .def("__repr__", [](py::object self) {
        const Rd& r = self.cast<const Rd&>();
        return "Rotor(blades=" + std::to_string(r.blades) + ", hub_height=" + num(r.hub_height) + ", ring_yaw='" +
               to_string(r.ring_yaw) + "', driver_azimuth=" + num(r.driver_azimuth) + ", rotation='" +
               to_string(r.rotation) + "'" +
               ", ring_mass=" + num(r.ring_mass) + ", ring_inertia=" + vec_text(r.ring_inertia) +
               ", blade=" + std::string(py::repr(self.attr("blade"))) + ")";
      });
  def_copy(rotor);
}

void bind_parts(py::module_& m) {
  bind_plate_class(m);
  bind_servo_class(m);
  bind_blade_class(m);
  bind_rotor_class(m);
}

std::string params_summary(const Params& p) {
  std::string s = std::to_string(p.servo_count) + " servos at";
  for (int i = 0; i < p.servo_count && i < kMaxServos; ++i)
    s += (i ? ", " : " ") + num(std::round(servo_azimuth(p, i) / kDeg * 100) / 100 + 0.0);
  return s + " deg, " + std::to_string(p.rotor.blades) + " blades, " + to_string(p.rotor.ring_yaw) + " ring" +
         (p.has_mass_data ? "" : ", no mass data");
}

// The Python class Params (core/params.hpp BasicParams<double>).
void bind_params_class(py::module_& m) {
  using py::arg;
  py::class_<Params> params(m, "Params",
                            "A mechanism description in SI (core/params.hpp, docs/model.md section 2): gravity,\n"
                            "the plate, 3 or 4 servos and the rotor. Params() is Table 1 of the paper, as\n"
                            "Params.table1(); Params.template(name) is a named template (swashplate.templates()).");
  params.def(py::init<>())
      .def_static("table1", &Params::table1, "Table 1 of the paper in SI.")
      .def_static(
          "template",
          [](const std::string& name) {
            Params p;
            if (mechanism_template(name, p)) return p;
            std::string names;
            for (const MechanismTemplate& t : mechanism_templates()) names += (names.empty() ? "" : ", ") + std::string(t.name);
            raise_input("no mechanism template '" + name + "' (templates: " + names + ")");
          },
          arg("name"), "The template `name` (swashplate.templates() lists them); InputError for another name.")
      .def_readwrite("gravity", &Params::gravity, "m/s^2, along -Y0")
      .def_readwrite("plate", &Params::plate, "the plate (a live reference)");
  def_counted(params, "servos", &Params::servo, &Params::servo_count, 3, kMaxServos,
              "the 3 or 4 servos, servo 1 first (a list of live references; assign a sequence of 3 or 4\n"
              "Servo to replace them and set servo_count)");
  params.def_property_readonly("servo_count", [](const Params& p) { return p.servo_count; }, "n = len(servos)")
      .def_readwrite("rotor", &Params::rotor, "the rotor (a live reference)")
      .def_readwrite("has_mass_data", &Params::has_mass_data,
                     "False for a kinematics-only description (the dynamics refuse it)")
      .def("validate", [](const Params& p) { return messages(validate(p)); },
           "Every problem found, as (key, message) pairs, e.g. ('servo[2].rod', 'servo 2: the pushrod is\n"
           "too short by 1.3 mm to reach at the design pose'); empty when the mechanism exists.")
      .def("plausibility", [](const Params& p) { return messages(plausibility(p)); },
           "Values no 250-800 class helicopter has (a length above 1 m, a mass above 10 kg, ...), as\n"
           "(key, message) pairs: warnings, mostly millimetres or grams typed as SI.")
      .def_static(
          "from_file",
          [](const PathArg& file, bool strict) { return params_from_file(file, strict); },
          arg("path"), py::kw_only(), arg("strict") = false,
          "Read a TOML parameter file (docs/params.md), the file `swash --params FILE` takes. The\n"
          "mass data may be left out as a whole (has_mass_data is then False). strict=True also\n"
          "refuses the plausibility warnings (swash --strict); without it each is a\n"
          "swashplate.ParamsWarning with swash's warning text. path: a str or any os.PathLike.\n"
          "Raises FileNotFoundError for a missing file, ParamsError naming file:line:column: key.\n"
          "Every model= argument and Model(path) read a path this way.")
      .def_static(
          "from_toml",
          [](const std::string& text, bool strict) {
            return params_from_text(text, strict);
          },
          arg("text"), py::kw_only(), arg("strict") = false, "Parse parameter-file text (see from_file).")
      .def(
          "to_toml", [](const Params& p, bool comments, const std::string& header) {
            return params_to_toml(p, comments, header);
          },
          arg("comments") = true, arg("header") = "",
          "The description as a TOML file that from_toml reads back bit for bit (swash params); with\n"
          "comments every key carries its unit and meaning; header: comment lines written first.")
      .def(
          "measured",
          [](const Params& p) {
            MeasuredParams m;
            MeasuredError e;
            if (!measure(p, m, e)) raise_input(e.key + ": " + e.message);
            py::list servos;
            for (int i = 0; i < p.servo_count && i < kMaxServos; ++i) {
              const MeasuredServo& v = m.servo[i];
              py::dict d;
              d["axis_azimuth"] = v.axis_azimuth, d["axis_distance"] = v.axis_distance;
              d["axis_height"] = v.axis_height;
              d["axis_orientation"] = v.orientation == AxisOrientation::tangential ? "tangential"
                                      : v.orientation == AxisOrientation::radial   ? "radial"
                                                                                   : "angle";
              d["axis_angle"] = v.axis_angle;
              d["arm_length"] = v.arm_length, d["arm_angle"] = v.arm_angle, d["arm_com"] = v.arm_com;
              d["ball_radius"] = v.ball_radius, d["ball_azimuth"] = v.ball_azimuth, d["ball_height"] = v.ball_height;
              d["rod"] = v.rod, d["travel"] = py::make_tuple(v.travel_min, v.travel_max);
              servos.append(d);
            }
            const MeasuredBlade& b = m.blade;
            py::dict blade;
            blade["azimuth"] = b.azimuth, blade["horn_length"] = b.horn_length;
            blade["horn_side"] = b.horn_side == HornSide::trailing ? "trailing" : "leading";
            blade["horn_offset"] = b.horn_offset, blade["horn_height"] = b.horn_height;
            blade["ring_ball_radius"] = b.ring_ball_radius, blade["ring_ball_azimuth"] = b.ring_ball_azimuth;
            blade["ring_ball_height"] = b.ring_ball_height, blade["link"] = p.rotor.blade.link;
            py::dict d;
            d["servos"] = servos;
            d["blade"] = blade;
            return d;
          },
          "The description in the measured form (docs/params.md, io/measured.hpp): {'servos': [one dict\n"
          "per servo: axis_azimuth, axis_distance, axis_height, axis_orientation ('tangential', 'radial'\n"
          "or 'angle' with axis_angle), arm_length, arm_angle, arm_com, ball_radius, ball_azimuth,\n"
          "ball_height, rod, travel], 'blade': {azimuth, horn_length, horn_side, horn_offset, horn_height,\n"
          "ring_ball_radius, ring_ball_azimuth, ring_ball_height, link}}; SI units, azimuths\n"
          "counter-clockwise from the nose seen from above. InputError naming the vector where it has none.")
      .def("__repr__", [](const Params& p) {
        return "<swashplate.Params " + params_summary(p) + (validate(p).empty() ? "" : ", INVALID") + ">";
      });
  def_copy(params);
}

// The Python class Model (core/model.hpp Model<double>, with the Params it was built from)
// and the parameter functions beside it.
void bind_model_class(py::module_& m) {
  using py::arg;
  m.def(
      "templates",
      []() {
        py::list out;
        for (const MechanismTemplate& t : mechanism_templates()) {
          py::dict d;
          d["name"] = std::string(t.name);
          d["summary"] = std::string(t.summary);
          d["stack_names"] = std::string(t.stack_names);
          out.append(d);
        }
        return out;
      },
      "The named mechanism templates (docs/params.md), table1 first: a list of dicts with 'name',\n"
      "'summary' (class, layout, arms, rotor) and 'stack_names' (how ArduPilot, PX4 and\n"
      "Rotorflight name the layout). Params.template(name) builds one.");

  py::class_<PyModel, std::shared_ptr<PyModel>>(m, "Model",
                                                "The constant model built from Params (Table 1 when None) or from the\n"
                                                "parameter file at a path (read as Params.from_file reads it). Raises\n"
                                                "swashplate.ParamsError when the parameters fail validate().")
      .def(py::init([](const ParamsLike& p) {
             auto pm = std::make_shared<PyModel>(p.is_none() ? Params::table1()
                                                 : is_path(p) ? params_from_file(p, false)
                                                              : p.cast<Params>());
             if (!pm->model.valid) raise_invalid_params(pm->params);
             return pm;
           }),
           arg("params") = py::none())
      .def_property_readonly("params", [](const PyModel& pm) { return pm.params; },
                             "A copy of the parameters the model was built from.")
      .def_property_readonly("servo_count", [](const PyModel& pm) { return pm.model.servo_count; },
                             "n: servo angles, servo torques and Jacobian rows have n entries")
      .def_property_readonly("blades", [](const PyModel& pm) { return pm.model.rotor.blades; },
                             "n_b: blade pitches and blade moments have n_b entries")
      .def_property_readonly("phi_ref", [](const PyModel& pm) { return servo_column(pm.model, &ServoModel<double>::phi_ref); },
                             "the servo angles at the design pose h = alpha = beta = 0 (n,), rad")
      .def_property_readonly("servo_min", [](const PyModel& pm) { return servo_column(pm.model, &ServoModel<double>::travel_min); },
                             "travel_min of each servo (n,), rad")
      .def_property_readonly("servo_max", [](const PyModel& pm) { return servo_column(pm.model, &ServoModel<double>::travel_max); },
                             "travel_max of each servo (n,), rad")
      .def_property_readonly("gravity", [](const PyModel& pm) { return pm.model.gravity; }, "m/s^2")
      .def_property_readonly("has_mass_data", [](const PyModel& pm) { return pm.model.has_mass_data; },
                             "False: a kinematics-only model (the dynamics raise InputError no_mass_data)")
      .def_property_readonly(
          "closures",
          [](const PyModel& pm) {
            return pm.model.rotor.paper_topology ? py::make_tuple(to_string(Closure::exact), to_string(Closure::paper))
                                               : py::make_tuple(to_string(Closure::exact));
          },
          "The closures this rotor takes: ('exact', 'paper') for the paper's rotor topology, else ('exact',)")
      .def("__repr__", [](const PyModel& pm) { return "<swashplate.Model " + params_summary(pm.params) + ">"; });
}

}  // namespace

void bind_params(py::module_& m) {
  register_errors(m);
  bind_parts(m);
  bind_params_class(m);
  bind_model_class(m);
}

}  // namespace swashplate::python
