// Tolerances of a measured description (analysis/tolerance.hpp,
// docs/calibration.md): the quantities, their tolerances, the sensitivities
// of the delivered blade pitch and of the exact mixer's servo angles, and the
// worst-case, RSS and Monte-Carlo pitch uncertainty over the envelope.
#include "swashplate/analysis/tolerance.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <random>
#include <stdexcept>

#include "measured_kinematics.hpp"
#include "swashplate/analysis/command_grid.hpp"
#include "swashplate/analysis/stack_fit.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/limiter.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {

using measured::Dual;
using measured::Geometry;
using measured::Prepared;

const char* to_string(QuantityKind k) noexcept {
  switch (k) {
    case QuantityKind::length: return "length";
    case QuantityKind::angle: return "angle";
    case QuantityKind::neutral: return "neutral";
  }
  return "length";
}

std::vector<MeasuredQuantity> measured_quantities(const Params& p) {
  std::vector<MeasuredQuantity> out;
  measured::MeasuredForm<double> m;
  if (!measured::measured_form_of(p, m)) return out;
  auto add = [&](const std::string& table, const char* name, QuantityEffect e, QuantityKind k, int servo) {
    MeasuredQuantity q;
    q.key = table + "." + name;
    q.name = name;
    q.effect = e;
    q.kind = k;
    q.servo = servo;
    q.nominal = measured::field(m, q);
    q.unit = k == QuantityKind::length ? "m" : "rad";
    out.push_back(q);
  };
  const double eps = 1e-9;
  using E = QuantityEffect;
  using K = QuantityKind;
  for (int i = 0; i < p.servo_count; ++i) {
    const std::string t = "servo[" + std::to_string(i + 1) + "]";
    if (m.servo[i].axis_distance > eps) add(t, "axis_azimuth", E::axis_azimuth, K::angle, i);
    add(t, "axis_distance", E::axis_distance, K::length, i);
    add(t, "axis_height", E::axis_height, K::length, i);
    add(t, "axis_orientation", E::axis_orientation, K::angle, i);
    add(t, "arm_length", E::arm_length, K::length, i);
    add(t, "arm_angle", E::arm_angle, K::neutral, i);
    add(t, "ball_radius", E::ball_radius, K::length, i);
    add(t, "ball_azimuth", E::ball_azimuth, K::angle, i);
    add(t, "ball_height", E::ball_height, K::length, i);
    add(t, "rod", E::rod, K::length, i);
  }
  add("plate", "guide_azimuth", E::guide_azimuth, K::angle, -1);
  add("rotor", "hub_height", E::hub_height, K::length, -1);
  if (p.rotor.ring_yaw == RingYaw::driver) add("rotor", "driver_azimuth", E::driver_azimuth, K::angle, -1);
  add("rotor.blade", "azimuth", E::blade_azimuth, K::angle, -1);
  add("rotor.blade", "horn_length", E::horn_length, K::length, -1);
  add("rotor.blade", "horn_offset", E::horn_offset, K::length, -1);
  add("rotor.blade", "horn_height", E::horn_height, K::length, -1);
  add("rotor.blade", "ring_ball_radius", E::ring_ball_radius, K::length, -1);
  if (m.ring_ball_radius > eps) add("rotor.blade", "ring_ball_azimuth", E::ring_ball_azimuth, K::angle, -1);
  add("rotor.blade", "ring_ball_height", E::ring_ball_height, K::length, -1);
  add("rotor.blade", "link", E::link, K::length, -1);
  return out;
}

