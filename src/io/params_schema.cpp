// The key table of parameter files. Meanings follow MODEL.md's wording.
#include "swashplate/io/params_schema.hpp"

namespace swashplate {
namespace {

// Accessors as captureless lambdas (they decay to the function pointer of
// ParamKey::ref). An array key picks its element by index.
#define SP_SCALAR(expr) [](Params& p, int) -> double& { return p.expr; }
#define SP_INERTIA(expr) \
  [](Params& p, int k) -> double& { return k == 0 ? p.expr.xx : k == 1 ? p.expr.yy : p.expr.zz; }

#define SP_ROCKER(i)                                                                                \
  ParamKey{"mass.rocker" #i, "mass", 1, "kg", "mass of rocker " #i, "mass.rocker" #i ".mass",       \
           SP_SCALAR(mass.rocker[i - 1].mass)},                                                    \
      ParamKey{"mass.rocker" #i, "com", 1, "m",                                                     \
               "c_" #i ": centre of mass distance from the pivot A_" #i " along the rocker",        \
               "mass.rocker" #i ".com", SP_SCALAR(mass.rocker[i - 1].com)},                         \
      ParamKey{"mass.rocker" #i, "inertia_z", 1, "kg m^2",                                          \
               "I_z about the centre of mass, parallel to the rocker axis (not in Table 1: m L^2/12)", \
               "mass.rocker" #i ".inertia_z", SP_SCALAR(mass.rocker[i - 1].inertia_z)}

#define SP_SERVO(i)                                                                               \
  ParamKey{"servo" #i, "min", 1, "rad", "lower end of the travel of phi_" #i, "servo" #i ".min",  \
           SP_SCALAR(servo[i - 1].min)},                                                          \
      ParamKey{"servo" #i, "max", 1, "rad", "upper end of the travel of phi_" #i, "servo" #i ".max", \
               SP_SCALAR(servo[i - 1].max)}

const ParamKey kKeys[] = {
    {"", "gravity", 1, "m/s^2", "gravitational acceleration, along -Y0", "gravity", SP_SCALAR(gravity)},

    {"geometry", "L", 1, "m", "rocker length |A_i C_i|", "geometry.L", SP_SCALAR(geometry.L)},
    {"geometry", "r", 1, "m", "plate radius to the lower balls B_i", "geometry.r", SP_SCALAR(geometry.r)},
    {"geometry", "H", 1, "m", "reference plate height above the platform", "geometry.H",
     SP_SCALAR(geometry.H)},
    {"geometry", "l_BC", 1, "m", "lower rod length |B_i C_i| (must equal H)", "geometry.l_BC",
     SP_SCALAR(geometry.l_BC)},
    {"geometry", "H_R", 1, "m", "hub centre Q above the reference plate centre", "geometry.H_R",
     SP_SCALAR(geometry.H_R)},
    {"geometry", "L_R", 1, "m", "pitch-horn radius |Q E_i|", "geometry.L_R", SP_SCALAR(geometry.L_R)},
    {"geometry", "r_R", 1, "m", "ring radius to the upper balls D_i", "geometry.r_R", SP_SCALAR(geometry.r_R)},
    {"geometry", "l_ED", 1, "m", "upper rod length |E_i D_i| (must equal sqrt((L_R - r_R)^2 + H_R^2))",
     "geometry.l_ED", SP_SCALAR(geometry.l_ED)},

    SP_ROCKER(1),
    SP_ROCKER(2),
    SP_ROCKER(3),

    {"mass.plate", "mass", 1, "kg", "mass of the non-rotating plate", "mass.plate_mass",
     SP_SCALAR(mass.plate_mass)},
    {"mass.plate", "inertia", 3, "kg m^2", "principal moments [xx, yy, zz] about O', in R_NR",
     "mass.plate_inertia", SP_INERTIA(mass.plate_inertia)},

    {"mass.ring", "mass", 1, "kg", "mass of the rotating ring", "mass.ring_mass", SP_SCALAR(mass.ring_mass)},
    {"mass.ring", "inertia", 3, "kg m^2", "principal moments [xx, yy, zz] about O', in R_R",
     "mass.ring_inertia", SP_INERTIA(mass.ring_inertia)},

    {"mass.grip", "mass", 1, "kg", "mass of each blade grip", "mass.grip_mass", SP_SCALAR(mass.grip_mass)},
    {"mass.grip", "com_x", 1, "m", "c_bx: centre of mass Q + R_bi (c_bx, 0, c_bz)", "mass.grip_com_x",
     SP_SCALAR(mass.grip_com_x)},
    {"mass.grip", "com_z", 1, "m", "c_bz: centre of mass Q + R_bi (c_bx, 0, c_bz)", "mass.grip_com_z",
     SP_SCALAR(mass.grip_com_z)},
    {"mass.grip", "inertia", 3, "kg m^2", "principal moments [xx, yy, zz] about the centre of mass, in R_bi",
     "mass.grip_inertia", SP_INERTIA(mass.grip_inertia)},

    {"mass.blade", "mass", 1, "kg", "mass of each blade (not in Table 1; moves only the shaft torque)",
     "mass.blade_mass", SP_SCALAR(mass.blade_mass)},
    {"mass.blade", "com_z", 1, "m", "c_b: centre of mass Q + R_bi (0, 0, c_b) (not in Table 1)",
     "mass.blade_com_z", SP_SCALAR(mass.blade_com_z)},
    {"mass.blade", "inertia", 3, "kg m^2", "principal moments [xx, yy, zz] about the centre of mass, in R_bi",
     "mass.blade_inertia", SP_INERTIA(mass.blade_inertia)},

    {"mass.rods", "lower", 1, "kg", "mass of each lower rod B_i C_i (uniform slender bar; 0: neglected)",
     "mass.lower_rod_mass", SP_SCALAR(mass.lower_rod_mass)},
    {"mass.rods", "upper", 1, "kg", "mass of each upper rod D_i E_i (uniform slender bar; 0: neglected)",
     "mass.upper_rod_mass", SP_SCALAR(mass.upper_rod_mass)},

    SP_SERVO(1),
    SP_SERVO(2),
    SP_SERVO(3),
};

#undef SP_SCALAR
#undef SP_INERTIA
#undef SP_ROCKER
#undef SP_SERVO

const ParamTable kTables[] = {
    {"geometry", "lengths of MODEL.md (Table 1: mm; here m)"},
    {"mass.rocker1", "rocker 1, the input lever of actuator 1 (towards +X0)"},
    {"mass.rocker2", "rocker 2, the input lever of actuator 2"},
    {"mass.rocker3", "rocker 3, the input lever of actuator 3"},
    {"mass.plate", "non-rotating plate: centre of mass at O'"},
    {"mass.ring", "rotating ring: centre of mass at O'"},
    {"mass.grip", "each blade grip (Table 1)"},
    {"mass.blade", "each blade (mass and centre of mass not in Table 1)"},
    {"mass.rods", "the rods, neglected in the paper"},
    {"servo1", "travel of servo 1 (rocker angle phi_1); must contain 0 strictly inside"},
    {"servo2", "travel of servo 2 (rocker angle phi_2); must contain 0 strictly inside"},
    {"servo3", "travel of servo 3 (rocker angle phi_3); must contain 0 strictly inside"},
};

}  // namespace

std::string ParamKey::path() const {
  if (table.empty()) return std::string(name);
  std::string s(table);
  s += '.';
  s += name;
  return s;
}

std::span<const ParamKey> param_keys() noexcept { return kKeys; }
std::span<const ParamTable> param_tables() noexcept { return kTables; }

const ParamKey* find_param_key(std::string_view path) noexcept {
  for (const ParamKey& k : kKeys) {
    const bool top = k.table.empty();
    if (top ? path == k.name
            : path.size() == k.table.size() + 1 + k.name.size() && path.starts_with(k.table) &&
                  path[k.table.size()] == '.' && path.ends_with(k.name))
      return &k;
  }
  return nullptr;
}

const ParamTable* find_param_table(std::string_view path) noexcept {
  for (const ParamTable& t : kTables)
    if (t.name == path) return &t;
  return nullptr;
}

IssueLocation locate_issue(std::string_view field) {
  IssueLocation loc;
  for (const ParamKey& k : kKeys) {
    if (field == k.issue) {
      loc.key = &k;
      break;
    }
    // Array elements: "<issue>.xx" etc.
    if (k.size == 3 && field.size() > k.issue.size() && field.starts_with(k.issue) &&
        field[k.issue.size()] == '.') {
      const std::string_view e = field.substr(k.issue.size() + 1);
      for (int j = 0; j < 3; ++j)
        if (e == kInertiaElements[j]) {
          loc.key = &k;
          loc.element = j;
        }
      if (loc.key) break;
    }
  }
  if (loc.key) {
    loc.path = loc.key->path();
    return loc;
  }
  loc.table = find_param_table(field);
  loc.path = std::string(field);
  return loc;
}

}  // namespace swashplate
