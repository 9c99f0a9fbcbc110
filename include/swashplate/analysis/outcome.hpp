// How the analysis layer reports a failure: one channel, written once here,
// for the mechanism's failures and for options or inputs that make no sense.
//
// An Outcome is the core's Status<double> (cause, index, signed amount;
// core/status.hpp, the codes of core/errors.def) plus `why`, the sentence a
// person reads. Nothing in the analysis layer throws for a caller's mistake:
//   - a mechanism that cannot do it (a rod that cannot reach, a pose that
//     does not converge, ...): the core's Status, `why` empty (the code's
//     own description says it: io/describe.hpp);
//   - options or inputs that make no sense: Status{invalid_argument, index,
//     amount} with `why` saying which and why ("correction max_degree must
//     be in 1..12"); index and amount as far as they apply (the servo or
//     row, 1-based, at most 127; the offending value), else 0.
// A function that computes something returns an Outcome and writes its result
// through an out-parameter, as the core does; `out` is left as it was unless
// the outcome is ok. A Status converts to an Outcome implicitly (so a
// function may `return` the core's status as it is); an Outcome does not
// convert back (that would drop `why`): read o.status.
//
// The edges turn an Outcome into their own failure with `why` as the
// message, unchanged: the command line's check() (tools/cli_common.hpp) a
// one-line error with the exit status of the code's class (2 for
// invalid_argument), Python's check() (bindings/python/src/common.hpp)
// InputError(why) for a code of the input class, KinematicsError otherwise.
#pragma once

#include <string>
#include <utility>

#include "swashplate/core/status.hpp"

namespace swashplate {

struct Outcome {
  Status<double> status;
  std::string why;  // empty when ok, and for the core's own failures

  Outcome() = default;
  Outcome(const Status<double>& s) : status(s) {}  // NOLINT(google-explicit-constructor): see above
  Outcome(const Status<double>& s, std::string reason) : status(s), why(std::move(reason)) {}

  bool ok() const noexcept { return status.ok(); }
  explicit operator bool() const noexcept { return ok(); }

  // A failure with its reason: invalid() for options or inputs that make no
  // sense (Error::invalid_argument), fail() for any other code.
  static Outcome invalid(std::string reason, int index = 0, double amount = 0) {
    return fail(Error::invalid_argument, std::move(reason), index, amount);
  }
  static Outcome fail(Error e, std::string reason, int index = 0, double amount = 0) {
    return Outcome(Status<double>::fail(e, index, amount), std::move(reason));
  }
};

}  // namespace swashplate
