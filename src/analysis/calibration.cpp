// Calibration from pitch-gauge readings (analysis/calibration.hpp,
// docs/calibration.md): Ceres' Levenberg-Marquardt on the readings' misfit
// with the tolerances as priors, its covariance, outliers by leave-one-out
// residuals, and the next readings by the drop of the envelope's variance.
#include "swashplate/analysis/calibration.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>

#include "measured_kinematics.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/core/rotor_kinematics.hpp"

namespace swashplate {

using measured::Dual;
using measured::Geometry;
using measured::Prepared;

namespace {

// Blade pitch and its derivatives in every quantity's slot (and the servo angles').
bool reading_pitch(const Prepared& prep, const std::vector<double>& delta, const ServoAngles<double>& phi,
                   double theta_t, int blade, Vec3<double>& seed, Dual& theta) {
  const Geometry<Dual> g = prep.at<Dual>(delta.data(), true);
  Dual ph[kMaxServos];
  for (int i = 0; i < g.servo_count; ++i) ph[i] = Dual(phi[i], measured::kPhiSlot + i);
  Vec3<Dual> x;
  if (!measured::solve_pose<Dual, Dual>(g, ph, seed, x)) return false;
  if (!measured::blade_pitch<Dual>(g, x, theta_t, blade, theta)) return false;
  seed = measured::value(x);  // the next evaluation starts from here
  return true;
}

// One reading's normalised residual (theta + g - y) / sigma, with its exact Jacobian.
class ReadingCost final : public ceres::CostFunction {
 public:
  ReadingCost(const Prepared& prep, const std::vector<int>& fitted, const PitchReading& r, double sigma,
              const Vec3<double>& seed, bool gauge)
      : prep_(prep), fitted_(fitted), r_(r), w_(1 / sigma), seed_(seed), gauge_(gauge) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(int(fitted.size()));
    if (gauge) mutable_parameter_block_sizes()->push_back(1);
  }

  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    std::vector<double> delta(prep_.q.size(), 0.0);
    for (std::size_t k = 0; k < fitted_.size(); ++k) delta[std::size_t(fitted_[k])] = x[0][k];
    Vec3<double> seed = seed_;
    Dual th;
    if (!reading_pitch(prep_, delta, r_.phi, r_.theta_t, r_.blade, seed, th)) return false;
    const double g = gauge_ ? x[1][0] : 0.0;
    residual[0] = (th.a + g - r_.pitch) * w_;
    if (!std::isfinite(residual[0])) return false;
    if (jacobians) {
      if (jacobians[0])
        for (std::size_t k = 0; k < fitted_.size(); ++k) jacobians[0][k] = th.v[fitted_[k]] * w_;
      if (gauge_ && jacobians[1]) jacobians[1][0] = w_;
    }
    return true;
  }

 private:
  const Prepared& prep_;
  const std::vector<int>& fitted_;
  PitchReading r_;
  double w_;
  Vec3<double> seed_;
  bool gauge_;
};

// The priors delta_k / s_k (a block of n residuals), or g / s_g.
class PriorCost final : public ceres::CostFunction {
 public:
  explicit PriorCost(std::vector<double> sd) : sd_(std::move(sd)) {
    set_num_residuals(int(sd_.size()));
    mutable_parameter_block_sizes()->push_back(int(sd_.size()));
  }
  bool Evaluate(double const* const* x, double* residual, double** jacobians) const override {
    const std::size_t n = sd_.size();
    for (std::size_t k = 0; k < n; ++k) residual[k] = x[0][k] / sd_[k];
    if (jacobians && jacobians[0])
      for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = 0; b < n; ++b) jacobians[0][a * n + b] = a == b ? 1 / sd_[a] : 0.0;
    return true;
  }

 private:
  std::vector<double> sd_;
};

// Indices of the quantities `fit` selects (every quantity when empty; those of zero tolerance never).
std::vector<int> select_fitted(const std::vector<MeasuredQuantity>& q, const std::vector<double>& tol,
                               const std::vector<std::string>& fit) {
  std::vector<char> on(q.size(), fit.empty() ? 1 : 0);
  for (const std::string& f : fit) {
    bool matched = false;
    for (std::size_t i = 0; i < q.size(); ++i)
      if (f == q[i].key || f == q[i].name || f == to_string(q[i].kind)) on[i] = 1, matched = true;
    if (!matched) {
      const std::string renamed = renamed_quantity_key(f);
      throw std::invalid_argument("fit: '" + f + "' matches no quantity of this description" +
                                  (renamed.empty() ? std::string() : "; did you mean '" + renamed + "'?"));
    }
  }
  std::vector<int> idx;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (on[i] && tol[i] > 0) idx.push_back(int(i));
  return idx;
}

