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

namespace {

double azimuth_of(const Vec3<double>& v) { return std::atan2(-v[2], v[0]); }

}  // namespace

std::vector<MeasuredQuantity> measured_quantities(const Params& p) {
  std::vector<MeasuredQuantity> out;
  auto add = [&](std::string table, const char* name, QuantityEffect e, QuantityKind k, int servo, double nominal) {
    MeasuredQuantity q;
    q.key = table + "." + name;
    q.name = name;
    q.effect = e;
    q.kind = k;
    q.servo = servo;
    q.nominal = nominal;
    q.unit = k == QuantityKind::length ? "m" : "rad";
    out.push_back(q);
  };
  const double eps = 1e-9;
  for (int i = 0; i < p.servo_count; ++i) {
    const ServoDescription<double>& s = p.servo[i];
    const std::string t = "servo" + std::to_string(i + 1);
    const double dist = std::hypot(s.pivot[0], s.pivot[2]);
    const Vec3<double> normal = s.arm - s.axis.dot(s.arm) * s.axis;
    const double ball_r = std::hypot(s.ball[0], s.ball[2]);
    add(t, "azimuth", QuantityEffect::servo_azimuth, QuantityKind::angle, i, dist > eps ? azimuth_of(s.pivot) : 0);
    if (dist > eps) add(t, "distance", QuantityEffect::servo_distance, QuantityKind::length, i, dist);
    add(t, "height", QuantityEffect::servo_height, QuantityKind::length, i, s.pivot[1]);
    add(t, "neutral", QuantityEffect::servo_neutral, QuantityKind::neutral, i, 0.0);
    add(t, "arm_length", QuantityEffect::arm_length, QuantityKind::length, i, normal.norm());
    if (ball_r > eps) {
      add(t, "ball_radius", QuantityEffect::ball_radius, QuantityKind::length, i, ball_r);
      add(t, "ball_azimuth", QuantityEffect::ball_azimuth, QuantityKind::angle, i, azimuth_of(s.ball));
    }
    add(t, "ball_height", QuantityEffect::ball_height, QuantityKind::length, i, s.ball[1]);
    add(t, "rod", QuantityEffect::rod, QuantityKind::length, i, s.rod);
  }
  const BladeDescription<double>& b = p.rotor.blade;
  const Vec3<double> horn_normal = b.horn - b.feathering_axis.dot(b.horn) * b.feathering_axis;
  const double ring_r = std::hypot(b.ring_ball[0], b.ring_ball[2]);
  add("rotor", "horn_length", QuantityEffect::horn_length, QuantityKind::length, -1, horn_normal.norm());
  add("rotor", "horn_offset", QuantityEffect::horn_offset, QuantityKind::length, -1, b.feathering_axis.dot(b.horn));
  if (ring_r > eps) {
    add("rotor", "ring_ball_radius", QuantityEffect::ring_ball_radius, QuantityKind::length, -1, ring_r);
    add("rotor", "ring_ball_azimuth", QuantityEffect::ring_ball_azimuth, QuantityKind::angle, -1,
        azimuth_of(b.ring_ball));
  }
  add("rotor", "link", QuantityEffect::link, QuantityKind::length, -1, b.link);
  add("rotor", "hub_height", QuantityEffect::hub_height, QuantityKind::length, -1, p.rotor.hub_height);
  add("rotor", "guide_azimuth", QuantityEffect::guide_azimuth, QuantityKind::angle, -1, p.plate.guide_azimuth);
  if (p.rotor.ring_yaw == RingYaw::driver)
    add("rotor", "driver_azimuth", QuantityEffect::driver_azimuth, QuantityKind::angle, -1, p.rotor.driver_azimuth);
  return out;
}

Params perturbed_params(const Params& p, const std::vector<MeasuredQuantity>& q, const std::vector<double>& delta) {
  if (q.size() != delta.size()) throw std::invalid_argument("perturbed_params: one delta per quantity");
  const Geometry<double> nominal = measured::geometry_of<double>(p);
  Geometry<double> g = nominal;
  Params o = p;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double d = delta[i];
    if (d == 0) continue;
    const int s = q[i].servo;
    // The arm's centre of mass turns with the servo and with the arm.
    if (q[i].effect == QuantityEffect::servo_azimuth) o.servo[s].com = measured::rot_y<double>(d, o.servo[s].com);
    if (q[i].effect == QuantityEffect::servo_neutral)
      o.servo[s].com = measured::rot<double>(g.servo[s].axis, d, o.servo[s].com);
    measured::apply<double>(g, nominal, q[i], d);
  }
  for (int i = 0; i < p.servo_count; ++i) {
    o.servo[i].pivot = g.servo[i].pivot;
    o.servo[i].axis = g.servo[i].axis;
    o.servo[i].arm = g.servo[i].arm;
    o.servo[i].ball = g.servo[i].ball;
    o.servo[i].rod = g.servo[i].rod;
  }
  o.plate.guide_azimuth = g.psi_g;
  o.rotor.hub_height = g.H_R;
  o.rotor.driver_azimuth = g.psi_d;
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
      std::string keys;
      for (const MeasuredQuantity& x : q) keys += (keys.empty() ? "" : ", ") + x.key;
      throw std::invalid_argument("tolerance for '" + o.key +
                                  "': no such quantity (a key, a key's name after the dot, or length, angle, "
                                  "neutral; this description has: " +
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

Status<double> analyse_tolerances(const Params& p, const ToleranceOptions& o, ToleranceReport& out) {
  if (o.samples < 0) throw std::invalid_argument("samples must be >= 0");
  if (!(o.target > 0) || !std::isfinite(o.target)) throw std::invalid_argument("the target must be > 0");
  out = ToleranceReport{};
  std::optional<measured::MeasuredSetup> setup;
  if (const Status<double> s = measured::measured_setup(p, o.defaults, o.overrides, setup); !s.ok()) return s;
  const auto& [m, q, prep, tol] = *setup;
  const std::size_t n = q.size();
  const int ns = p.servo_count;
  out.target = o.target;
  out.commands = envelope_commands(p, o.envelope, &out.unreachable);
  if (out.commands.empty()) return Status<double>::fail(Error::command_unreachable);
  const std::size_t nc = out.commands.size(), na = std::size_t(o.envelope.azimuths);
  out.points.resize(nc * na);
  out.sensitivity.assign(nc * na * n, 0);
  out.servo_sensitivity.assign(nc * std::size_t(ns) * n, 0);

  // Sensitivities, command by command.
  std::vector<Status<double>> status(nc);
  parallel_for(nc, o.threads, [&](std::size_t c) {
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

  // Per quantity: sensitivities and contributions.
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
  // Over the envelope.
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

  // Ranking, shares and the precision each must be measured to.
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
    r.alone = r.contribution > 0 ? r.tolerance * o.target / r.contribution : 0;
  }
  const double T2 = o.target * o.target;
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

  // Monte Carlo: uniform draws within the tolerances, the core's kinematics.
  // Draw s has its own generator (seed, s), and the draws are summed in their
  // order, block by block: the same seed gives the same bits on any number of threads.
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
  return Status<double>::success();
}

}  // namespace swashplate
