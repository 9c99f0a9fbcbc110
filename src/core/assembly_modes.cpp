// All real assembly modes of the NR-SM for given servo angles.
//
// Method (docs/direct_kinematics.md): for a plate tilt alpha,
//  - loop 1 (planar, MODEL.md) is a monic quadratic G(h) = h^2 + g1 h + g0;
//  - loops 2 and 3 are linear in (cos beta, sin beta):
//        P_i cos b + S_i sin b = R_i, with S_i linear and R_i quadratic in h,
//    so a beta exists iff F(h) = (R2 S3 - R3 S2)^2 + (P2 R3 - P3 R2)^2 - det^2 = 0,
//    det = P2 S3 - P3 S2, a polynomial of degree 6 in h.
//  - A mode needs a common root h of F and G: Res(alpha) = Res_h(F, G) = 0.
// F has total degree 8 and G total degree 2 in (h, cos a, sin a), so Res is a
// polynomial of degree <= 16 in (cos a, sin a): a trigonometric polynomial of
// degree <= 16. Sampling it at N > 32 angles gives its Fourier coefficients
// exactly; its real roots are the unit-circle eigenvalues of the companion
// matrix of z^16 Res(z) (degree <= 32), which finds them all. Each root gives
// h (the common root) and beta (Cramer), then a Newton polish of the three
// closures. The paper's Sylvester route (degree 34 in h) rests on the same
// elimination but with the Weierstrass substitution, which misses alpha = pi.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include "linalg.hpp"
#include "swashplate/core/constants.hpp"
#include "swashplate/core/geometry.hpp"
#include "swashplate/core/direct_kinematics.hpp"