// The envelope's sensitivities s_p (every quantity) at delta, with the
// servo angles of the exact mixer of the description at delta, and the
// candidates' rows (fitted quantities, then the gauge's 1) and sigmas.
struct Design {
  std::vector<Eigen::VectorXd> s;          // per envelope point, every quantity
  std::vector<SuggestedReading> candidate;
  std::vector<Eigen::VectorXd> row;        // per candidate: fitted quantities (+ gauge)
  std::vector<double> sigma;               // per candidate
};

Status<double> design(const Params& p, const Prepared& prep, const std::vector<double>& delta,
                      const std::vector<int>& fitted, bool gauge, const CalibrationOptions& o, Design& d) {
  const Params pc = perturbed_params(p, prep.q, delta);
  const Model<double> mc(pc);
  if (!mc.valid) return Status<double>::fail(Error::invalid_model);
  long unreachable = 0;
  const std::vector<EnvelopeCommand> cmds = envelope_commands(pc, o.envelope, &unreachable);
  if (cmds.empty()) return Status<double>::fail(Error::command_unreachable);
  const std::size_t n = prep.q.size(), nf = fitted.size() + (gauge ? 1 : 0);
  const Geometry<Dual> g = prep.at<Dual>(delta.data(), true);
  const int na = o.envelope.azimuths;
  for (const EnvelopeCommand& c : cmds) {
    Dual ph[kMaxServos];
    for (int i = 0; i < g.servo_count; ++i) ph[i] = Dual(c.phi[i], measured::kPhiSlot + i);
    Vec3<Dual> x;
    if (!measured::solve_pose<Dual, Dual>(g, ph, c.pose.vec(), x)) return Status<double>::fail(Error::not_converged);
    for (int j = 0; j < na; ++j) {
      const double tt = Constants<double>::two_pi * double(j) / double(na);
      Dual th;
      if (!measured::blade_pitch<Dual>(g, x, tt, 0, th)) return Status<double>::fail(Error::upper_rod_unreachable, 1);
      Eigen::VectorXd s(n);
      for (std::size_t i = 0; i < n; ++i) s[Eigen::Index(i)] = th.v[int(i)];
      d.s.push_back(s);
    }
    for (int k = 0; k < 4; ++k) {
      const double tt = Constants<double>::half_pi * k;
      Dual th;
      if (!measured::blade_pitch<Dual>(g, x, tt, 0, th)) continue;
      SuggestedReading r;
      r.command = c;
      r.phi = c.phi;
      r.theta_t = tt;
      Eigen::VectorXd row(nf);
      for (std::size_t a = 0; a < fitted.size(); ++a) row[Eigen::Index(a)] = th.v[fitted[a]];
      if (gauge) row[Eigen::Index(nf - 1)] = 1;
      double v = o.noise * o.noise;
      for (int i = 0; i < g.servo_count; ++i) {
        const double dp = th.v[measured::kPhiSlot + i];
        v += dp * dp * o.servo_noise * o.servo_noise;
      }
      d.candidate.push_back(r);
      d.row.push_back(row);
      d.sigma.push_back(std::sqrt(v));
    }
  }
  return Status<double>::success();
}

// max_p 2 sqrt(var_p): var_p = s_f^T P s_f + sum over the unfitted of s_i^2 s_i0^2.
double envelope_2sigma(const Design& d, const Eigen::MatrixXd& P, const std::vector<int>& fitted,
                       const std::vector<double>& prior_all) {
  std::vector<char> is_fit(prior_all.size(), 0);
  for (int i : fitted) is_fit[std::size_t(i)] = 1;
  double worst = 0;
  for (const Eigen::VectorXd& s : d.s) {
    Eigen::VectorXd sf = Eigen::VectorXd::Zero(P.rows());
    for (std::size_t a = 0; a < fitted.size(); ++a) sf[Eigen::Index(a)] = s[fitted[a]];
    double v = sf.dot(P * sf);
    for (std::size_t i = 0; i < prior_all.size(); ++i)
      if (!is_fit[i]) v += s[Eigen::Index(i)] * s[Eigen::Index(i)] * prior_all[i] * prior_all[i];
    worst = std::max(worst, 2 * std::sqrt(std::max(0.0, v)));
  }
  return worst;
}

