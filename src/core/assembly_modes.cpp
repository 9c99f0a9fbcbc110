// Every real assembly mode of the plate for given servo angles
// (docs/direct_kinematics.md).
//
// In {G}, with the arm balls C_i known and w_i = C_i - (0, H, 0), servo i's
// closure |h e_y + Rz(alpha) Rx(beta) b_i - w_i|^2 = l_i^2 is, for a fixed
// alpha, LINEAR in (cos beta, sin beta) with coefficients polynomial in h:
//     P_i(h) cos b + S_i(h) sin b + K_i(h) = 0,
// P_i, S_i of degree 1 and K_i = h^2 + ... of degree 2, every coefficient of
// degree 1 in (cos alpha, sin alpha). Three such equations have a solution
// (cos b, sin b, 1) iff
//     D(h) = det [P S K] = 0            (degree <= 4 in h, 3 in alpha), and
//     F(h) = N_1^2 + N_2^2 - N_3^2 = 0  (degree <= 6 in h, 4 in alpha),
// N = row_j x row_k the null vector of two of the rows (the circle
// cos^2 + sin^2 = 1). A mode needs a common root h: Res(alpha) = Res_h(F, D) = 0,
// a trigonometric polynomial of degree <= 4 * 4 + 6 * 3 = 34 in alpha.
// Sampling it at N = 80 > 68 angles gives its Fourier coefficients exactly;
// its real roots are the unit-circle eigenvalues of the companion matrix of
// z^34 Res(z). Each root alpha gives the real roots h of D, each h the
// (cos b, sin b) of the null vector (or, where two rows coincide, of each
// row's harmonic equation), and a Newton polish of the closures keeps the
// true modes. Spurious roots (D and F sharing a root for another reason) are
// discarded by the polish; no real mode is lost, since every mode is a common
// root. The Weierstrass substitution would miss alpha = pi; the Fourier route
// does not.
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <complex>

#include "linalg.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/direct_kinematics.hpp"
#include "swashplate/core/geometry.hpp"

