// The stacks' defaults on a mechanism, the variables of each stack, and the
// optimiser that fits them (analysis/stack_fit.hpp: the objective, the grid
// and the stopping rule are stated there).
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <span>
#include <string>

#include "stack_fit_detail.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"

namespace swashplate::stackfit {

namespace ap = stacks::ardupilot;
namespace px = stacks::px4;
namespace rf = stacks::rotorflight;

namespace {

constexpr double kRotorflightUnit = 12.0 * kDeg;
// -0 as 0: a setting prints as "0", never "-0".
double tidy(double x) { return x == 0 ? 0.0 : x; }
constexpr double kNearLayout = 10.0 * kDeg;  // a named layout this close to the servos is the one a user picks

double wrap_pi(double a) { return std::remainder(a, 2 * kPi); }
double wrap_360(double deg) {
  double a = std::fmod(deg, 360.0);
  if (a < 0) a += 360.0;
  return a == 360.0 ? 0.0 : a;
}

// ------------------------------------------------------------------ defaults

// The assignment of a layout's outputs to our servos with the smallest
// largest azimuth mismatch: perm[j] = our servo of output j.
double assign(const stacks::ServoLayout& layout, const Facts& f, std::array<int, 4>& perm) {
  std::array<int, 4> p{0, 1, 2, 3};
  double best = std::numeric_limits<double>::infinity();
  do {
    double worst = 0;
    for (int j = 0; j < f.n; ++j) worst = std::fmax(worst, std::abs(wrap_pi(layout.azimuth[j] - f.azimuth[p[j]])));
    if (worst < best) best = worst, perm = p;
  } while (std::next_permutation(p.begin(), p.begin() + f.n));
  return best;
}

// The stack must raise the ball for a larger command: reverse the output
// when the calibration's sign and the servo's raise sign disagree.
bool reversed(const Facts& f, const StackFitOptions& o, int servo) {
  const int cal = o.calibration[servo].reversed ? -1 : 1;
  return cal * f.raise_sign[servo] < 0;
}

void wire(StackSetup& s, const std::array<int, 4>& perm, const StackFitOptions& o) {
  s.servo_of_output = perm;
  for (int j = 0; j < s.servo_count; ++j) s.calibration[j] = o.calibration[perm[j]];
}

StackSetup ardupilot_defaults(const Facts& f, const StackFitOptions& o) {
  StackSetup s;
  s.stack = FlightStack::ardupilot;
  s.servo_count = f.n;
  ap::Params p;
  const ap::SwashType types3[] = {ap::SwashType::h3_120, ap::SwashType::h3_140};
  const ap::SwashType types4[] = {ap::SwashType::h4_90, ap::SwashType::h4_45};
  double best = std::numeric_limits<double>::infinity();
  std::array<int, 4> perm{0, 1, 2, 3};
  for (ap::SwashType t : f.n == 3 ? std::span<const ap::SwashType>(types3) : std::span<const ap::SwashType>(types4)) {
    ap::Params q = p;
    q.swash_type = t;
    std::array<int, 4> pm;
    const double mismatch = assign(ap::layout(q), f, pm);
    if (mismatch < best) best = mismatch, perm = pm, p.swash_type = t;
  }
  if (f.n == 3 && best > kNearLayout) {
    // No named layout fits: H3 generic at the measured azimuths (integer degrees, clockwise).
    p.swash_type = ap::SwashType::h3;
    double* pos[3] = {&p.h3_servo1_pos_deg, &p.h3_servo2_pos_deg, &p.h3_servo3_pos_deg};
    for (int j = 0; j < 3; ++j) *pos[j] = std::round(wrap_pi(-f.azimuth[j]) / kDeg);
    perm = {0, 1, 2, 3};
  }
  p.collective_reversed = f.collective_sign < 0;
  p.collective_min_deg = -o.grid.collective_max / kDeg;
  p.collective_max_deg = o.grid.collective_max / kDeg;
  for (int j = 0; j < f.n; ++j) p.servo[j].reversed = reversed(f, o, perm[j]);
  s.ardupilot = p;
  wire(s, perm, o);
  s.cyclic_axes = f.R;
  return s;
}

StackSetup px4_defaults(const Facts& f, const StackFitOptions& o) {
  StackSetup s;
  s.stack = FlightStack::px4;
  s.servo_count = f.n;
  px::Params p;
  p.servo_count = f.n;
  for (int j = 0; j < f.n; ++j) {
    p.angle_deg[j] = wrap_360(-f.azimuth[j] / kDeg);
    p.output[j].reversed = reversed(f, o, j);
  }
  if (f.collective_sign < 0)
    for (double& c : p.pitch_curve) c = -c;
  s.px4 = p;
  wire(s, {0, 1, 2, 3}, o);
  s.cyclic_axes = f.R;
  s.collective_low = -o.grid.collective_max;
  s.collective_high = o.grid.collective_max;
  return s;
}

// Rotorflight's type `t` on this plate: the direction flips (SP and SR rate
// signs) and the wiring with the smallest azimuth mismatch, written into `p`
// and `perm`; returns that mismatch.
double rotorflight_layout(const Facts& f, rf::SwashType t, rf::Params& p, std::array<int, 4>& perm) {
  double best = std::numeric_limits<double>::infinity();
  const double pitch_rate = std::abs(p.pitch.rate), roll_rate = std::abs(p.roll.rate);
  for (double sp : {1.0, -1.0})
    for (double sr : {1.0, -1.0}) {
      rf::Params q = p;
      q.swash_type = t;
      q.pitch.rate = sp * pitch_rate;
      q.roll.rate = sr * roll_rate;
      std::array<int, 4> pm;
      const double mismatch = assign(rf::layout(q), f, pm);
      if (mismatch < best - 1e-12) best = mismatch, perm = pm, p = q;
    }
  return best;
}

void rotorflight_wire(const Facts& f, const StackFitOptions& o, const std::array<int, 4>& perm, StackSetup& s) {
  for (int j = 0; j < f.n; ++j) s.rotorflight.servo[j].reversed = reversed(f, o, perm[j]);
  wire(s, perm, o);
}

StackSetup rotorflight_defaults(const Facts& f, const StackFitOptions& o) {
  StackSetup s;
  s.stack = FlightStack::rotorflight;
  s.servo_count = f.n;
  rf::Params p;
  double best = std::numeric_limits<double>::infinity();
  std::array<int, 4> perm{0, 1, 2, 3};
  for (rf::SwashType t : {rf::SwashType::cp120, rf::SwashType::cp135, rf::SwashType::cp140}) {
    rf::Params q = p;
    std::array<int, 4> pm;
    const double mismatch = rotorflight_layout(f, t, q, pm);
    if (mismatch < best - 1e-12) best = mismatch, perm = pm, s.rotorflight = q;
  }
  if (f.collective_sign < 0) s.rotorflight.collective.rate = -std::abs(s.rotorflight.collective.rate);
  rotorflight_wire(f, o, perm, s);
  s.cyclic_axes = f.R;
  s.cyclic_gain = kRotorflightUnit;
  return s;
}

// The blade cyclic per unit of roll/pitch input at the neutral command, by
// a difference of two direct kinematics: the starting k.
double response_gain(const Model<double>& m, const StackSetup& s) {
  const PitchCommand<double> zero{};
  StackInputs base = inputs_of(s, zero);
  constexpr double d = 0.02;
  double sum = 0;
  int count = 0;
  for (int axis = 0; axis < 2; ++axis) {
    PitchCommand<double> c[2];
    bool ok = true;
    for (int k = 0; k < 2; ++k) {
      StackInputs in = base;
      (axis == 0 ? in.pitch : in.roll) += k == 0 ? d : -d;
      ServoAngles<double> phi;
      angles_of(s, nullptr, in, phi, nullptr);
      PlatePose<double> x;
      ok = ok && direct_kinematics(m, phi, x) && deliver(m, x, c[k]);
    }
    if (!ok) continue;
    sum += std::hypot((c[0].az0 - c[0].collective) - (c[1].az0 - c[1].collective),
                      (c[0].az90 - c[0].collective) - (c[1].az90 - c[1].collective)) /
           (2 * d);
    ++count;
  }
  return count && sum > 0 ? sum / count : 0.3;
}

// ------------------------------------------------------------------ variables

struct Var {
  std::string name;
  double lo, hi, scale;
  bool integer = false, wrap = false;  // wrap: degrees taken modulo 360 when applied
  std::function<double(const StackSetup&)> get;
  std::function<void(StackSetup&, double)> set;
};

struct Variant {
  std::string name;
  StackSetup start;
  std::vector<Var> vars;
  std::function<void(StackSetup&)> derive;
};

Var field(std::string name, double lo, double hi, double scale, bool integer, std::function<double&(StackSetup&)> ref) {
  Var v{std::move(name), lo, hi, scale, integer, false, nullptr, nullptr};
  v.get = [ref](const StackSetup& s) { return ref(const_cast<StackSetup&>(s)); };
  v.set = [ref](StackSetup& s, double x) { ref(s) = x; };
  return v;
}

Var gain_var(const StackSetup& s) {
  const double k = s.cyclic_gain;
  return field("cyclic_gain", 1e-3 * k, 1e3 * k, 0.02 * k, false, [](StackSetup& t) -> double& { return t.cyclic_gain; });
}

// ArduPilot's cyclic circle from the workspace: H_CYC_MAX = 4500 A / k.
std::function<void(StackSetup&)> ardupilot_limit(double workspace) {
  return [workspace](StackSetup& s) {
    s.ardupilot.cyclic_max = std::clamp(std::floor(4500.0 * workspace / s.cyclic_gain), 0.0, 4500.0);
  };
}

std::vector<Variant> ardupilot_variants(const StackSetup& d, const Facts& f, const StackFitOptions& o) {
  std::vector<Variant> out;
  const bool generic = d.ardupilot.swash_type == ap::SwashType::h3;
  for (int lin : o.linear_only ? std::vector<int>{0} : std::vector<int>{0, 1})
    for (int as_generic : (f.n == 3 && !generic) ? std::vector<int>{0, 1} : std::vector<int>{generic ? 1 : 0}) {
      Variant v;
      v.start = d;
      v.start.ardupilot.linear_servo = lin != 0;
      std::string type = as_generic ? "H3 generic" : "";
      if (as_generic && !generic) {
        // From the named type's nominal azimuths, on the same wiring.
        const stacks::ServoLayout l = ap::layout(d.ardupilot);
        v.start.ardupilot.swash_type = ap::SwashType::h3;
        v.start.ardupilot.h3_servo1_pos_deg = std::round(-l.azimuth[0] / kDeg);
        v.start.ardupilot.h3_servo2_pos_deg = std::round(-l.azimuth[1] / kDeg);
        v.start.ardupilot.h3_servo3_pos_deg = std::round(-l.azimuth[2] / kDeg);
        v.start.ardupilot.phase_angle_deg = 0;
      }
      if (!as_generic) {
        switch (d.ardupilot.swash_type) {
          case ap::SwashType::h3_120: type = "H3_120"; break;
          case ap::SwashType::h3_140: type = "H3_140"; break;
          case ap::SwashType::h4_90: type = "H4_90"; break;
          case ap::SwashType::h4_45: type = "H4_45"; break;
          default: type = "?"; break;
        }
      }
      v.name = "H_SW_TYPE " + type + ", H_SW_LIN_SVO " + std::to_string(lin);
      if (as_generic) {
        v.vars.push_back(field("H_SW_H3_SV1_POS", -180, 180, 1, true, [](StackSetup& s) -> double& { return s.ardupilot.h3_servo1_pos_deg; }));
        v.vars.push_back(field("H_SW_H3_SV2_POS", -180, 180, 1, true, [](StackSetup& s) -> double& { return s.ardupilot.h3_servo2_pos_deg; }));
        v.vars.push_back(field("H_SW_H3_SV3_POS", -180, 180, 1, true, [](StackSetup& s) -> double& { return s.ardupilot.h3_servo3_pos_deg; }));
      } else {
        v.vars.push_back(field("H_SW_PHANG", -30, 30, 1, true, [](StackSetup& s) -> double& { return s.ardupilot.phase_angle_deg; }));
      }
      v.vars.push_back(field("H_COL_MIN", 1000, 2000, 10, true, [](StackSetup& s) -> double& { return s.ardupilot.collective_min_us; }));
      v.vars.push_back(field("H_COL_MAX", 1000, 2000, 10, true, [](StackSetup& s) -> double& { return s.ardupilot.collective_max_us; }));
      for (int j = 0; j < f.n; ++j)
        v.vars.push_back(field("SERVO" + std::to_string(d.ardupilot.servo[j].channel) + "_TRIM", 800, 2200, 5, true,
                               [j](StackSetup& s) -> double& { return s.ardupilot.servo[j].trim_us; }));
      v.vars.push_back(gain_var(d));
      v.derive = ardupilot_limit(f.workspace_cyclic);
      out.push_back(std::move(v));
    }
  return out;
}

std::vector<Variant> px4_variants(const StackSetup& d, const Facts& f, const StackFitOptions& o) {
  std::vector<Variant> out;
  for (int throw_on : o.linear_only ? std::vector<int>{0} : std::vector<int>{0, 1}) {
    Variant v;
    v.start = d;
    v.start.px4.max_servo_throw_deg = throw_on ? 50.0 : 0.0;
    v.name = throw_on ? "CA_MAX_SVO_THROW on" : "CA_MAX_SVO_THROW 0 (off)";
    for (int j = 0; j < f.n; ++j) {
      const std::string k = std::to_string(j);
      Var a = field("CA_SP0_ANG" + k, -720, 720, 1, false, [j](StackSetup& s) -> double& { return s.px4.angle_deg[j]; });
      a.wrap = true;
      v.vars.push_back(a);
      v.vars.push_back(field("CA_SP0_ARM_L" + k, 0.05, 10, 0.02, false, [j](StackSetup& s) -> double& { return s.px4.arm_length[j]; }));
      v.vars.push_back(field("CA_SV_CS" + k + "_TRIM", -1, 1, 0.005, false, [j](StackSetup& s) -> double& { return s.px4.trim[j]; }));
    }
    if (o.linear_only) {
      // A straight curve: C0 and C4 free, C1..C3 on the line between them.
      v.vars.push_back(field("CA_HELI_PITCH_C0", -1, 1, 0.01, false, [](StackSetup& s) -> double& { return s.px4.pitch_curve[0]; }));
      v.vars.push_back(field("CA_HELI_PITCH_C4", -1, 1, 0.01, false, [](StackSetup& s) -> double& { return s.px4.pitch_curve[4]; }));
      v.derive = [](StackSetup& s) {
        std::array<double, 5>& c = s.px4.pitch_curve;
        for (int i = 1; i < 4; ++i) c[i] = c[0] + (c[4] - c[0]) * i / 4.0;
      };
      v.derive(v.start);
    } else {
      for (int i = 0; i < 5; ++i)
        v.vars.push_back(field("CA_HELI_PITCH_C" + std::to_string(i), -1, 1, 0.01, false,
                               [i](StackSetup& s) -> double& { return s.px4.pitch_curve[i]; }));
    }
    if (throw_on)
      v.vars.push_back(field("CA_MAX_SVO_THROW", 5, 89, 1, false, [](StackSetup& s) -> double& { return s.px4.max_servo_throw_deg; }));
    v.vars.push_back(gain_var(d));
    out.push_back(std::move(v));
  }
  return out;
}

// Rotorflight's cyclic limit from the workspace: the SR and SP limits at
// A (1000 units = 12 deg), the ring on at 100 (a circle of that radius).
std::function<void(StackSetup&)> rotorflight_limit(double workspace, const StackFitOptions& o) {
  const double units = std::clamp(std::floor(workspace / kRotorflightUnit * 1000.0), 10.0, 2500.0);
  const double coll = std::clamp(std::ceil(o.grid.collective_max / kRotorflightUnit * 1000.0), 1250.0, 2500.0);
  return [units, coll](StackSetup& s) {
    rf::Params& p = s.rotorflight;
    p.roll.min = p.pitch.min = -units;
    p.roll.max = p.pitch.max = units;
    p.collective.min = -coll;
    p.collective.max = coll;
    p.swash_ring = 100;
  };
}

std::vector<Variant> rotorflight_variants(const StackSetup& d, const Facts& f, const StackFitOptions& o) {
  std::vector<Variant> out;
  // Every 3-servo type (a 140 deg plate may be best on another type's
  // matrix), each with its own flips and wiring, the GEO flags off and on.
  for (rf::SwashType t : {rf::SwashType::cp120, rf::SwashType::cp135, rf::SwashType::cp140})
  for (int geo : o.linear_only ? std::vector<int>{0} : std::vector<int>{0, 1}) {
    Variant v;
    v.start = d;
    std::array<int, 4> perm;
    rotorflight_layout(f, t, v.start.rotorflight, perm);
    rotorflight_wire(f, o, perm, v.start);
    for (int j = 0; j < f.n; ++j) v.start.rotorflight.servo[j].geometry_correction = geo != 0;
    const char* type = t == rf::SwashType::cp120 ? "CP120" : t == rf::SwashType::cp135 ? "CP135" : "CP140";
    v.name = std::string("swash_type ") + type + (geo ? ", servo GEO flags on" : ", servo GEO flags off");
    auto add = [&](std::string name, double lo, double hi, double scale, std::function<double&(StackSetup&)> ref) {
      v.vars.push_back(field(std::move(name), lo, hi, scale, true, std::move(ref)));
    };
    add("swash_phase", -1800, 1800, 10, [](StackSetup& s) -> double& { return s.rotorflight.swash_phase; });
    add("mixer.SR.rate", -10000, 10000, 2, [](StackSetup& s) -> double& { return s.rotorflight.roll.rate; });
    add("mixer.SP.rate", -10000, 10000, 2, [](StackSetup& s) -> double& { return s.rotorflight.pitch.rate; });
    add("mixer.SC.rate", -10000, 10000, 2, [](StackSetup& s) -> double& { return s.rotorflight.collective.rate; });
    add("swash_roll_trim", -1000, 1000, 2, [](StackSetup& s) -> double& { return s.rotorflight.swash_roll_trim; });
    add("swash_pitch_trim", -1000, 1000, 2, [](StackSetup& s) -> double& { return s.rotorflight.swash_pitch_trim; });
    add("swash_collective_trim", -1000, 1000, 2, [](StackSetup& s) -> double& { return s.rotorflight.swash_collective_trim; });
    if (!o.linear_only) {
      add("swash_geo_correction", -125, 125, 2, [](StackSetup& s) -> double& { return s.rotorflight.swash_geo_correction; });
      add("collective_tilt_correction_pos", -100, 100, 1, [](StackSetup& s) -> double& { return s.rotorflight.collective_tilt_correction_pos; });
      add("collective_tilt_correction_neg", -100, 100, 1, [](StackSetup& s) -> double& { return s.rotorflight.collective_tilt_correction_neg; });
    } else {
      v.start.rotorflight.swash_geo_correction = 0;
      v.start.rotorflight.collective_tilt_correction_pos = 0;
      v.start.rotorflight.collective_tilt_correction_neg = 0;
    }
    for (int j = 0; j < f.n; ++j) {
      const std::string k = "servo." + std::to_string(j + 1) + ".";
      add(k + "mid", 50, 2500, 2, [j](StackSetup& s) -> double& { return s.rotorflight.servo[j].mid_us; });
      if (o.linear_only) {
        // One scale for both signs (rneg = rpos).
        Var r = field(k + "rneg", 50, 1000, 2, true, [j](StackSetup& s) -> double& { return s.rotorflight.servo[j].rneg_us; });
        r.name = k + "rneg = rpos";
        r.set = [j](StackSetup& s, double x) { s.rotorflight.servo[j].rneg_us = s.rotorflight.servo[j].rpos_us = x; };
        v.vars.push_back(r);
      } else {
        add(k + "rneg", 50, 1000, 2, [j](StackSetup& s) -> double& { return s.rotorflight.servo[j].rneg_us; });
        add(k + "rpos", 50, 1000, 2, [j](StackSetup& s) -> double& { return s.rotorflight.servo[j].rpos_us; });
      }
    }
    v.derive = rotorflight_limit(f.workspace_cyclic, o);
    out.push_back(std::move(v));
  }
  return out;
}

// ------------------------------------------------------------------ the optimiser

struct Problem {
  const Model<double>& m;
  const RowSet& rows;
  const StackFitOptions& o;
  const Variant& variant;
  Eigen::VectorXd v0;   // the starting values (the pull of the regularisation)
  double w;             // regularisation weight
  long& evaluations;