// The candidate whose reading lowers sum_p var_p most; P updated by it.
int pick(const Design& d, Eigen::MatrixXd& P, const std::vector<int>& fitted, double& sd) {
  // S_f: the envelope's rows restricted to the fitted quantities (the gauge's column 0).
  const Eigen::Index nf = P.rows();
  Eigen::MatrixXd Sf = Eigen::MatrixXd::Zero(Eigen::Index(d.s.size()), nf);
  for (std::size_t p = 0; p < d.s.size(); ++p)
    for (std::size_t a = 0; a < fitted.size(); ++a) Sf(Eigen::Index(p), Eigen::Index(a)) = d.s[p][fitted[a]];
  int best = -1;
  double best_gain = -1;
  for (std::size_t c = 0; c < d.row.size(); ++c) {
    const Eigen::VectorXd Pj = P * d.row[c];
    const double denom = d.sigma[c] * d.sigma[c] + d.row[c].dot(Pj);
    const double gain = (Sf * Pj).squaredNorm() / denom;
    if (gain > best_gain) best_gain = gain, best = int(c);
  }
  if (best < 0) return -1;
  const Eigen::VectorXd Pj = P * d.row[std::size_t(best)];
  const double v = d.row[std::size_t(best)].dot(Pj);
  sd = std::sqrt(v + d.sigma[std::size_t(best)] * d.sigma[std::size_t(best)]);
  P -= Pj * Pj.transpose() / (d.sigma[std::size_t(best)] * d.sigma[std::size_t(best)] + v);
  return best;
}

// The next reading to take (pick's: the one that lowers the envelope most),
// its sd and the envelope's 2 sigma after it, P updated as if it were taken.
// False when no candidate is left.
bool next_reading(const Design& d, Eigen::MatrixXd& P, const std::vector<int>& fitted,
                  const std::vector<double>& prior_all, SuggestedReading& r) {
  double sd = 0;
  const int c = pick(d, P, fitted, sd);
  if (c < 0) return false;
  r = d.candidate[std::size_t(c)];
  r.sd = sd;
  r.envelope = envelope_2sigma(d, P, fitted, prior_all);
  return true;
}

void check_options(const CalibrationOptions& o) {
  if (!(o.noise > 0) || !std::isfinite(o.noise)) throw std::invalid_argument("noise must be > 0");
  if (!(o.servo_noise >= 0) || !std::isfinite(o.servo_noise)) throw std::invalid_argument("servo_noise must be >= 0");
  if (!(o.gauge_offset_prior > 0) || !std::isfinite(o.gauge_offset_prior))
    throw std::invalid_argument("gauge_offset_prior must be > 0");
  if (!(o.outlier_sigma > 0)) throw std::invalid_argument("outlier_sigma must be > 0");
  if (o.suggestions < 0) throw std::invalid_argument("suggestions must be >= 0");
  if (o.max_iterations < 1) throw std::invalid_argument("max_iterations must be >= 1");
  if (!(o.target > 0)) throw std::invalid_argument("target must be > 0");
}

}  // namespace