std::string renamed_quantity_key(std::string_view key) {
  // Earlier names: "servoN.<name>", "rotor.<name>", or a bare name.
  static const std::pair<const char*, const char*> servo_names[] = {
      {"azimuth", "axis_azimuth"}, {"distance", "axis_distance"}, {"height", "axis_height"},
      {"neutral", "arm_angle"},    {"arm_length", "arm_length"},  {"ball_radius", "ball_radius"},
      {"ball_azimuth", "ball_azimuth"}, {"ball_height", "ball_height"}, {"rod", "rod"}};
  static const std::pair<const char*, const char*> rotor_names[] = {
      {"horn_length", "rotor.blade.horn_length"}, {"horn_offset", "rotor.blade.horn_offset"},
      {"ring_ball_radius", "rotor.blade.ring_ball_radius"}, {"ring_ball_azimuth", "rotor.blade.ring_ball_azimuth"},
      {"link", "rotor.blade.link"}, {"guide_azimuth", "plate.guide_azimuth"}};
  if (key.substr(0, 5) == "servo" && key.size() > 5 && std::isdigit(static_cast<unsigned char>(key[5]))) {
    std::size_t i = 5;
    while (i < key.size() && std::isdigit(static_cast<unsigned char>(key[i]))) ++i;
    if (i < key.size() && key[i] == '.') {
      const std::string_view name = key.substr(i + 1);
      for (const auto& [from, to] : servo_names)
        if (name == from) return "servo[" + std::string(key.substr(5, i - 5)) + "]." + to;
    }
    return {};
  }
  if (key.substr(0, 6) == "rotor.") {
    for (const auto& [from, to] : rotor_names)
      if (key.substr(6) == from) return to;
    return {};
  }
  for (const auto& [from, to] : servo_names)
    if (key == from && std::string_view(from) != to) return to;
  return {};
}

Params perturbed_params(const Params& p, const std::vector<MeasuredQuantity>& q, const std::vector<double>& delta) {
  if (q.size() != delta.size()) throw std::invalid_argument("perturbed_params: one delta per quantity");
  measured::MeasuredForm<double> m;
  if (q.empty()) return p;
  if (!measured::measured_form_of(p, m)) throw std::invalid_argument("perturbed_params: no measured form");
  for (std::size_t i = 0; i < q.size(); ++i) measured::field(m, q[i]) += delta[i];
  const measured::Geometry<double> nominal = measured::geometry_of<double>(p);
  measured::Geometry<double> g = nominal;
  measured::expand_form(m, g);
  Params o = p;
  for (int i = 0; i < p.servo_count; ++i) {
    // The arm's centre of mass keeps its coordinates in the arm's frame (arm, axis, axis x arm).
    const ServoDescription<double>& s = p.servo[i];
    const auto& n = g.servo[i];
    const double L0 = s.arm.norm(), L = n.arm.norm();
    if (L0 > 0 && L > 0) {
      const Vec3<double> c0 = s.arm / L0, c = n.arm / L;
      const Vec3<double> w0 = s.axis.cross(c0), w = n.axis.cross(c);
      o.servo[i].com = s.com.dot(c0) * c + s.com.dot(s.axis) * n.axis + s.com.dot(w0) * w;
    }
    o.servo[i].pivot = n.pivot;
    o.servo[i].axis = n.axis;
    o.servo[i].arm = n.arm;
    o.servo[i].ball = n.ball;
    o.servo[i].rod = n.rod;
  }
  o.plate.guide_azimuth = g.psi_g;
  o.rotor.hub_height = g.H_R;
  o.rotor.driver_azimuth = g.psi_d;
  o.rotor.blade.feathering_axis = g.u;
  o.rotor.blade.horn = g.horn;
  o.rotor.blade.ring_ball = g.ring_ball;
  o.rotor.blade.link = g.link;
  return o;
}

// ------------------------------------------------------------ tolerances

