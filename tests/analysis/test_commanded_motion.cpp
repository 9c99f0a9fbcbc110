// Commanded motion (analysis/commanded_motion.hpp): the spline's derivatives
// against exact ones, a command history's servo rates against finite
// differences of the mixer, and the CSV reader's contract.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "swashplate/analysis/commanded_motion.hpp"
#include "swashplate/core/mixer.hpp"
#include "swashplate/io/commands_file.hpp"
#include "swashplate/io/templates.hpp"

namespace swashplate {
namespace {

TEST(Spline, NotAKnotIsExactForCubics) {
  std::vector<double> x, y;
  for (int k = 0; k < 9; ++k) {
    const double t = 0.3 * k + 0.05 * k * k;  // uneven spacing
    x.push_back(t);
    y.push_back(2 - t + 0.5 * t * t - 0.25 * t * t * t);
  }
  std::vector<double> d1, d2;
  spline_derivatives(x, y, d1, d2);
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double t = x[k];
    EXPECT_NEAR(d1[k], -1 + t - 0.75 * t * t, 1e-12) << k;
    EXPECT_NEAR(d2[k], 1 - 1.5 * t, 1e-12) << k;
  }
}

TEST(Spline, DerivativeErrorsFallAsThePowersOfTheStep) {
  // sin(3t) on [0, 2]: the first derivative errs as dt^3 in the interior and
  // at least dt^2 at the ends; the second as dt^2. Halving dt: factors >= 4.
  auto errors = [](double dt) {
    std::vector<double> x, y;
    for (double t = 0; t <= 2 + 1e-12; t += dt) x.push_back(t), y.push_back(std::sin(3 * t));
    std::vector<double> d1, d2;
    spline_derivatives(x, y, d1, d2);
    double e1 = 0, e2 = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      e1 = std::max(e1, std::abs(d1[k] - 3 * std::cos(3 * x[k])));
      e2 = std::max(e2, std::abs(d2[k] + 9 * std::sin(3 * x[k])));
    }
    return std::pair{e1, e2};
  };
  const auto a = errors(0.02), b = errors(0.01);
  EXPECT_GT(a.first / b.first, 3.5);
  EXPECT_GT(a.second / b.second, 3.5);
  EXPECT_LT(b.first, 2e-5);
  EXPECT_LT(b.second, 1e-2);
}

// A smooth command history: 8 deg collective swing and a turning 6 deg cyclic.
CommandHistory history(double dt, double span) {
  CommandHistory h;
  for (double t = 0; t <= span + 1e-12; t += dt) {
    h.t.push_back(t);
    const double c = 0.14 * std::sin(2 * t), a = 0.10, psi = 1.5 * t;
    h.command.push_back({c, c + a * std::cos(psi), c + a * std::sin(psi)});
  }
  return h;
}

