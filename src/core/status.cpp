// Names of the core's error codes.
#include "swashplate/core/status.hpp"

namespace swashplate {

const char* to_string(Error e) noexcept {
  switch (e) {
    case Error::none: return "ok";
    case Error::non_finite_input: return "non-finite input";
    case Error::invalid_model: return "invalid model parameters";
    case Error::lower_rod_unreachable: return "lower rod cannot reach";
    case Error::upper_rod_unreachable: return "upper rod cannot reach";
    case Error::command_unreachable: return "pitch command unreachable";
    case Error::rocker_singular: return "rocker tangent to its rod (serial singularity)";
    case Error::plate_singular: return "plate constraint matrix singular (parallel singularity)";
    case Error::blade_singular: return "pitch horn tangent to its rod (singular)";
    case Error::not_converged: return "iteration did not converge";
    case Error::invalid_argument: return "invalid argument";
    case Error::degenerate: return "degenerate elimination";
    case Error::servo_travel_exceeded: return "servo travel exceeded";
    case Error::non_finite_result: return "result overflowed (inputs far beyond physical range)";
    case Error::command_off_branch: return "pitch command past the pitch horn's dead point";
  }
  return "unknown error";
}

}  // namespace swashplate