double parse_tolerance_value(std::string_view text, QuantityKind kind, const ToleranceDefaults& d) {
  std::string_view t = text;
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.front()))) t.remove_prefix(1);
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back()))) t.remove_suffix(1);
  double v = 0;
  const char* first = t.data();
  const char* last = t.data() + t.size();
  if (!t.empty() && *first == '+') ++first;
  const auto [end, ec] = std::from_chars(first, last, v);
  if (ec != std::errc() || end == first)
    throw std::invalid_argument("expected a number with an optional unit, got '" + std::string(text) + "'");
  std::string_view unit(end, std::size_t(last - end));
  while (!unit.empty() && unit.front() == ' ') unit.remove_prefix(1);
  if (!std::isfinite(v) || v < 0)
    throw std::invalid_argument("a tolerance is a finite half-width >= 0, got '" + std::string(text) + "'");
  const bool length = kind == QuantityKind::length;
  const std::string what = std::string(to_string(kind));
  auto need = [&](bool ok) {
    if (!ok)
      throw std::invalid_argument("unit '" + std::string(unit) + "' does not fit a quantity of kind " + what +
                                  (length ? " (m, mm, um)" : kind == QuantityKind::angle ? " (rad, deg)"
                                                                                         : " (rad, deg, tooth)"));
  };
  if (unit.empty()) return v;
  if (unit == "m") return need(length), v;
  if (unit == "mm") return need(length), v * 1e-3;
  if (unit == "um") return need(length), v * 1e-6;
  if (unit == "rad") return need(!length), v;
  if (unit == "deg") return need(!length), v * kDeg;
  if (unit == "tooth" || unit == "teeth") return need(kind == QuantityKind::neutral), v * d.tooth();
  throw std::invalid_argument("unknown unit '" + std::string(unit) + "' (expected m, mm, um, rad, deg or tooth)");
}

std::vector<double> tolerances_for(const std::vector<MeasuredQuantity>& q, const ToleranceDefaults& d,
                                   const std::vector<ToleranceOverride>& overrides) {
  std::vector<double> t(q.size());
  std::vector<int> rank(q.size(), 0);  // 0 default, 1 kind, 2 name, 3 key
  for (std::size_t i = 0; i < q.size(); ++i)
    t[i] = q[i].kind == QuantityKind::length ? d.length
           : q[i].kind == QuantityKind::angle ? d.angle
                                              : d.neutral_teeth * d.tooth();
  for (const ToleranceOverride& o : overrides) {
    if (!std::isfinite(o.value) || o.value < 0)
      throw std::invalid_argument("tolerance of '" + o.key + "': a finite half-width >= 0");
    bool matched = false;
    for (std::size_t i = 0; i < q.size(); ++i) {
      const int r = o.key == q[i].key ? 3 : o.key == q[i].name ? 2 : o.key == to_string(q[i].kind) ? 1 : 0;
      if (r == 0) continue;
      matched = true;
      if (r >= rank[i]) t[i] = o.value, rank[i] = r;
    }
    if (!matched) {
      const std::string renamed = renamed_quantity_key(o.key);
      if (!renamed.empty())
        throw std::invalid_argument("tolerance for '" + o.key + "': no such quantity; did you mean '" + renamed +
                                    "'? (the measured form's key)");
      std::string keys;
      for (const MeasuredQuantity& x : q) keys += (keys.empty() ? "" : ", ") + x.key;
      throw std::invalid_argument("tolerance for '" + o.key +
                                  "': no such quantity (a key of the measured form, its last part for every "
                                  "servo, or length, angle, neutral; this description has: " +
                                  keys + ")");
    }
  }
  return t;
}

// ------------------------------------------------------------ envelope