TEST(CommandedMotion, ServoRatesMatchFiniteDifferencesOfTheMixer) {
  for (const char* name : {"table1", "h3-120", "h4-90"}) {
    Params p;
    ASSERT_TRUE(mechanism_template(name, p));
    const Model<double> m(p);
    const CommandHistory h = history(1e-3, 0.4);
    CommandedStates s;
    ASSERT_TRUE(commanded_states(m, h, Closure::exact, s)) << name;
    // Reference: central differences of the mixer along the same command law.
    auto phi_at = [&](double t) {
      const double c = 0.14 * std::sin(2 * t), a = 0.10, psi = 1.5 * t;
      ServoAngles<double> out;
      EXPECT_TRUE(mix(m, PitchCommand<double>{c, c + a * std::cos(psi), c + a * std::sin(psi)}, Closure::exact, out));
      return out.phi;
    };
    double e1 = 0, e2 = 0;
    for (std::size_t k = 0; k < h.t.size(); k += 37) {
      const double t = h.t[k], d = 1e-4;
      const ServoVector<double> v1 = (phi_at(t + d) - phi_at(t - d)) / (2 * d);
      const ServoVector<double> v2 = (phi_at(t + d) - 2 * phi_at(t) + phi_at(t - d)) / (d * d);
      e1 = std::max(e1, (s.state[k].phi_dot - v1).cwiseAbs().maxCoeff());
      e2 = std::max(e2, (s.state[k].phi_ddot - v2).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(e1, 1e-6) << name;  // rad/s: the spline's O(dt^3) and the differences' O(d^2)
    EXPECT_LT(e2, 2e-3) << name;  // rad/s^2
    // The rotor azimuth integrates the speed.
    EXPECT_NEAR(s.state.back().azimuth, h.default_speed * h.t.back(), 1e-12);
  }
}

TEST(CommandedMotion, InverseDynamicsAlongTheHistory) {
  Params p;
  ASSERT_TRUE(mechanism_template("h3-135", p));
  const Model<double> m(p);
  CommandHistory h = history(2e-3, 0.2);
  h.rotor_speed.assign(h.t.size(), -150.0);  // a rotor turning clockwise seen from above
  long n = 0;
  ASSERT_TRUE(run_commands(m, h, Closure::exact, [&](const SampleResult<double>& r) {
    EXPECT_EQ(r.t, h.t[std::size_t(r.index)]);
    EXPECT_TRUE(r.dynamics.total.tau.allFinite());
    EXPECT_EQ(r.state.azimuth_rate, -150.0);
    ++n;
    return true;
  }));
  EXPECT_EQ(n, long(h.t.size()));
}

TEST(CommandsFile, ReadsColumnsUnitsAndRefusesMistakes) {
  CommandHistory h;
  CommandsFileError e;
  ASSERT_TRUE(parse_commands("# a log\nt,collective_deg,az0,az90,rotor_rpm,moment1,moment2\n"
                             "0,5,0.1,0.1,1500,0.1,-0.1\n0.01,5,0.1,0.1,1500,0,0\n0.02,6,0.1,0.1,1500,0,0\n"
                             "0.03,6,0.1,0.1,1500,0,0\n",
                             "log.csv", 2, h, e))
      << e.what();
  ASSERT_EQ(h.t.size(), 4u);
  EXPECT_DOUBLE_EQ(h.command[0].collective, 5 * kDeg);
  EXPECT_DOUBLE_EQ(h.rotor_speed[0], 1500 * Constants<double>::two_pi / 60);
  EXPECT_EQ(h.moments[0][1], -0.1);
  struct Bad {
    const char* text;
    const char* message;
  };
  const Bad bad[] = {
      {"t,collective,az0\n0,0,0\n", "missing column 'az90'"},
      {"t,collective,az0,az90,spin\n", "unknown column 'spin'"},
      {"t,collective,az0,az90\n0,0,0\n", "expected 4 values, got 3"},
      {"t,collective,az0,az90\n0,0,0,x\n", "value 4 ('x'): not a number"},
      {"t,collective,az0,az90\n0,0,0,0\n0,0,0,0\n", "times must increase strictly"},
      {"t,collective,az0,az90,moment3\n", "the mechanism has blades 1..2"},
      {"t,collective,az0,az90,moment1\n", "give a moment column for every blade"},
      {"t,collective,az0,az90\n0,0,0,0\n", "at least 4 rows"},
      {"", "empty: no header line"},
  };
  for (const Bad& b : bad) {
    EXPECT_FALSE(parse_commands(b.text, "x.csv", 2, h, e)) << b.text;
    EXPECT_NE(e.what().find(b.message), std::string::npos) << e.what();
  }
}

TEST(CommandsFile, PitchesAndSpeedsBeyondTheRangeTableAreRefused) {
  auto error = [](const std::string& text) {
    CommandHistory h;
    CommandsFileError e;
    EXPECT_FALSE(parse_commands(text, "c.csv", 2, h, e)) << text;
    return e.what();
  };
  const std::string rows = "0.01,0,0,0\n0.02,0,0,0\n0.03,0,0,0\n";
  EXPECT_EQ(error("t,collective,az0,az90\n0,6,0,0\n" + rows),
            "c.csv:2: collective = 6 rad is beyond +-90 deg (+-1.5707963267948966 rad), the range of a blade pitch; "
            "did you mean degrees? name the column collective_deg");
  EXPECT_EQ(error("t,collective_deg,az0,az90\n0,400,0,0\n" + rows),
            "c.csv:2: collective_deg = 400 deg is beyond +-90 deg (+-1.5707963267948966 rad), the range of a blade "
            "pitch");
  EXPECT_EQ(error("t,collective,az0,az90,rotor_rpm\n0,0,0,0,1e9\n" + rows),
            "c.csv:2: rotor_rpm = 1000000000 rpm is beyond +-10000 rpm (+-1047.1975511965977 rad/s), the range of a "
            "rotor speed");
  EXPECT_EQ(error("t,collective,az0,az90,rotor_speed\n0,0,0,0,1500\n" + rows),
            "c.csv:2: rotor_speed = 1500 rad/s is beyond +-10000 rpm (+-1047.1975511965977 rad/s), the range of a "
            "rotor speed; did you mean rpm? name the column rotor_rpm");
  EXPECT_EQ(error("t,collective,collective_deg,az0,az90\n0,0,0,0,0\n"),
            "c.csv:1: columns 'collective' and 'collective_deg' are both given: they are the same column in two "
            "units; keep one");
  EXPECT_EQ(error("t,collective,az0,az90\n0,0,0,0\n0.02,0,0,0\n0.01,0,0,0\n0.03,0,0,0\n"),
            "c.csv:4: row 3: t = 0.01 s comes before row 2's t = 0.02 s: times must increase strictly down the rows "
            "(sorted, each time once)");
  // Within range but implausible: a warning per column, the first row only.
  CommandHistory h;
  CommandsFileError e;
  std::vector<CommandsFileError> w;
  ASSERT_TRUE(parse_commands("t,collective,az0,az90\n0,0,1,0\n0.01,0,1.2,0\n" + rows.substr(rows.find('\n') + 1) +
                                 "0.04,0,0,0\n",
                             "c.csv", 2, h, e, &w))
      << e.what();
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].what(), "c.csv:2: az0 = 1 rad (57.2957795131 deg) is beyond +-45 deg, the plausible range of a blade pitch");
  EXPECT_EQ(h.command[1].az0, 1.2);
}

}  // namespace
}  // namespace swashplate