namespace {

// The state of one calibration: what the readings and options fix (the
// fitted quantities, their priors, each reading's nominal pose and sigma) and
// what the fit changes (the readings still in it, the estimates, the gauge
// offset, their covariance P and the normalised data Jacobian J).
struct Fit {
  Fit(const Params& p_, const Prepared& prep_, const std::vector<PitchReading>& readings_, const CalibrationOptions& o_,
      const std::vector<int>& fitted_, const std::vector<double>& tol)
      : p(p_), prep(prep_), readings(readings_), o(o_), fitted(fitted_), nf(fitted_.size()), gauge(o_.gauge_offset),
        nu(Eigen::Index(fitted_.size() + (o_.gauge_offset ? 1 : 0))), nr(readings_.size()), max_out(readings_.size() / 3) {
    prior_all.resize(tol.size());
    for (std::size_t i = 0; i < tol.size(); ++i) prior_all[i] = tol[i] / std::sqrt(3.0);
  }
  const Params& p;
  const Prepared& prep;
  const std::vector<PitchReading>& readings;
  const CalibrationOptions& o;
  const std::vector<int>& fitted;
  const std::size_t nf;
  const bool gauge;
  const Eigen::Index nu;
  const std::size_t nr, max_out;  // at most a third of the readings are flagged
  std::vector<double> prior_all, prior_fit;  // s_i = t_i / sqrt 3: every quantity, the fitted ones
  std::vector<Vec3<double>> seeds;           // each reading's nominal pose
  std::vector<double> sigma;                 // sigma_j
  std::vector<char> active;                  // the readings fitted (not flagged)
  std::vector<double> delta_fit, delta_all;  // the estimates: fitted, every quantity
  double g = 0;                              // the gauge offset
  Eigen::MatrixXd P, J;
};

// Each reading at the nominal description: its pose (the seed of its
// evaluations), prediction and sigma_j^2 = noise^2 + sum_i (d theta/d phi_i)^2
// servo_noise^2. Throws std::invalid_argument for a blade outside the rotor;
// fails with the direct kinematics' error (index: the reading) or
// upper_rod_unreachable.
Status<double> nominal_readings(const Model<double>& m, Fit& f, CalibrationResult& out) {
  const Params& p = f.p;
  const Prepared& prep = f.prep;
  const std::vector<PitchReading>& readings = f.readings;
  const CalibrationOptions& o = f.o;
  const std::size_t nr = f.nr;
  std::vector<Vec3<double>>& seeds = f.seeds;
  std::vector<double>& sigma = f.sigma;
  seeds.resize(nr);
  sigma.resize(nr);
  out.readings.resize(nr);
  const std::vector<double> zero(prep.q.size(), 0.0);
  for (std::size_t j = 0; j < nr; ++j) {
    const PitchReading& r = readings[j];
    if (r.blade < 0 || r.blade >= p.rotor.blades)
      throw std::invalid_argument("reading " + std::to_string(j + 1) + ": blade " + std::to_string(r.blade + 1) +
                                  " of a " + std::to_string(p.rotor.blades) + "-blade rotor");
    PlatePose<double> x;
    const Status<double> s = direct_kinematics(m, r.phi, x);
    if (!s.ok()) return Status<double>::fail(s.error, int(std::min<std::size_t>(j + 1, 127)), s.amount);
    seeds[j] = x.vec();
    Vec3<double> seed = seeds[j];
    Dual th;
    if (!reading_pitch(prep, zero, r.phi, r.theta_t, r.blade, seed, th))
      return Status<double>::fail(Error::upper_rod_unreachable, r.blade + 1);
    double v = o.noise * o.noise;
    for (int i = 0; i < p.servo_count; ++i) v += th.v[measured::kPhiSlot + i] * th.v[measured::kPhiSlot + i] * o.servo_noise * o.servo_noise;
    sigma[j] = std::sqrt(v);
    out.readings[j].nominal = th.a;
    out.readings[j].sigma = sigma[j];
  }

  return Status<double>::success();
}

// The fit of the active readings from zero: Ceres' Levenberg-Marquardt on
// the readings' residuals and the priors (dense QR), then the covariance of
// the estimates and the gauge offset at the solution (dense SVD) into P, and
// the estimates into delta_all. Fails with not_converged when the solution
// or its covariance is not usable.
Status<double> solve(Fit& f, CalibrationResult& out) {
  const Prepared& prep = f.prep;
  const std::vector<PitchReading>& readings = f.readings;
  const CalibrationOptions& o = f.o;
  const std::vector<int>& fitted = f.fitted;
  const std::size_t nf = f.nf, nr = f.nr;
  const bool gauge = f.gauge;
  const Eigen::Index nu = f.nu;
  std::vector<double>& delta_fit = f.delta_fit;
  double& g = f.g;
  Eigen::MatrixXd& P = f.P;
  std::fill(delta_fit.begin(), delta_fit.end(), 0.0);
  g = 0;
  ceres::Problem problem;
  std::vector<double*> blocks{delta_fit.data()};
  if (gauge) blocks.push_back(&g);
  problem.AddResidualBlock(new PriorCost(f.prior_fit), nullptr, delta_fit.data());
  if (gauge) problem.AddResidualBlock(new PriorCost({o.gauge_offset_prior}), nullptr, &g);
  {
    for (std::size_t j = 0; j < nr; ++j) {
      if (!f.active[j]) continue;
      auto* cost = new ReadingCost(prep, fitted, readings[j], f.sigma[j], f.seeds[j], gauge);
      if (gauge) problem.AddResidualBlock(cost, nullptr, delta_fit.data(), &g);
      else problem.AddResidualBlock(cost, nullptr, delta_fit.data());
    }
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = 1e-14;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-14;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    out.iterations = int(summary.iterations.size());
    out.termination = ceres::TerminationTypeToString(summary.termination_type);
    if (!summary.IsSolutionUsable()) return Status<double>::fail(Error::not_converged, 0, summary.final_cost);

    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (double* a : blocks)
      for (double* b : blocks) pairs.emplace_back(a, b);
    if (!cov.Compute(pairs, &problem)) return Status<double>::fail(Error::not_converged);
    P.setZero();
    const Eigen::Index nfi = Eigen::Index(nf);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> B(nfi, nfi);
    cov.GetCovarianceBlock(delta_fit.data(), delta_fit.data(), B.data());
    P.topLeftCorner(nfi, nfi) = B;
    if (gauge) {
      double gg = 0;
      cov.GetCovarianceBlock(&g, &g, &gg);
      P(nu - 1, nu - 1) = gg;
      std::vector<double> dg(nf);
      cov.GetCovarianceBlock(delta_fit.data(), &g, dg.data());
      for (std::size_t a = 0; a < nf; ++a) P(Eigen::Index(a), nu - 1) = P(nu - 1, Eigen::Index(a)) = dg[a];
    }
  }
  std::fill(f.delta_all.begin(), f.delta_all.end(), 0.0);
  for (std::size_t a = 0; a < nf; ++a) f.delta_all[std::size_t(fitted[a])] = delta_fit[a];
  return Status<double>::success();
}

// Each reading's prediction, residual and leave-one-out z at the estimates:
// J_j = d theta_j / d (delta, g) / sigma_j, leverage h = J_j P J_j^T, z =
// r / (sigma sqrt(1 - h)) for a fitted reading, r / (sigma sqrt(1 + h)) for a
// flagged one. Fails with not_converged where a reading's pose is lost.
Status<double> residuals(Fit& st, CalibrationResult& out) {
  const Prepared& prep = st.prep;
  const std::vector<PitchReading>& readings = st.readings;
  const std::vector<int>& fitted = st.fitted;
  const std::size_t nf = st.nf, nr = st.nr;
  const bool gauge = st.gauge;
  const Eigen::Index nu = st.nu;
  const std::vector<Vec3<double>>& seeds = st.seeds;
  const std::vector<double>& sigma = st.sigma;
  const std::vector<char>& active = st.active;
  const std::vector<double>& delta_all = st.delta_all;
  const double g = st.g;
  const Eigen::MatrixXd& P = st.P;
  Eigen::MatrixXd& J = st.J;
  J.resize(Eigen::Index(nr), nu);
  for (std::size_t j = 0; j < nr; ++j) {
    Vec3<double> seed = seeds[j];
    Dual th;
    const PitchReading& r = readings[j];
    if (!reading_pitch(prep, delta_all, r.phi, r.theta_t, r.blade, seed, th))
      return Status<double>::fail(Error::not_converged, int(std::min<std::size_t>(j + 1, 127)));
    ReadingFit& f = out.readings[j];
    f.predicted = th.a + g;
    f.residual = r.pitch - f.predicted;
    for (std::size_t a = 0; a < nf; ++a) J(Eigen::Index(j), Eigen::Index(a)) = th.v[fitted[a]] / sigma[j];
    if (gauge) J(Eigen::Index(j), nu - 1) = 1 / sigma[j];
    const double h = J.row(Eigen::Index(j)).dot(P * J.row(Eigen::Index(j)).transpose());
    f.outlier = !active[j];
    f.z = active[j] ? f.residual / (sigma[j] * std::sqrt(std::max(1e-12, 1 - h)))
                    : f.residual / (sigma[j] * std::sqrt(1 + h));
  }
  return Status<double>::success();
}

// The fitted reading with the largest |z| beyond outlier_sigma (-1: none),
// and how many are flagged already.
int worst_reading(const Fit& f, const CalibrationResult& out, long& flagged) {
  const std::size_t nr = f.nr;
  const std::vector<char>& active = f.active;
  flagged = 0;
  for (std::size_t j = 0; j < nr; ++j) flagged += !active[j];
  int worst = -1;
  for (std::size_t j = 0; j < nr; ++j)
    if (active[j] && std::fabs(out.readings[j].z) > f.o.outlier_sigma &&
        (worst < 0 || std::fabs(out.readings[j].z) > std::fabs(out.readings[std::size_t(worst)].z)))
      worst = int(j);
  return worst;
}

// What the readings determine: the residuals' RMS and chi^2 over the fitted
// readings; the singular values of the data Jacobian scaled by the priors
// (rank: those >= 1, the condition number); the unknowns the readings cannot
// tell apart (columns of that Jacobian the readings see, norm >= 0.1, and
// parallel within |cos| > 0.99, grouped by union-find).
void identifiability(const Fit& f, CalibrationResult& out) {
  const std::size_t nf = f.nf, nr = f.nr;
  const bool gauge = f.gauge;
  const Eigen::Index nu = f.nu;
  const std::vector<double>& sigma = f.sigma;
  const std::vector<double>& prior_fit = f.prior_fit;
  const std::vector<char>& active = f.active;
  const Eigen::MatrixXd& J = f.J;
  const CalibrationOptions& o = f.o;
  double ss = 0, chi = 0;
  long used = 0;
  std::vector<Eigen::Index> rows;
  for (std::size_t j = 0; j < nr; ++j)
    if (active[j]) {
      ss += out.readings[j].residual * out.readings[j].residual;
      chi += std::pow(out.readings[j].residual / sigma[j], 2);
      ++used;
      rows.push_back(Eigen::Index(j));
    }
  out.rms = used ? std::sqrt(ss / double(used)) : 0;
  out.chi2 = chi;
  if (!rows.empty() && nu > 0) {
    Eigen::MatrixXd Js(Eigen::Index(rows.size()), nu);
    for (std::size_t k = 0; k < rows.size(); ++k) Js.row(Eigen::Index(k)) = J.row(rows[k]);
    for (std::size_t a = 0; a < nf; ++a) Js.col(Eigen::Index(a)) *= prior_fit[a];
    if (gauge) Js.col(nu - 1) *= o.gauge_offset_prior;
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Js);
    const Eigen::VectorXd sv = svd.singularValues();
    for (Eigen::Index k = 0; k < sv.size(); ++k) {
      out.singular_values.push_back(sv[k]);
      if (sv[k] >= 1) ++out.rank;
    }
    // J_s has min(rows, unknowns) singular values; the rest are zero.
    const double smin = sv.size() < nu ? 0.0 : sv[sv.size() - 1];
    out.condition = smin > 0 ? sv[0] / smin : 1e300;
    // Unknowns the readings cannot tell apart: columns of J_s that the
    // readings see (norm >= 0.1: at least a tenth of the prior's effect) and
    // that are parallel to within |cos| > 0.99 (union-find over the pairs).
    const Eigen::VectorXd norm = Js.colwise().norm();
    std::vector<int> parent(static_cast<std::size_t>(nu));
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int a) {
      while (parent[std::size_t(a)] != a) a = parent[std::size_t(a)] = parent[std::size_t(parent[std::size_t(a)])];
      return a;
    };
    std::vector<char> grouped(static_cast<std::size_t>(nu), 0);
    for (Eigen::Index a = 0; a < nu; ++a)
      for (Eigen::Index b = a + 1; b < nu; ++b) {
        if (norm[a] < 0.1 || norm[b] < 0.1) continue;
        if (std::fabs(Js.col(a).dot(Js.col(b))) > 0.99 * norm[a] * norm[b]) {
          parent[std::size_t(find(int(a)))] = find(int(b));
          grouped[std::size_t(a)] = grouped[std::size_t(b)] = 1;
        }
      }
    for (Eigen::Index a = 0; a < nu; ++a) {
      if (!grouped[std::size_t(a)] || find(int(a)) != int(a)) continue;
      std::vector<int> grp;
      for (Eigen::Index b = 0; b < nu; ++b)
        if (grouped[std::size_t(b)] && find(int(b)) == int(a)) grp.push_back(int(b));
      out.indistinguishable.push_back(grp);
    }
  }
}