std::vector<EnvelopeCommand> envelope_commands(const Params& p, const ToleranceEnvelope& e, long* unreachable) {
  if (e.collective_steps < 1 || e.cyclic_steps < 1 || e.directions < 1 || e.azimuths < 1)
    throw std::invalid_argument("envelope: every step count must be at least 1");
  if (!(e.collective_max >= 0) || !(e.cyclic_max >= 0) || e.collective_max > kPi / 2 || e.cyclic_max > kPi / 2)
    throw std::invalid_argument("envelope: collective_max and cyclic_max must be in [0, 90 deg]");
  const Model<double> m(p);
  std::vector<EnvelopeCommand> out;
  long left = 0;
  for (int ic = 0; ic < e.collective_steps; ++ic) {
    const double th0 = grid_value(-e.collective_max, e.collective_max, e.collective_steps, ic);
    for (int ia = 0; ia < e.cyclic_steps; ++ia) {
      const double a = grid_value(0, e.cyclic_max, e.cyclic_steps, ia);
      const int nd = a == 0 ? 1 : e.directions;
      for (int k = 0; k < nd; ++k) {
        EnvelopeCommand c;
        c.collective = th0;
        c.magnitude = a;
        c.direction = a == 0 ? 0 : grid_direction(e.directions, k);
        c.command = cyclic_command(th0, a, c.direction);
        if (!m.valid || !command_feasible(m, c.command, Closure::exact, &c.phi) ||
            !plate_pose(m, c.command, Closure::exact, c.pose).ok()) {
          ++left;
          continue;
        }
        out.push_back(c);
      }
    }
  }
  if (unreachable) *unreachable = left;
  return out;
}

// ------------------------------------------------------------ the dual-number evaluations

namespace {

bool pitch_dual(const Prepared& prep, const double* delta, const ServoAngles<double>& phi, double theta_t, int blade,
                const PlatePose<double>& seed, Dual& theta) {
  const Geometry<Dual> g = prep.at<Dual>(delta, true);
  Dual ph[kMaxServos];
  for (int i = 0; i < g.servo_count; ++i) ph[i] = Dual(phi[i], measured::kPhiSlot + i);
  Vec3<Dual> x;
  if (!measured::solve_pose<Dual, Dual>(g, ph, seed.vec(), x)) return false;
  return measured::blade_pitch<Dual>(g, x, theta_t, blade, theta);
}

}  // namespace

bool measured_pitch(const Params& p, const std::vector<MeasuredQuantity>& q, const std::vector<double>& delta,
                    const ServoAngles<double>& phi, double theta_t, int blade, const PlatePose<double>& seed,
                    double& pitch, std::vector<double>* d, std::vector<double>* dphi) {
  const Prepared prep(p, q);
  if (!prep.ok || delta.size() != q.size() || blade < 0 || blade >= p.rotor.blades) return false;
  Dual th;
  if (!pitch_dual(prep, delta.data(), phi, theta_t, blade, seed, th)) return false;
  pitch = th.a;
  if (d) {
    d->assign(q.size(), 0);
    for (std::size_t i = 0; i < q.size(); ++i) (*d)[i] = th.v[int(i)];
  }
  if (dphi) {
    dphi->assign(std::size_t(p.servo_count), 0);
    for (int i = 0; i < p.servo_count; ++i) (*dphi)[std::size_t(i)] = th.v[measured::kPhiSlot + i];
  }
  return std::isfinite(pitch);
}

bool measured_mix(const Params& p, const std::vector<MeasuredQuantity>& q, const std::vector<double>& delta,
                  const PitchCommand<double>& cmd, const PlatePose<double>& seed, ServoAngles<double>& phi,
                  std::vector<double>* d) {
  const Prepared prep(p, q);
  if (!prep.ok || delta.size() != q.size()) return false;
  const Geometry<Dual> g = prep.at<Dual>(delta.data(), true);
  Dual ph[kMaxServos];
  if (!measured::mix_angles<Dual>(g, cmd, seed.vec(), ph)) return false;
  if (d) d->assign(std::size_t(p.servo_count) * q.size(), 0);
  for (int j = 0; j < p.servo_count; ++j) {
    phi[j] = ph[j].a;
    if (d)
      for (std::size_t i = 0; i < q.size(); ++i) (*d)[std::size_t(j) * q.size() + i] = ph[j].v[int(i)];
  }
  return true;
}