namespace swashplate {

namespace {

constexpr int kDegree = 16;        // degree bound of Res(alpha)
constexpr int kSamples = 40;       // > 2 * kDegree, so the DFT is exact

// Polynomials in h modulo G = h^2 + g1 h + g0, stored as u h + v.
struct ModG {
  double g1, g0;
  struct P {
    double u, v;
  };
  P mul(P a, P b) const {
    // (a.u h + a.v)(b.u h + b.v) with h^2 = -g1 h - g0.
    const double uu = a.u * b.u;
    return {a.u * b.v + a.v * b.u - g1 * uu, a.v * b.v - g0 * uu};
  }
  static P add(P a, P b) { return {a.u + b.u, a.v + b.v}; }
  static P sub(P a, P b) { return {a.u - b.u, a.v - b.v}; }
  static P scale(P a, double k) { return {a.u * k, a.v * k}; }
  // Resultant of G (monic) and the polynomial f = u h + v mod G:
  // F(h+) F(h-) = u^2 h+ h- + u v (h+ + h-) + v^2.
  double resultant(P f) const { return f.u * f.u * g0 - f.u * f.v * g1 + f.v * f.v; }
};

// The loop equations at a given alpha (lengths normalised by l_BC).
struct Loops {
  double g1, g0;           // G(h) = h^2 + g1 h + g0 (loop 1)
  double P[2];             // cos(beta) coefficients of loops 2, 3
  double S1[2], S0[2];     // sin(beta) coefficients: S = S1 h + S0
  double R1[2], R0[2];     // right-hand sides: R = -h^2 + R1 h + R0
};

struct Normalised {
  double L, r, H, l;
  Vec3<double> C[3];
  double bx[3], bz[3];
};

Loops loops_at(const Normalised& n, double c, double s) {
  Loops o;
  // Loop 1: B1 = (r c, H + h + r s, 0), C1 in z = 0:
  // (r c - C1x)^2 + (h + k1)^2 = l^2 with k1 = H - C1y + r s.
  const double k1 = n.H - n.C[0][1] + n.bx[0] * s;
  const double q1 = n.bx[0] * c - n.C[0][0];
  o.g1 = 2 * k1;
  o.g0 = k1 * k1 + q1 * q1 - n.l * n.l;
  for (int j = 0; j < 2; ++j) {
    // Loops 2, 3 (i = j + 1), B_i^plate = (x, 0, z):
    // (x c - Cx)^2 + (Y + x s)^2 + 2 z^2 - 2 z^2 cos b - 2 z sin b (Cx s + Y c) = l^2
    // with Y = H + h - Cy (MODEL.md geometry expanded).
    const int i = j + 1;
    const double x = n.bx[i], z = n.bz[i];
    const Vec3<double>& C = n.C[i];
    const double kap = n.H - C[1] + x * s;
    const double q = x * c - C[0];
    o.P[j] = -2 * z * z;
    o.S1[j] = -2 * z * c;
    o.S0[j] = -2 * z * (C[0] * s + (n.H - C[1]) * c);
    o.R1[j] = -2 * kap;
    o.R0[j] = n.l * n.l - 2 * z * z - q * q - kap * kap;
  }
  return o;
}

double resultant_at(const Normalised& n, double alpha) {
  const double c = std::cos(alpha), s = std::sin(alpha);
  const Loops L = loops_at(n, c, s);
  const ModG g{L.g1, L.g0};
  ModG::P S[2], R[2];
  for (int j = 0; j < 2; ++j) {
    S[j] = {L.S1[j], L.S0[j]};
    // -h^2 = g1 h + g0 modulo G.
    R[j] = {L.R1[j] + L.g1, L.R0[j] + L.g0};
  }
  const ModG::P Pc[2] = {{0, L.P[0]}, {0, L.P[1]}};
  const ModG::P a = ModG::sub(g.mul(R[0], S[1]), g.mul(R[1], S[0]));
  const ModG::P b = ModG::sub(g.mul(Pc[0], R[1]), g.mul(Pc[1], R[0]));
  const ModG::P d = ModG::sub(g.mul(Pc[0], S[1]), g.mul(Pc[1], S[0]));
  const ModG::P F = ModG::sub(ModG::add(g.mul(a, a), g.mul(b, b)), g.mul(d, d));
  return g.resultant(F);
}

Normalised normalise(const Model<double>& m, const ServoAngles<double>& phi) {
  Normalised n;
  const double k = 1.0 / m.l_BC;
  n.L = m.L * k, n.r = m.r * k, n.H = m.H * k, n.l = 1.0;
  for (int i = 0; i < 3; ++i) {
    n.C[i] = geom::rocker_tip(m, i, std::cos(phi[i]), std::sin(phi[i])) * k;
    n.bx[i] = m.B_plate[i][0] * k;
    n.bz[i] = m.B_plate[i][2] * k;
  }
  return n;
}

double wrap(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

// Distance between poses in units of the rod length / radians.
double pose_distance(const PlatePose<double>& a, const PlatePose<double>& b, double l) {
  return std::abs(a.h - b.h) / l + std::abs(wrap(a.alpha - b.alpha)) + std::abs(wrap(a.beta - b.beta));
}

}  // namespace

double assembly_resultant(const Model<double>& m, const ServoAngles<double>& phi, double alpha) noexcept {
  return resultant_at(normalise(m, phi), alpha);
}

namespace {

Status<double> modes_double(const Model<double>& m, const ServoAngles<double>& phi,
                            AssemblyModes<double>& out) noexcept {
  const Normalised n = normalise(m, phi);

  // 1. Fourier coefficients c_k, k = 0..16, of the real trigonometric polynomial.
  double samples[kSamples];
  double scale = 0;
  for (int j = 0; j < kSamples; ++j) {
    samples[j] = resultant_at(n, 2 * kPi * j / kSamples);
    scale = std::max(scale, std::abs(samples[j]));
  }
  if (!(scale > 1e-14)) return Status<double>::fail(Error::degenerate, 0, scale);
  std::complex<double> ck[kDegree + 1];
  for (int k = 0; k <= kDegree; ++k) {
    std::complex<double> acc = 0;
    for (int j = 0; j < kSamples; ++j) acc += samples[j] * std::polar(1.0, -2 * kPi * k * j / kSamples);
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
  double alphas[2 * kDegree];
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
      // Simple roots sit on the circle to ~1e-12; a double root (tangency)
      // splits by ~sqrt(eps). The Newton polish below decides.
      if (std::abs(std::abs(z) - 1.0) < 1e-4) alphas[nalpha++] = std::arg(z);
    }
  }