// The estimates with their sd (sqrt of P's diagonal; determined: below 0.9
// of the prior's), the correlations, the gauge offset and the calibrated
// description (the estimates typed into the measured form).
void estimates(const Fit& f, const std::vector<MeasuredQuantity>& q, const std::vector<double>& tol,
               CalibrationResult& out) {
  const std::vector<int>& fitted = f.fitted;
  const std::size_t nf = f.nf;
  const bool gauge = f.gauge;
  const Eigen::Index nu = f.nu;
  const std::vector<double>& prior_all = f.prior_all;
  const std::vector<double>& delta_fit = f.delta_fit;
  const Eigen::MatrixXd& P = f.P;
  for (std::size_t a = 0; a < nf; ++a) {
    CalibrationEstimate e;
    const std::size_t i = std::size_t(fitted[a]);
    e.quantity = q[i];
    e.tolerance = tol[i];
    e.prior_sd = prior_all[i];
    e.delta = delta_fit[a];
    e.sd = std::sqrt(std::max(0.0, P(Eigen::Index(a), Eigen::Index(a))));
    e.determined = e.sd < 0.9 * e.prior_sd;
    out.estimates.push_back(e);
    if (!e.determined) out.undetermined.push_back(int(a));
  }
  out.correlation.assign(nf * nf, 0.0);
  for (std::size_t a = 0; a < nf; ++a)
    for (std::size_t b = 0; b < nf; ++b) {
      const double d = std::sqrt(P(Eigen::Index(a), Eigen::Index(a)) * P(Eigen::Index(b), Eigen::Index(b)));
      out.correlation[a * nf + b] = d > 0 ? P(Eigen::Index(a), Eigen::Index(b)) / d : (a == b ? 1.0 : 0.0);
    }
  out.gauge_offset = f.g;
  out.gauge_sd = gauge ? std::sqrt(std::max(0.0, P(nu - 1, nu - 1))) : 0;
  out.calibrated = perturbed_params(f.p, q, f.delta_all);
}