Status<double> measured::measured_setup(const Params& p, const ToleranceDefaults& defaults,
                                        const std::vector<ToleranceOverride>& overrides,
                                        std::optional<MeasuredSetup>& out) {
  out.reset();
  const Model<double> m(p);
  if (!m.valid) return Status<double>::fail(Error::invalid_model);
  std::vector<MeasuredQuantity> q = measured_quantities(p);
  Prepared prep(p, q);
  if (!prep.ok) return Status<double>::fail(Error::invalid_model);
  std::vector<double> tol = tolerances_for(q, defaults, overrides);
  out.emplace(MeasuredSetup{m, std::move(q), std::move(prep), std::move(tol)});
  return Status<double>::success();
}

// ------------------------------------------------------------ the analysis

namespace {

// d(blade 1's pitch)/d(q) at every point (command x rotor azimuth) and
// d(phi)/d(q) of the exact mixer at every command, by dual numbers through
// the measured kinematics: theta(phi_c, theta_t; delta) at delta = 0 (the
// implicit function theorem at the nominal pose), phi(cmd; delta) likewise.
// The points' nominal pitch is the core's. Fails (not_converged,
// upper_rod_unreachable) where a command's pose or pitch cannot be solved.
Status<double> sensitivities(const measured::MeasuredSetup& setup, int ns, std::size_t na, const ThreadOptions& threads,
                             ToleranceReport& out) {
  // Named references, not a structured binding: clang before 16 cannot capture those in a lambda.
  const auto& m = setup.m;
  const auto& q = setup.q;
  const auto& prep = setup.prep;
  const std::size_t n = q.size(), nc = out.commands.size();
  std::vector<Status<double>> status(nc);
  parallel_for(nc, threads, [&](std::size_t c) {
    const EnvelopeCommand& ec = out.commands[c];
    const Geometry<Dual> g = prep.at<Dual>(nullptr, true);
    Vec3<Dual> x;
    if (!measured::solve_pose<Dual, double>(g, ec.phi.phi.data(), ec.pose.vec(), x)) {
      status[c] = Status<double>::fail(Error::not_converged);
      return;
    }
    for (std::size_t j = 0; j < na; ++j) {
      EnvelopePoint& pt = out.points[c * na + j];
      pt.command = int(c);
      pt.theta_t = Constants<double>::two_pi * double(j) / double(na);
      Dual th;
      BladePitch<double> nominal;
      if (!measured::blade_pitch<Dual>(g, x, pt.theta_t, 0, th) ||
          !blade_pitch(m, ec.pose, pt.theta_t, Closure::exact, nominal).ok()) {
        status[c] = Status<double>::fail(Error::upper_rod_unreachable, 1);
        return;
      }
      pt.pitch = nominal[0];
      for (std::size_t i = 0; i < n; ++i) out.sensitivity[(c * na + j) * n + i] = th.v[int(i)];
    }
    Dual ph[kMaxServos];
    if (!measured::mix_angles<Dual>(g, ec.command, ec.pose.vec(), ph)) {
      status[c] = Status<double>::fail(Error::not_converged);
      return;
    }
    for (int s = 0; s < ns; ++s)
      for (std::size_t i = 0; i < n; ++i)
        out.servo_sensitivity[(c * std::size_t(ns) + std::size_t(s)) * n + i] = ph[s].v[int(i)];
  });
  for (const Status<double>& s : status)
    if (!s.ok()) return s;
  return Status<double>::success();
}

// Per quantity i: its largest |d pitch / d q_i| over the points (pitch, at
// pitch_point), its largest |d phi_s / d q_i| per servo, the 2-sigma
// contribution 2 (t_i / sqrt 3) pitch and the worst case t_i pitch.
void quantity_summaries(const std::vector<MeasuredQuantity>& q, const std::vector<double>& tol, int ns,
                        ToleranceReport& out) {
  const std::size_t n = q.size(), nc = out.commands.size();
  out.quantities.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    QuantitySensitivity& r = out.quantities[i];
    r.quantity = q[i];
    r.tolerance = tol[i];
    r.sigma = tol[i] / std::sqrt(3.0);
    for (std::size_t pnt = 0; pnt < out.points.size(); ++pnt) {
      const double s = out.sensitivity[pnt * n + i];
      if (std::fabs(s) > r.pitch || r.pitch_point < 0) r.pitch = std::fabs(s), r.pitch_point = int(pnt), r.pitch_signed = s;
    }
    r.servo.assign(std::size_t(ns), 0);
    r.servo_command.assign(std::size_t(ns), 0);
    for (std::size_t c = 0; c < nc; ++c)
      for (int s = 0; s < ns; ++s) {
        const double v = std::fabs(out.servo_sensitivity[(c * std::size_t(ns) + std::size_t(s)) * n + i]);
        if (v > r.servo[std::size_t(s)]) r.servo[std::size_t(s)] = v, r.servo_command[std::size_t(s)] = int(c);
      }
    r.contribution = 2 * r.sigma * r.pitch;
    r.worst_case = r.tolerance * r.pitch;
  }
}

