// describe(Status): the messages of the edges, in one place. Every code of
// core/errors.def has its case below: a new code that is not described here
// fails the build (-Werror=switch).
#include "swashplate/core/constants.hpp"
#include "swashplate/io/describe.hpp"
#include "swashplate/io/numbers.hpp"

#pragma GCC diagnostic error "-Wswitch"

#include <cmath>

namespace swashplate {

namespace {

std::string mm(double metres) { return format_g(std::abs(metres) * 1e3, 4) + " mm"; }

// The core's signed rod mismatch (status.hpp): > 0 too long, < 0 too short.
std::string mismatch(double metres) {
  if (!(metres != 0) || !std::isfinite(metres)) return "length mismatch";
  return std::string(metres > 0 ? "too long by " : "too short by ") + mm(metres);
}

const char* command_input(int index) {
  switch (index) {
    case 1: return "the collective (theta_0)";
    case 2: return "az0 (theta_az0)";
    case 3: return "az90 (theta_az90)";
  }
  return "a pitch input";
}

}  // namespace

std::string describe(const Status<double>& s, std::span<const std::string> inputs) {
  const std::string i = std::to_string(int(s.index));
  std::string m = to_string(s.error);
  switch (s.error) {
    case Error::none:
    case Error::invalid_model:
    case Error::invalid_argument:
    case Error::degenerate:
    case Error::non_finite_result:
      break;
    case Error::non_finite_input:
      if (s.index > 0)
        m += ": " + (std::size_t(s.index) <= inputs.size() ? inputs[std::size_t(s.index) - 1] : "input " + i);
      break;
    case Error::lower_rod_unreachable:
      m = "lower rod " + i + " (B" + i + "C" + i + ") cannot reach its rocker: " + mismatch(s.amount);
      break;
    case Error::upper_rod_unreachable:
      m = "upper rod of blade " + i + " (D" + i + "E" + i + ") cannot reach its pitch horn: " + mismatch(s.amount);
      break;
    case Error::command_unreachable:
      m = "pitch command unreachable: no pose gives " + std::string(command_input(s.index)) + " (the upper rod is " +
          mismatch(s.amount) + ")";
      break;
    case Error::command_off_branch:
      m = "pitch command unreachable: " + std::string(command_input(s.index)) +
          " is past the pitch horn's dead point (the blade loop's other assembly mode)";
      break;
    case Error::servo_travel_exceeded:
      m = "servo " + i + " travel exceeded: " + format_g(std::abs(s.amount), 4) + " rad (" +
          format_g(std::abs(s.amount) * (1 / kDeg), 3) + " deg" +
          (s.amount > 0 ? ") above its maximum" : ") below its minimum");
      break;
    case Error::rocker_singular:
      m = "rocker " + i + " tangent to its rod (serial singularity, |cos| = " + format_g(s.amount, 3) + ")";
      break;
    case Error::plate_singular:
      m += ", condition number " + format_g(s.amount, 3);
      break;
    case Error::blade_singular:
      m = "pitch horn of blade " + i + " tangent to its rod (singular, |cos| = " + format_g(s.amount, 3) + ")";
      break;
    case Error::closure_unsupported:
    case Error::no_mass_data:
      m = error_meaning(s.error);
      break;
    case Error::mode_lost:
      m = "tracking lost the working assembly mode (the plate pose jumped";
      if (std::isfinite(s.amount) && s.amount > 0) m += " by " + format_g(s.amount, 3);
      m += "): use the continuation from the reference, fk without a seed";
      break;
    case Error::not_converged:
      if (std::isfinite(s.amount) && s.amount < 1.0)
        m += ", residual " + mm(s.amount);
      else
        m += ", diverged";
      break;
  }
  return m;
}

std::string describe(const Status<float>& s, std::span<const std::string> inputs) {
  return describe(Status<double>{s.error, s.index, double(s.amount)}, inputs);
}

}  // namespace swashplate