namespace swashplate {

namespace {

constexpr int kDegree = 34;   // degree bound of Res(alpha)
constexpr int kSamples = 80;  // > 2 * kDegree, so the DFT is exact

// A polynomial in h of degree <= 6, lowest coefficient first.
struct Poly {
  double c[7] = {0, 0, 0, 0, 0, 0, 0};
  static Poly lin(double a1, double a0) {
    Poly p;
    p.c[0] = a0, p.c[1] = a1;
    return p;
  }
  Poly operator*(const Poly& o) const {
    Poly r;
    for (int i = 0; i < 7; ++i)
      for (int j = 0; i + j < 7; ++j) r.c[i + j] += c[i] * o.c[j];
    return r;
  }
  Poly operator+(const Poly& o) const {
    Poly r;
    for (int i = 0; i < 7; ++i) r.c[i] = c[i] + o.c[i];
    return r;
  }
  Poly operator-(const Poly& o) const {
    Poly r;
    for (int i = 0; i < 7; ++i) r.c[i] = c[i] - o.c[i];
    return r;
  }
  double at(double h) const {
    double v = 0;
    for (int i = 6; i >= 0; --i) v = v * h + c[i];
    return v;
  }
};

// The three loops at one alpha, lengths divided by a scale (so every
// coefficient is of order one).
struct Rows {
  Poly P[3], S[3], K[3];
};

struct Normalised {
  double scale;
  Vec3<double> b[3], w[3];
  double l[3];
  int pair_j = 1, pair_k = 2;  // the two rows whose null vector is used
};

Rows rows_at(const Normalised& n, double c, double s) {
  Rows r;
  for (int i = 0; i < 3; ++i) {
    const Vec3<double>& b = n.b[i];
    const Vec3<double>& w = n.w[i];
    const double q = c * w[1] - s * w[0];
    r.P[i] = Poly::lin(2 * c * b[1], -2 * b[1] * q - 2 * b[2] * w[2]);
    r.S[i] = Poly::lin(-2 * c * b[2], 2 * b[2] * q - 2 * b[1] * w[2]);
    Poly K;
    K.c[2] = 1;
    K.c[1] = 2 * (s * b[0] - w[1]);
    K.c[0] = b.squaredNorm() + w.squaredNorm() - n.l[i] * n.l[i] - 2 * b[0] * (c * w[0] + s * w[1]);
    r.K[i] = K;
  }
  return r;
}

void null_vector(const Rows& r, int j, int k, Poly& N1, Poly& N2, Poly& N3) {
  N1 = r.S[j] * r.K[k] - r.K[j] * r.S[k];
  N2 = r.K[j] * r.P[k] - r.P[j] * r.K[k];
  N3 = r.P[j] * r.S[k] - r.S[j] * r.P[k];
}

// D(h) (formal degree 4) and F(h) (formal degree 6) at one alpha.
void eliminants(const Normalised& n, double c, double s, Poly& D, Poly& F) {
  const Rows r = rows_at(n, c, s);
  Poly N1, N2, N3;
  null_vector(r, n.pair_j, n.pair_k, N1, N2, N3);
  const int i = 3 - n.pair_j - n.pair_k;
  D = r.P[i] * N1 + r.S[i] * N2 + r.K[i] * N3;
  F = N1 * N1 + N2 * N2 - N3 * N3;
}

// The resultant of F (formal degree 6) and D (formal degree 4): the 10 x 10
// Sylvester determinant.
double resultant_at(const Normalised& n, double alpha) {
  Poly D, F;
  eliminants(n, std::cos(alpha), std::sin(alpha), D, F);
  Eigen::Matrix<double, 10, 10> Syl = Eigen::Matrix<double, 10, 10>::Zero();
  for (int row = 0; row < 4; ++row)
    for (int j = 0; j <= 6; ++j) Syl(row, row + j) = F.c[6 - j];
  for (int row = 0; row < 6; ++row)
    for (int j = 0; j <= 4; ++j) Syl(4 + row, row + j) = D.c[4 - j];
  return Syl.partialPivLu().determinant();
}

Normalised normalise(const Model<double>& m, const ServoAngles<double>& phi) {
  Normalised n;
  double scale = 0;
  for (int i = 0; i < 3; ++i) scale = std::max(scale, m.servo[i].rod);
  n.scale = scale;
  const double k = 1.0 / scale;
  for (int i = 0; i < 3; ++i) {
    const ServoModel<double>& s = m.servo[i];
    const Vec3<double> C = geom::arm_ball(s, std::cos(phi[i]), std::sin(phi[i]));
    n.w[i] = (C - Vec3<double>(0, m.H, 0)) * k;
    n.b[i] = s.ball * k;
    n.l[i] = s.rod * k;
  }
  // The pair of rows whose null vector is best defined: the largest
  // |N_3| = |P_j S_k - S_j P_k| over a few sample poses.
  double best = -1;
  int bj = 1, bk = 2;
  for (int j = 0; j < 3; ++j)
    for (int kk = j + 1; kk < 3; ++kk) {
      double v = 0;
      for (int t = 0; t < 7; ++t) {
        const double a = 0.9 * t - 2.7;
        const Rows r = rows_at(n, std::cos(a), std::sin(a));
        Poly N1, N2, N3;
        null_vector(r, j, kk, N1, N2, N3);
        for (double h : {-0.5, 0.0, 0.5}) v += std::abs(N3.at(h));
      }
      if (v > best) best = v, bj = j, bk = kk;
    }
  n.pair_j = bj;
  n.pair_k = bk;
  return n;
}

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

// Distance between poses in units of the scale length / radians.
double pose_distance(const PlatePose<double>& a, const PlatePose<double>& b, double l) {
  return std::abs(a.h - b.h) / l + std::abs(wrap(a.alpha - b.alpha)) + std::abs(wrap(a.beta - b.beta));
}

// Real roots of a polynomial of degree <= 6 (lowest coefficient first) by
// the eigenvalues of its companion matrix.
int real_roots(const Poly& p, double out[6]) {
  double cmax = 0;
  for (double v : p.c) cmax = std::max(cmax, std::abs(v));
  if (!(cmax > 0)) return 0;
  int d = 6;
  while (d > 0 && std::abs(p.c[d]) <= 1e-12 * cmax) --d;
  if (d == 0) return 0;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6> C = Eigen::MatrixXd::Zero(d, d);
  for (int i = 1; i < d; ++i) C(i, i - 1) = 1.0;
  for (int i = 0; i < d; ++i) C(i, d - 1) = -p.c[i] / p.c[d];
  Eigen::EigenSolver<decltype(C)> es(C, false);
  if (es.info() != Eigen::Success) return 0;
  int n = 0;
  for (int i = 0; i < d; ++i) {
    const std::complex<double> z = es.eigenvalues()[i];
    if (std::abs(z.imag()) <= 1e-3 * (1 + std::abs(z.real()))) out[n++] = z.real();
  }
  return n;
}

// Newton from `seed` at phi; the converged pose, angles wrapped, joins `out`
// unless a listed mode is within 1e-8 of it (pose_distance with length scale
// l) or `out` is full.
void add_tracked(const Model<double>& m, const ServoAngles<double>& phi, const PlatePose<double>& seed, double l,
                 AssemblyModes<double>& out) noexcept {
  PlatePose<double> x;
  if (!track_pose(m, phi, seed, x, 40)) return;
  x.alpha = wrap(x.alpha);
  x.beta = wrap(x.beta);
  for (int k = 0; k < out.count; ++k)
    if (pose_distance(out.mode[k], x, l) < 1e-8) return;
  if (out.count < AssemblyModes<double>::capacity) out.mode[out.count++] = x;
}

Status<double> modes_at(const Model<double>& m, const ServoAngles<double>& phi, AssemblyModes<double>& out) noexcept {
  const Normalised n = normalise(m, phi);

  // 1. Fourier coefficients c_k, k = 0..34, of the real trigonometric polynomial.
  double samples[kSamples];
  double scale = 0;
  for (int j = 0; j < kSamples; ++j) {
    samples[j] = resultant_at(n, Constants<double>::two_pi * j / kSamples);
    scale = std::max(scale, std::abs(samples[j]));
  }
  if (!(scale > 1e-200) || !std::isfinite(scale)) return Status<double>::fail(Error::degenerate, 0, scale);
  std::complex<double> ck[kDegree + 1];
  for (int k = 0; k <= kDegree; ++k) {
    std::complex<double> acc = 0;
    for (int j = 0; j < kSamples; ++j)
      acc += (samples[j] / scale) * std::polar(1.0, -Constants<double>::two_pi * k * j / kSamples);
    ck[k] = acc / double(kSamples);
  }
  // Effective degree K: drop coefficients at rounding level.
  double cmax = 0;
  for (int k = 0; k <= kDegree; ++k) cmax = std::max(cmax, std::abs(ck[k]));
  int K = kDegree;
  while (K > 0 && std::abs(ck[K]) <= 1e-13 * cmax) --K;
  out.polynomial_degree = K;

  // 2. Roots of p(z) = sum_{j=0}^{2K} c_{j-K} z^j (c_{-k} = conj(c_k)), via the
  //    companion matrix; real alphas are its eigenvalues on the unit circle.
  using CMat = Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, 0, 2 * kDegree, 2 * kDegree>;
  double alphas[4 * kDegree];
  int nalpha = 0;
  if (K > 0) {
    const int N = 2 * K;
    auto coeff = [&](int j) { return j >= K ? ck[j - K] : std::conj(ck[K - j]); };
    CMat Cm = CMat::Zero(N, N);
    const std::complex<double> lead = coeff(N);
    for (int i = 1; i < N; ++i) Cm(i, i - 1) = 1.0;
    for (int i = 0; i < N; ++i) Cm(i, N - 1) = -coeff(i) / lead;
    Eigen::ComplexEigenSolver<CMat> es;
    es.compute(Cm, false);
    if (es.info() != Eigen::Success) return Status<double>::fail(Error::not_converged, 0, 0);
    for (int i = 0; i < N; ++i) {
      const std::complex<double> z = es.eigenvalues()[i];
      // Simple roots sit on the circle to ~1e-10 where |Res| is of the order
      // of its maximum, but Res spans many orders of magnitude over alpha
      // (its spurious factors), and where it is small its roots are
      // ill-conditioned and drift off the circle; a double root (two modes
      // sharing alpha) splits by ~sqrt(eps). So every eigenvalue within a
      // factor 2 of the circle is a candidate, and the polish decides.
      const double r = std::abs(z);
      if (r > 0.5 && r < 2.0) alphas[nalpha++] = std::arg(z);
    }
    // A root of multiplicity k (k modes sharing alpha, as symmetric layouts
    // have) splits by ~eps^(1/k) around the true alpha, but the mean of the
    // cluster keeps the accuracy of a simple root: add every cluster's mean.
    const int simple = nalpha;
    for (int i = 0; i < simple; ++i) {
      double sum = 0;
      int members = 0;
      for (int j = 0; j < simple; ++j) {
        const double d = wrap(alphas[j] - alphas[i]);
        if (std::abs(d) < 2e-2) sum += d, ++members;
      }
      if (members < 2) continue;
      const double mean = wrap(alphas[i] + sum / members);
      bool known = false;
      for (int j = simple; j < nalpha && !known; ++j) known = std::abs(wrap(alphas[j] - mean)) < 1e-9;
      if (!known && nalpha < 4 * kDegree) alphas[nalpha++] = mean;
    }
  }

  // 3. Back-substitution: h from D, (cos b, sin b) from the null vector or
  //    each row, then Newton on the closures.
  out.count = 0;
  const double l = n.scale;
  // A converged Newton is a mode, even far from its seed (the seeds of
  // ill-conditioned roots are rough).
  auto add_mode = [&](const PlatePose<double>& seed) { add_tracked(m, phi, seed, l, out); };
  for (int a = 0; a < nalpha; ++a) {
    const double c = std::cos(alphas[a]), s = std::sin(alphas[a]);
    Poly D, F;
    eliminants(n, c, s, D, F);
    double hs[6];
    const int nh = real_roots(D, hs);
    const Rows r = rows_at(n, c, s);
    for (int ih = 0; ih < nh; ++ih) {
      const double h = hs[ih];
      PlatePose<double> seed{h * l, alphas[a], 0.0};
      Poly N1, N2, N3;
      null_vector(r, n.pair_j, n.pair_k, N1, N2, N3);
      const double n1 = N1.at(h), n2 = N2.at(h), n3 = N3.at(h);
      const double nn = std::sqrt(n1 * n1 + n2 * n2 + n3 * n3);
      if (nn > 1e-8 && std::abs(n3) > 1e-6 * nn) {
        const double cb = n1 / n3, sb = n2 / n3;
        if (std::abs(std::hypot(cb, sb) - 1) <= 5e-2) {
          seed.beta = std::atan2(sb, cb);
          add_mode(seed);
          continue;
        }
      }
      // Two rows (nearly) coincide in (cos b, sin b), e.g. the mirror pair
      // (h, alpha, +-beta) of a symmetric plate: both branches of each row.
      for (int i = 0; i < 3; ++i)
        for (double sg : {1.0, -1.0}) {
          double cb, sb;
          if (detail::solve_harmonic(r.P[i].at(h), r.S[i].at(h), -r.K[i].at(h), sg, cb, sb) >= 0) {
            seed.beta = std::atan2(sb, cb);
            add_mode(seed);
          }
        }
    }
  }
  return Status<double>::success();
}

// A symmetric mechanism at symmetric servo angles (e.g. phi = 0 on any
// template: mirror-image loops) makes F and D share a factor for every
// alpha, and Res vanishes identically. So the modes are also found at
// slightly perturbed servo angles, where the elimination is generic, and
// each is followed back to phi by Newton (a regular mode moves by O(delta));
// the union of both sets, deduplicated, is returned.
Status<double> modes_of_three(const Model<double>& m, const ServoAngles<double>& phi,
                              AssemblyModes<double>& out) noexcept {
  AssemblyModes<double> direct;
  const Status<double> s0 = modes_at(m, phi, direct);
  ServoAngles<double> shifted = phi;
  const double delta[3] = {1.0e-3, -2.0e-3, 1.5e-3};
  for (int i = 0; i < 3; ++i) shifted[i] += delta[i];
  AssemblyModes<double> moved;
  const Status<double> s1 = modes_at(m, shifted, moved);
  if (!s0 && !s1) return s0;
  out = s0 ? direct : AssemblyModes<double>{};
  if (!s0) out.count = 0;
  out.polynomial_degree = s0 ? direct.polynomial_degree : moved.polynomial_degree;
  const double l = m.scale_rod;
  for (int k = 0; s1 && k < moved.count; ++k) add_tracked(m, phi, moved.mode[k], l, out);
  // Where several modes share alpha (a multiple root of Res that symmetric
  // layouts keep even at the perturbed angles), the elimination in h
  // degenerates at that alpha and back-substitution may miss some of them.
  // They are the plate turned over, about its own axes, from a mode found:
  // Newton from each found mode's images (alpha + pi, beta), (alpha, beta +
  // pi) and (alpha + pi, beta + pi), repeated while new modes appear.
  for (int k = 0; k < out.count; ++k) {
    const PlatePose<double> base = out.mode[k];
    const double pi = Constants<double>::pi;
    for (const PlatePose<double>& seed : {PlatePose<double>{base.h, base.alpha + pi, base.beta},
                                          PlatePose<double>{base.h, base.alpha, base.beta + pi},
                                          PlatePose<double>{base.h, base.alpha + pi, base.beta + pi}})
      add_tracked(m, phi, seed, l, out);
  }
  return Status<double>::success();
}

}  // namespace

double assembly_resultant(const Model<double>& m, const ServoAngles<double>& phi, double alpha) noexcept {
  return resultant_at(normalise(m, phi), alpha);
}

template <class T>
Status<T> assembly_modes(const Model<T>& m, const ServoAngles<T>& phi, AssemblyModes<T>& out) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  for (int i = 0; i < m.servo_count; ++i)
    if (!std::isfinite(phi[i])) return Status<T>::fail(Error::non_finite_input, 1);
  // The elimination runs in double for every T (it is a start-up computation;
  // a float companion matrix would lose near-tangent modes); each mode is then
  // polished in T.
  const Model<double> md = m.template cast<double>();
  Model<double> three = md;
  three.servo_count = 3;
  ServoAngles<double> pd;
  pd.phi = phi.phi.template cast<double>();
  AssemblyModes<double> modes;
  const Status<double> s = modes_of_three(three, pd, modes);
  if (!s) return Status<T>::fail(s.error, s.index, T(s.amount));
  if (md.servo_count == 4) {
    // Keep the modes at which servo 4's rod closes too.
    int kept = 0;
    // A float model's rounding alone leaves ~1e-8 m on a rod: the tolerance
    // follows the scalar's precision.
    const double tol = std::max(1e-7, 64.0 * double(std::numeric_limits<T>::epsilon())) * md.scale_rod;
    for (int k = 0; k < modes.count; ++k)
      if (std::abs(closure_residual(md, modes.mode[k], pd)[3]) <= tol) modes.mode[kept++] = modes.mode[k];
    modes.count = kept;
  }
  // Working mode first: the continuation from the design pose.
  PlatePose<double> work;
  out.working_first = false;
  if (direct_kinematics(md, pd, work)) {
    int best = -1;
    double bd = 1e-6;
    for (int k = 0; k < modes.count; ++k) {
      const double d = pose_distance(modes.mode[k], work, md.scale_rod);
      if (d < bd) bd = d, best = k;
    }
    if (best >= 0) {
      std::swap(modes.mode[0], modes.mode[best]);
      out.working_first = true;
    }
  }
  // The others in a fixed order: by h, then alpha, then beta.
  std::sort(modes.mode + (out.working_first ? 1 : 0), modes.mode + modes.count,
            [](const PlatePose<double>& a, const PlatePose<double>& b) {
              if (std::abs(a.h - b.h) > 1e-12) return a.h > b.h;
              if (std::abs(a.alpha - b.alpha) > 1e-12) return a.alpha < b.alpha;
              return a.beta < b.beta;
            });
  out.count = 0;
  out.polynomial_degree = modes.polynomial_degree;
  for (int k = 0; k < modes.count; ++k) {
    const PlatePose<double>& x = modes.mode[k];
    PlatePose<T> xt{T(x.h), T(x.alpha), T(x.beta)};
    PlatePose<T> polished;
    if (track_pose(m, phi, xt, polished, 10)) xt = polished;
    xt.alpha = detail::wrap_angle(xt.alpha);
    xt.beta = detail::wrap_angle(xt.beta);
    out.mode[out.count++] = xt;
  }
  return Status<T>::success();
}

template Status<double> assembly_modes(const Model<double>&, const ServoAngles<double>&,
                                       AssemblyModes<double>&) noexcept;
template Status<float> assembly_modes(const Model<float>&, const ServoAngles<float>&,
                                      AssemblyModes<float>&) noexcept;

}  // namespace swashplate