// Over the envelope: each point's worst case sum_i |S_i| t_i and RSS
// sqrt(sum_i S_i^2 sigma_i^2), their largest, and each servo's largest RSS
// of the exact mixer's angles over the commands.
void envelope_summaries(const std::vector<double>& tol, int ns, ToleranceReport& out) {
  const std::size_t n = tol.size(), nc = out.commands.size();
  for (std::size_t pnt = 0; pnt < out.points.size(); ++pnt) {
    EnvelopePoint& pt = out.points[pnt];
    double w = 0, v = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double s = out.sensitivity[pnt * n + i];
      w += std::fabs(s) * tol[i];
      v += s * s * out.quantities[i].sigma * out.quantities[i].sigma;
    }
    pt.worst_case = w;
    pt.rss = std::sqrt(v);
    if (w > out.worst_case || out.worst_case_point < 0) out.worst_case = w, out.worst_case_point = int(pnt);
    if (pt.rss > out.rss || out.rss_point < 0) out.rss = pt.rss, out.rss_point = int(pnt);
  }
  out.servo_rss.assign(std::size_t(ns), 0);
  for (std::size_t c = 0; c < nc; ++c)
    for (int s = 0; s < ns; ++s) {
      double v = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const double d = out.servo_sensitivity[(c * std::size_t(ns) + std::size_t(s)) * n + i];
        v += d * d * out.quantities[i].sigma * out.quantities[i].sigma;
      }
      out.servo_rss[std::size_t(s)] = std::max(out.servo_rss[std::size_t(s)], std::sqrt(v));
    }

}

// The ranking by contribution, each quantity's share of the variance, how
// many explain 90 % of it (dominant), the tolerance that meets `target` alone,
// and the tolerances (required) that the fewest largest quantities need for
// the whole to meet it: each of the first k brought to an equal share b of
// what the rest leave, b = sqrt((T^2 - rest) / k).
void rank_quantities(double target, ToleranceReport& out) {
  const std::size_t n = out.quantities.size();
  double total = 0;
  for (const QuantitySensitivity& r : out.quantities) total += r.contribution * r.contribution;
  out.ranking.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.ranking[i] = int(i);
  std::stable_sort(out.ranking.begin(), out.ranking.end(), [&](int a, int b) {
    return out.quantities[std::size_t(a)].contribution > out.quantities[std::size_t(b)].contribution;
  });
  double cum = 0;
  out.dominant = 0;
  for (int idx : out.ranking) {
    QuantitySensitivity& r = out.quantities[std::size_t(idx)];
    r.share = total > 0 ? r.contribution * r.contribution / total : 0;
    if (cum < 0.9) cum += r.share, ++out.dominant;
    r.required = r.tolerance;
    r.alone = r.contribution > 0 ? r.tolerance * target / r.contribution : 0;
  }
  const double T2 = target * target;
  double rest = total;
  int k = 0;
  // (A relative 1e-9 of slack: the required tolerances put back give rest = T^2 to rounding.)
  while (k < int(n) && rest > T2 * (1 + 1e-9)) {
    const double c = out.quantities[std::size_t(out.ranking[std::size_t(k)])].contribution;
    rest -= c * c;
    ++k;
  }
  out.to_improve = k;
  if (k > 0) {
    const double b = std::sqrt(std::max(0.0, T2 - std::max(0.0, rest)) / double(k));
    for (int j = 0; j < k; ++j) {
      QuantitySensitivity& r = out.quantities[std::size_t(out.ranking[std::size_t(j)])];
      if (r.contribution > 0) r.required = r.tolerance * b / r.contribution;
    }
  }

}