// The envelope's 2-sigma pitch uncertainty before (the priors) and after
// (P), and the next readings that lower it most, at the estimates.
Status<double> uncertainty_left(const Fit& f, CalibrationResult& out) {
  const std::vector<int>& fitted = f.fitted;
  const std::size_t nf = f.nf;
  const bool gauge = f.gauge;
  const Eigen::Index nu = f.nu;
  const std::vector<double>& prior_all = f.prior_all;
  const std::vector<double>& prior_fit = f.prior_fit;
  const CalibrationOptions& o = f.o;
  const Eigen::MatrixXd& P = f.P;
  Design d;
  const Status<double> ds = design(f.p, f.prep, f.delta_all, fitted, gauge, o, d);
  if (!ds.ok()) return ds;
  Eigen::MatrixXd P0 = Eigen::MatrixXd::Zero(nu, nu);
  for (std::size_t a = 0; a < nf; ++a) P0(Eigen::Index(a), Eigen::Index(a)) = prior_fit[a] * prior_fit[a];
  if (gauge) P0(nu - 1, nu - 1) = o.gauge_offset_prior * o.gauge_offset_prior;
  out.envelope_prior = envelope_2sigma(d, P0, fitted, prior_all);
  out.envelope_posterior = envelope_2sigma(d, P, fitted, prior_all);
  Eigen::MatrixXd Pn = P;
  for (int k = 0; k < o.suggestions; ++k) {
    SuggestedReading r;
    if (!next_reading(d, Pn, fitted, prior_all, r)) break;
    out.suggestions.push_back(r);
  }
  return Status<double>::success();
}

}  // namespace