  int size() const { return int(variant.vars.size()); }

  StackSetup apply(const Eigen::VectorXd& v) const {
    StackSetup s = variant.start;
    for (int j = 0; j < size(); ++j) {
      const Var& x = variant.vars[std::size_t(j)];
      x.set(s, tidy(x.wrap ? wrap_360(v[j]) : v[j]));
    }
    if (variant.derive) variant.derive(s);
    return s;
  }

  // |r|^2 with the residual vector of stack_fit.hpp; `data` receives the mean square error alone.
  double residuals(const Eigen::VectorXd& v, Eigen::VectorXd& r, double* data = nullptr,
                   std::vector<RowResult>* keep = nullptr) const {
    std::vector<RowResult> res;
    evaluate_rows(m, rows, apply(v), o.rod_stiffness, o.threads, res);
    ++evaluations;
    const std::size_t n = res.size();
    const int per_row = m.servo_count == 4 ? 7 : 3;
    const double scale = n ? 1.0 / std::sqrt(double(3 * n)) : 0.0;
    const Eigen::Index tail = Eigen::Index(per_row * n);
    r.resize(tail + size());
    for (std::size_t i = 0; i < n; ++i) {
      double* row = r.data() + per_row * i;
      row_residuals(res[i], m.servo_count, row);
      for (int k = 0; k < per_row; ++k) row[k] *= scale;
    }
    for (int j = 0; j < size(); ++j) r[tail + j] = w * (v[j] - v0[j]) / variant.vars[std::size_t(j)].scale;
    if (data) *data = data_cost(res);
    if (keep) *keep = std::move(res);
    return r.squaredNorm();
  }