// Monte Carlo: uniform draws within the tolerances, the core's kinematics
// (track_pose from the nominal pose, else direct kinematics; the blade pitch's
// error at every point, wrapped to (-pi, pi]); a draw whose description is not
// valid or does not assemble counts as failed. Draw s has its own generator
// (seed, s), and the draws are summed in their order, block by block: the
// same seed gives the same bits on any number of threads.
void monte_carlo(const Params& p, const std::vector<MeasuredQuantity>& q, const std::vector<double>& tol,
                 const ToleranceOptions& o, std::size_t na, ToleranceReport& out) {
  const std::size_t n = q.size(), nc = out.commands.size();
  if (o.samples > 0) {
    const std::size_t np = out.points.size(), total = std::size_t(o.samples), block = 256;
    std::vector<double> sum(np, 0), sum2(np, 0), amax(np, 0), e(block * np);
    std::vector<char> ok(block);
    for (std::size_t b0 = 0; b0 < total; b0 += block) {
      const std::size_t nb = std::min(block, total - b0);
      parallel_for(nb, o.threads, [&](std::size_t k) {
        const std::size_t s = b0 + k;
        std::mt19937_64 rng(o.seed * 0x9E3779B97F4A7C15ull + std::uint64_t(s) * 0xD1B54A32D192ED03ull + 1);
        std::vector<double> delta(n);
        for (std::size_t i = 0; i < n; ++i) {
          std::uniform_real_distribution<double> u(-tol[i], tol[i]);
          delta[i] = tol[i] > 0 ? u(rng) : 0.0;
        }
        const Model<double> mp(perturbed_params(p, q, delta));
        double* ek = e.data() + k * np;
        ok[k] = mp.valid;
        for (std::size_t c = 0; ok[k] && c < nc; ++c) {
          const EnvelopeCommand& ec = out.commands[c];
          PlatePose<double> x;
          if (!track_pose(mp, ec.phi, ec.pose, x).ok() && !direct_kinematics(mp, ec.phi, x).ok()) {
            ok[k] = 0;
            break;
          }
          for (std::size_t j = 0; j < na; ++j) {
            BladePitch<double> th;
            const EnvelopePoint& pt = out.points[c * na + j];
            if (!blade_pitch(mp, x, pt.theta_t, Closure::exact, th).ok()) {
              ok[k] = 0;
              break;
            }
            ek[c * na + j] = std::remainder(th[0] - pt.pitch, Constants<double>::two_pi);
          }
        }
      });
      for (std::size_t k = 0; k < nb; ++k) {
        if (!ok[k]) {
          ++out.failed;
          continue;
        }
        ++out.samples;
        const double* ek = e.data() + k * np;
        for (std::size_t pnt = 0; pnt < np; ++pnt) {
          sum[pnt] += ek[pnt];
          sum2[pnt] += ek[pnt] * ek[pnt];
          amax[pnt] = std::max(amax[pnt], std::fabs(ek[pnt]));
        }
      }
    }
    if (out.samples > 1) {
      const double N = double(out.samples);
      for (std::size_t pnt = 0; pnt < np; ++pnt) {
        EnvelopePoint& pt = out.points[pnt];
        pt.mc_mean = sum[pnt] / N;
        pt.mc_sigma = std::sqrt(std::max(0.0, (sum2[pnt] - sum[pnt] * sum[pnt] / N) / (N - 1)));
        pt.mc_max = amax[pnt];
        if (pt.mc_sigma > out.mc_sigma || out.mc_point < 0) out.mc_sigma = pt.mc_sigma, out.mc_point = int(pnt);
        out.mc_max = std::max(out.mc_max, amax[pnt]);
      }
    }
  }
}

}  // namespace