Status<double> calibrate(const Params& p, const std::vector<PitchReading>& readings, const CalibrationOptions& o,
                         CalibrationResult& out) {
  check_options(o);
  out = CalibrationResult{};
  std::optional<measured::MeasuredSetup> setup;
  if (const Status<double> s = measured::measured_setup(p, o.defaults, o.overrides, setup); !s.ok()) return s;
  // The set-up's members by name (tolerance.cpp does the same, where a lambda captures them).
  const auto& m = setup->m;
  const auto& q = setup->q;
  const auto& prep = setup->prep;
  const auto& tol = setup->tol;
  const std::vector<int> fitted = select_fitted(q, tol, o.fit);
  if (fitted.empty()) throw std::invalid_argument("fit: no quantity with a tolerance above 0 to estimate");
  Fit f(p, prep, readings, o, fitted, tol);
  out.unknowns = int(f.nu);
  out.gauge_fitted = f.gauge;
  if (const Status<double> s = nominal_readings(m, f, out); !s.ok()) return s;

  f.prior_fit.resize(f.nf);
  for (std::size_t a = 0; a < f.nf; ++a) f.prior_fit[a] = f.prior_all[std::size_t(fitted[a])];
  f.active.assign(f.nr, 1);
  f.delta_fit.assign(f.nf, 0.0);
  f.P = Eigen::MatrixXd::Zero(f.nu, f.nu);
  f.delta_all.assign(q.size(), 0.0);
  // Fit, flag the worst outlier and fit again, until none is left (or a third are flagged).
  for (;;) {
    if (const Status<double> s = solve(f, out); !s.ok()) return s;
    if (const Status<double> s = residuals(f, out); !s.ok()) return s;
    long flagged = 0;
    const int worst = worst_reading(f, out, flagged);
    if (worst >= 0 && std::size_t(flagged) < f.max_out) {
      f.active[std::size_t(worst)] = 0;
      continue;
    }
    out.outliers = flagged;
    identifiability(f, out);
    break;
  }
  estimates(f, q, tol, out);
  return uncertainty_left(f, out);
}