  void project(Eigen::VectorXd& v) const {
    for (int j = 0; j < size(); ++j) {
      const Var& x = variant.vars[std::size_t(j)];
      v[j] = std::clamp(v[j], x.lo, x.hi);
    }
  }
};

struct LmResult {
  Eigen::VectorXd v;
  double cost = 0;
  int iterations = 0;
  std::string stop;
};

LmResult levenberg_marquardt(const Problem& P, Eigen::VectorXd v, int max_iterations) {
  LmResult out;
  const int p = P.size();
  Eigen::VectorXd r, rt;
  double cost = P.residuals(v, r);
  double mu = 1e-3;
  out.stop = "iteration limit";
  bool done = false;
  while (!done && out.iterations < max_iterations) {
    ++out.iterations;
    Eigen::MatrixXd J(r.size(), p);
    for (int j = 0; j < p; ++j) {
      const Var& x = P.variant.vars[std::size_t(j)];
      double h = 1e-4 * x.scale;
      if (v[j] + h > x.hi) h = -h;
      Eigen::VectorXd vt = v;
      vt[j] += h;
      P.residuals(vt, rt);
      J.col(j) = (rt - r) / h;
    }
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    for (;;) {
      Eigen::MatrixXd D = A;
      for (int j = 0; j < p; ++j) D(j, j) += mu * std::fmax(A(j, j), 1e-30);
      const Eigen::VectorXd step = D.ldlt().solve(-g);
      Eigen::VectorXd vt = v + step;
      P.project(vt);
      const double ct = step.allFinite() ? P.residuals(vt, rt) : std::numeric_limits<double>::infinity();
      if (ct < cost) {
        double scaled = 0;
        for (int j = 0; j < p; ++j)
          scaled = std::fmax(scaled, std::abs(vt[j] - v[j]) / P.variant.vars[std::size_t(j)].scale);
        const double decrease = (cost - ct) / cost;
        v = vt, r = rt, cost = ct;
        mu = std::fmax(mu / 3, 1e-12);
        if (decrease < 1e-10) out.stop = "relative decrease below 1e-10", done = true;
        else if (scaled < 1e-9) out.stop = "step below 1e-9 of the scales", done = true;
        break;
      }
      mu *= 4;
      if (mu > 1e12) {
        out.stop = "no descent (damping above 1e12)";
        done = true;
        break;
      }
    }
  }
  out.v = v;
  out.cost = cost;
  return out;
}

// Integer settings rounded, then +-1 coordinate descent on the total cost.
void round_integers(const Problem& P, Eigen::VectorXd& v) {
  bool any = false;
  for (int j = 0; j < P.size(); ++j)
    if (P.variant.vars[std::size_t(j)].integer) v[j] = std::round(v[j]), any = true;
  if (!any) return;
  P.project(v);
  Eigen::VectorXd r;
  double cost = P.residuals(v, r);
  for (int sweep = 0; sweep < 8; ++sweep) {
    bool improved = false;
    for (int j = 0; j < P.size(); ++j) {
      const Var& x = P.variant.vars[std::size_t(j)];
      if (!x.integer) continue;
      for (double d : {1.0, -1.0}) {
        Eigen::VectorXd vt = v;
        vt[j] += d;
        if (vt[j] < x.lo || vt[j] > x.hi) continue;
        const double ct = P.residuals(vt, r);
        if (ct < cost) {
          v = vt, cost = ct, improved = true;
          break;
        }
      }
    }
    if (!improved) break;
  }
}

Eigen::VectorXd values(const Variant& v) {
  Eigen::VectorXd x(Eigen::Index(v.vars.size()));
  for (std::size_t j = 0; j < v.vars.size(); ++j) x[Eigen::Index(j)] = v.vars[j].get(v.start);
  return x;
}

}  // namespace

Status<double> fit_settings(const Model<double>& m, const Facts& f, const RowSet& rows, const StackFitOptions& o,
                            StackFit& fit) {
  StackSetup d;
  switch (fit.stack) {
    case FlightStack::ardupilot: d = ardupilot_defaults(f, o); break;
    case FlightStack::px4: d = px4_defaults(f, o); break;
    case FlightStack::rotorflight: d = rotorflight_defaults(f, o); break;
  }
  long evaluations = 0;

  // The defaults' own cyclic gain (ArduPilot, PX4): least squares of k alone.
  if (fit.stack != FlightStack::rotorflight) {
    d.cyclic_gain = response_gain(m, d);
    Variant k;
    k.start = d;
    k.vars.push_back(gain_var(d));
    Problem P{m, rows, o, k, values(k), 0.0, evaluations};
    const LmResult r = levenberg_marquardt(P, values(k), o.max_iterations);
    d = P.apply(r.v);
  }
  std::vector<RowResult> res;
  evaluate_rows(m, rows, d, o.rod_stiffness, o.threads, res);
  ++evaluations;
  fit.defaults = d;
  summarise(rows, res, d, fit.at_defaults);

  std::vector<Variant> variants;
  switch (fit.stack) {
    case FlightStack::ardupilot: variants = ardupilot_variants(d, f, o); break;
    case FlightStack::px4: variants = px4_variants(d, f, o); break;
    case FlightStack::rotorflight: variants = rotorflight_variants(d, f, o); break;
  }
  double best_cost = fit.at_defaults.objective;
  fit.best = d;
  fit.at_best = fit.at_defaults;
  fit.variant = "the defaults (no variant did better)";
  fit.iterations = 0;
  fit.stop_reason = "defaults kept";
  for (Variant& v : variants) {
    if (v.derive) v.derive(v.start);
    const Eigen::VectorXd v0 = values(v);
    Problem P{m, rows, o, v, v0, o.regularisation, evaluations};
    LmResult r = levenberg_marquardt(P, v0, o.max_iterations);
    round_integers(P, r.v);
    const StackSetup s = P.apply(r.v);
    evaluate_rows(m, rows, s, o.rod_stiffness, o.threads, res);
    ++evaluations;
    const double cost = data_cost(res);
    if (cost < best_cost) {
      best_cost = cost;
      fit.best = s;
      summarise(rows, res, s, fit.at_best);
      fit.variant = v.name;
      fit.iterations = r.iterations;
      fit.stop_reason = r.stop;
    }
  }
  fit.evaluations = evaluations;
  return Status<double>::success();
}

}  // namespace swashplate::stackfit