Status<double> analyse_tolerances(const Params& p, const ToleranceOptions& o, ToleranceReport& out) {
  if (o.samples < 0) throw std::invalid_argument("samples must be >= 0");
  if (!(o.target > 0) || !std::isfinite(o.target)) throw std::invalid_argument("the target must be > 0");
  out = ToleranceReport{};
  std::optional<measured::MeasuredSetup> setup;
  if (const Status<double> s = measured::measured_setup(p, o.defaults, o.overrides, setup); !s.ok()) return s;
  // Named references, not a structured binding: clang before 16 cannot capture those in a lambda.
  const auto& q = setup->q;
  const auto& tol = setup->tol;
  const std::size_t n = q.size();
  const int ns = p.servo_count;
  out.target = o.target;
  if (o.commands.empty()) {
    out.commands = envelope_commands(p, o.envelope, &out.unreachable);
  } else {
    if (o.envelope.azimuths < 1) throw std::invalid_argument("envelope: every step count must be at least 1");
    out.commands = o.commands;
  }
  if (out.commands.empty()) return Status<double>::fail(Error::command_unreachable);
  const std::size_t nc = out.commands.size(), na = std::size_t(o.envelope.azimuths);
  out.points.resize(nc * na);
  out.sensitivity.assign(nc * na * n, 0);
  out.servo_sensitivity.assign(nc * std::size_t(ns) * n, 0);

  if (const Status<double> s = sensitivities(*setup, ns, na, o.threads, out); !s.ok()) return s;
  quantity_summaries(q, tol, ns, out);
  envelope_summaries(tol, ns, out);
  rank_quantities(o.target, out);
  monte_carlo(p, q, tol, o, na, out);
  return Status<double>::success();
}

// ------------------------------------------------------------ at given servo angles

std::vector<EnvelopeCommand> servo_angle_commands(const Params& p, const std::vector<PitchCommand<double>>& commands,
                                                  const std::vector<ServoAngles<double>>& phi, long* failed) {
  const Model<double> m(p);
  std::vector<EnvelopeCommand> out;
  long left = 0;
  if (!m.valid || commands.size() != phi.size()) {
    if (failed) *failed = long(commands.size());
    return out;
  }
  for (std::size_t k = 0; k < commands.size(); ++k) {
    EnvelopeCommand ec;
    ec.command = commands[k];
    ec.collective = commands[k].collective;
    ec.phi = phi[k];
    // Continued from the exact mixer's pose of the command where it has one.
    PlatePose<double> seed{};
    ServoAngles<double> exact;
    const bool mixed = mix(m, commands[k], Closure::exact, exact, &seed).ok();
    PlatePose<double> x;
    if (!(mixed && track_pose(m, phi[k], seed, x).ok()) && !direct_kinematics(m, phi[k], x).ok()) {
      ++left;
      continue;
    }
    ec.pose = x;
    out.push_back(ec);
  }
  if (failed) *failed = left;
  return out;
}

Status<double> stack_uncertainty(const Params& p, const StackSetup& s, const std::vector<PitchCommand<double>>& commands,
                                 const ToleranceOptions& o, ToleranceReport& out) {
  std::vector<ServoAngles<double>> phi(commands.size());
  for (std::size_t k = 0; k < commands.size(); ++k) stack_servo_angles(s, commands[k], phi[k]);
  ToleranceOptions a = o;
  long failed = 0;
  a.commands = servo_angle_commands(p, commands, phi, &failed);
  const Status<double> st = analyse_tolerances(p, a, out);
  out.unreachable = failed;
  return st;
}

}  // namespace swashplate
