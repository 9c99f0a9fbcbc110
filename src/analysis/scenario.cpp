// The paper's example and trajectories of the same family, with exact derivatives.
#include "swashplate/core/constants.hpp"
#include "swashplate/analysis/scenario.hpp"

#include <cmath>

namespace swashplate {

Scenario Scenario::paper() {
  Scenario s;
  s.servo[0].count = 1;
  s.servo[0].term[0] = {0.4, 13, 0, 12, 0};
  s.servo[1].count = 1;
  s.servo[1].term[0] = {0.5, 15, 0, 11, 0};
  // 0.3 sin(7t) = 0.3 sin(7t) cos(0 t).
  s.servo[2].count = 1;
  s.servo[2].term[0] = {0.3, 7, 0, 0, 0};
  return s;
}

long Scenario::samples() const {
  if (check()[0] != '\0') return 0;
  return long(std::floor((t_end - t_begin) / dt + 1e-9)) + 1;
}

const char* Scenario::check() const {
  if (!std::isfinite(t_begin) || !std::isfinite(t_end) || !std::isfinite(dt)) return "time span is not finite";
  if (!(dt > 0)) return "the step dt must be positive";
  if (t_end < t_begin) return "the end time is before the start time";
  if ((t_end - t_begin) / dt > 1e8) return "more than 1e8 samples";
  if (!std::isfinite(rotor_speed) || !std::isfinite(rotor_phase)) return "rotor speed is not finite";
  if (!std::isfinite(moment_amplitude) || !std::isfinite(moment_frequency)) return "blade moment is not finite";
  if (driven < 1 || driven > kMaxServos) return "the number of driven servos must be 1 to 4";
  for (const ServoTrajectory& tr : servo) {
    if (tr.count < 0 || tr.count > ServoTrajectory::kMaxTerms) return "too many trajectory terms";
    if (!std::isfinite(tr.offset)) return "trajectory offset is not finite";
    for (int k = 0; k < tr.count; ++k) {
      const WaveTerm& w = tr.term[k];
      if (!std::isfinite(w.amplitude) || !std::isfinite(w.w1) || !std::isfinite(w.p1) || !std::isfinite(w.w2) ||
          !std::isfinite(w.p2))
        return "trajectory term is not finite";
    }
  }
  return "";
}

namespace {

// f = A sin(a) cos(b), a = w1 t + p1, b = w2 t + p2, and its time derivatives.
void wave(const WaveTerm& w, double t, double& f, double& fd, double& fdd) {
  const double a = w.w1 * t + w.p1, b = w.w2 * t + w.p2;
  const double sa = std::sin(a), ca = std::cos(a), sb = std::sin(b), cb = std::cos(b);
  f = w.amplitude * sa * cb;
  fd = w.amplitude * (w.w1 * ca * cb - w.w2 * sa * sb);
  fdd = w.amplitude * (-(w.w1 * w.w1 + w.w2 * w.w2) * sa * cb - 2 * w.w1 * w.w2 * ca * sb);
}

}  // namespace

template <class T>
void sample(const Scenario& s, double t, int blades, MechanismState<T>& st, BladeMoments<T>& loads) noexcept {
  st = MechanismState<T>{};
  for (int i = 0; i < s.driven && i < kMaxServos; ++i) {
    double f = s.servo[i].offset, fd = 0, fdd = 0;
    for (int k = 0; k < s.servo[i].count; ++k) {
      double a, b, c;
      wave(s.servo[i].term[k], t, a, b, c);
      f += a, fd += b, fdd += c;
    }
    st.phi[i] = T(f);
    st.phi_dot[i] = T(fd);
    st.phi_ddot[i] = T(fdd);
  }
  st.azimuth = T(s.rotor_phase + s.rotor_speed * t);
  st.azimuth_rate = T(s.rotor_speed);
  st.azimuth_accel = T(0);
  const double nu = s.moment_frequency;
  loads = BladeMoments<T>{};
  for (int k = 0; k < blades && k < kMaxBlades; ++k)
    loads[k] = T(s.moment_amplitude * std::sin(nu * t - Constants<double>::two_pi * k / blades) * std::cos(nu * t));
}

template void sample(const Scenario&, double, int, MechanismState<double>&, BladeMoments<double>&) noexcept;
template void sample(const Scenario&, double, int, MechanismState<float>&, BladeMoments<float>&) noexcept;

}  // namespace swashplate