Status<double> plan_readings(const Params& p, const CalibrationOptions& o, int max_readings, ReadingPlan& out) {
  check_options(o);
  if (max_readings < 0) throw std::invalid_argument("max_readings must be >= 0");
  out = ReadingPlan{};
  std::optional<measured::MeasuredSetup> setup;
  if (const Status<double> s = measured::measured_setup(p, o.defaults, o.overrides, setup); !s.ok()) return s;
  // The set-up's members by name (tolerance.cpp does the same, where a lambda captures them).
  const auto& q = setup->q;
  const auto& prep = setup->prep;
  const auto& tol = setup->tol;
  const std::vector<int> fitted = select_fitted(q, tol, o.fit);
  std::vector<double> prior_all(q.size());
  for (std::size_t i = 0; i < q.size(); ++i) prior_all[i] = tol[i] / std::sqrt(3.0);
  const bool gauge = o.gauge_offset;
  const Eigen::Index nu = Eigen::Index(fitted.size() + (gauge ? 1 : 0));
  Design d;
  const Status<double> ds = design(p, prep, std::vector<double>(q.size(), 0.0), fitted, gauge, o, d);
  if (!ds.ok()) return ds;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(nu, nu);
  for (std::size_t a = 0; a < fitted.size(); ++a)
    P(Eigen::Index(a), Eigen::Index(a)) = std::pow(prior_all[std::size_t(fitted[a])], 2);
  if (gauge) P(nu - 1, nu - 1) = o.gauge_offset_prior * o.gauge_offset_prior;
  out.envelope.push_back(envelope_2sigma(d, P, fitted, prior_all));
  if (out.envelope.back() < o.target) out.needed = 0;
  for (int k = 0; k < max_readings && out.needed < 0; ++k) {
    SuggestedReading r;
    if (!next_reading(d, P, fitted, prior_all, r)) break;
    out.readings.push_back(r);
    out.envelope.push_back(r.envelope);
    if (r.envelope < o.target) out.needed = k + 1;
  }
  return Status<double>::success();
}

Status<double> synthetic_bench(const Params& p, const std::vector<SuggestedReading>& plan,
                               const CalibrationOptions& o, double servo_step, std::uint64_t seed,
                               SyntheticBench& out) {
  check_options(o);
  if (!(servo_step >= 0) || !std::isfinite(servo_step)) throw std::invalid_argument("servo_step must be >= 0");
  out = SyntheticBench{};
  const std::vector<MeasuredQuantity> q = measured_quantities(p);
  const std::vector<double> tol = tolerances_for(q, o.defaults, o.overrides);
  std::mt19937_64 rng(seed);
  for (std::size_t i = 0; i < q.size(); ++i) {
    std::uniform_real_distribution<double> u(-tol[i], tol[i]);
    out.delta.push_back(tol[i] > 0 ? u(rng) : 0.0);
  }
  if (o.gauge_offset) out.gauge_offset = std::normal_distribution<double>(0, o.gauge_offset_prior)(rng);
  out.truth = perturbed_params(p, q, out.delta);
  const Model<double> m(out.truth);
  if (!m.valid) return Status<double>::fail(Error::invalid_model);
  std::uniform_real_distribution<double> half(-0.5, 0.5);
  std::normal_distribution<double> noise(0, o.noise);
  for (const SuggestedReading& s : plan) {
    PitchReading r;
    ServoAngles<double> actual;
    for (int i = 0; i < p.servo_count; ++i) {
      r.phi[i] = servo_step > 0 ? servo_step * std::round(s.phi[i] / servo_step) : s.phi[i];
      actual[i] = r.phi[i] + servo_step * half(rng);
    }
    PlatePose<double> x;
    const Status<double> st = direct_kinematics(m, actual, x);
    if (!st.ok()) return st;
    BladePitch<double> b;
    const Status<double> sb = blade_pitch(m, x, s.theta_t, Closure::exact, b);
    if (!sb.ok()) return sb;
    r.blade = s.blade;
    r.theta_t = s.theta_t;
    r.pitch = b[s.blade] + out.gauge_offset + noise(rng);
    out.readings.push_back(r);
  }
  return Status<double>::success();
}

}  // namespace swashplate