  // 3. Back-substitution: h from loop 1, beta from loops 2 and 3, then Newton.
  Vec3<double> C[3];
  for (int i = 0; i < 3; ++i) C[i] = n.C[i] * m.l_BC;
  out.count = 0;
  auto add_mode = [&](const PlatePose<double>& seed) {
    PlatePose<double> x;
    ServoAngles<double> ph = phi;
    if (!track_pose(m, ph, seed, x, 30)) return;
    x.alpha = wrap(x.alpha);
    x.beta = wrap(x.beta);
    if (pose_distance(x, seed, m.l_BC) > 1e-3) return;  // polished away to another mode
    for (int k = 0; k < out.count; ++k)
      if (pose_distance(out.mode[k], x, m.l_BC) < 1e-9) return;
    if (out.count < AssemblyModes<double>::capacity) out.mode[out.count++] = x;
  };
  for (int a = 0; a < nalpha; ++a) {
    const double c = std::cos(alphas[a]), s = std::sin(alphas[a]);
    const Loops L = loops_at(n, c, s);
    double disc = L.g1 * L.g1 / 4 - L.g0;
    if (disc < 0) {
      if (disc < -1e-6) continue;  // complex h: not a real mode
      disc = 0;
    }
    const double sq = std::sqrt(disc);
    const double hs[2] = {-L.g1 / 2 + sq, -L.g1 / 2 - sq};
    for (double h : hs) {
      const double S2 = L.S1[0] * h + L.S0[0], S3 = L.S1[1] * h + L.S0[1];
      const double R2 = -h * h + L.R1[0] * h + L.R0[0], R3 = -h * h + L.R1[1] * h + L.R0[1];
      const double det = L.P[0] * S3 - L.P[1] * S2;
      PlatePose<double> seed{h * m.l_BC, alphas[a], 0.0};
      if (std::abs(det) > 1e-10) {
        const double cb = (R2 * S3 - R3 * S2) / det, sb = (L.P[0] * R3 - L.P[1] * R2) / det;
        if (std::abs(std::hypot(cb, sb) - 1) <= 1e-2) {
          seed.beta = std::atan2(sb, cb);
          add_mode(seed);
          continue;
        }
        // Off the unit circle: either the other root of G, or loops 2 and 3
        // nearly coincide because two modes share this alpha (a double root
        // of Res, e.g. the mirror pair (h, alpha, +-beta) whenever
        // phi2 = phi3, phi = 0 included). There alpha and h are only known to
        // ~sqrt(eps), det is ~1e-8 and Cramer is noise: fall through to the
        // branch seeds below. Newton keeps only true modes near their seed.
      }
      // Loops 2 and 3 (nearly) coincide in (cos b, sin b): both branches of each.
      const double Sj[2] = {S2, S3}, Rj[2] = {R2, R3};
      for (int j = 0; j < 2; ++j)
        for (double sg : {1.0, -1.0}) {
          double cb, sb;
          if (geom::solve_harmonic(L.P[j], Sj[j], Rj[j], sg, cb, sb) >= 0) {
            seed.beta = std::atan2(sb, cb);
            add_mode(seed);
          }
        }
    }
  }
  return Status<double>::success();
}

}  // namespace

template <class T>
Status<T> assembly_modes(const Model<T>& m, const ServoAngles<T>& phi, AssemblyModes<T>& out) noexcept {
  if (!m.valid) return Status<T>::fail(Error::invalid_model);
  if (!phi.phi.allFinite()) return Status<T>::fail(Error::non_finite_input, 1);
  // The elimination runs in double for every T (it is a start-up computation;
  // a float companion matrix would lose near-tangent modes); each mode is then
  // polished in T.
  const Model<double> md = m.template cast<double>();
  ServoAngles<double> pd;
  pd.phi = phi.phi.template cast<double>();
  AssemblyModes<double> modes;
  const Status<double> s = modes_double(md, pd, modes);
  if (!s) return Status<T>::fail(s.error, s.index, T(s.amount));
  // Working mode first: the continuation from the reference configuration.
  PlatePose<double> work;
  out.working_first = false;
  if (direct_kinematics(md, pd, work)) {
    int best = -1;
    double bd = 1e-6;
    for (int k = 0; k < modes.count; ++k) {
      const double d = pose_distance(modes.mode[k], work, md.l_BC);
      if (d < bd) bd = d, best = k;
    }
    if (best >= 0) {
      std::swap(modes.mode[0], modes.mode[best]);
      out.working_first = true;
    }
  }
  out.count = 0;
  out.polynomial_degree = modes.polynomial_degree;
  for (int k = 0; k < modes.count; ++k) {
    const PlatePose<double>& x = modes.mode[k];
    PlatePose<T> xt{T(x.h), T(x.alpha), T(x.beta)};
    ServoAngles<T> ph = phi;
    PlatePose<T> polished;
    if (track_pose(m, ph, xt, polished, 10)) xt = polished;
    out.mode[out.count++] = xt;
  }
  return Status<T>::success();
}

template Status<double> assembly_modes(const Model<double>&, const ServoAngles<double>&,
                                       AssemblyModes<double>&) noexcept;
template Status<float> assembly_modes(const Model<float>&, const ServoAngles<float>&,
                                      AssemblyModes<float>&) noexcept;

}  // namespace swashplate
