// Status values of the real-time core (ruckig-style): every call returns one,
// nothing throws, and a failure names its cause instead of producing NaN.
// The codes and their meanings are the table core/errors.def.
#pragma once

#include <cstdint>

namespace swashplate {

// What went wrong. `Status::index` and `Status::amount` say where and how
// much; their meaning per code is in core/errors.def (and docs/cli.md).
enum class Error : std::uint8_t {
#define SWASHPLATE_ERROR(id, C_ID, value, exit_class, name, meaning) id = value,
#include "swashplate/core/errors.def"
#undef SWASHPLATE_ERROR
};

// How many codes there are (values 0 .. kErrorCount - 1, all used).
inline constexpr int kErrorCount = 0
#define SWASHPLATE_ERROR(id, C_ID, value, exit_class, name, meaning) +1
#include "swashplate/core/errors.def"
#undef SWASHPLATE_ERROR
    ;

// Whose fault a failure is: the input's (a caller's mistake) or the
// mechanism's (it cannot do what was asked). The command line maps them to
// exit statuses 2 and 3.
enum class ErrorClass : std::uint8_t { input, mechanism };

// Short human-readable name of a code ("lower rod cannot reach"; static
// storage, real-time safe).
const char* to_string(Error e) noexcept;
// The enumerator's identifier ("lower_rod_unreachable"): the name used by the
// command line's machine output, the Python enum and the documentation.
const char* error_id(Error e) noexcept;
// What the code means, with the meaning of index and amount.
const char* error_meaning(Error e) noexcept;
ErrorClass error_class(Error e) noexcept;

template <class T>
struct Status {
  Error error = Error::none;
  std::int8_t index = 0;
  T amount = T(0);

  constexpr bool ok() const noexcept { return error == Error::none; }
  constexpr explicit operator bool() const noexcept { return ok(); }

  static constexpr Status success() noexcept { return {}; }
  static constexpr Status fail(Error e, int i = 0, T amount = T(0)) noexcept {
    return Status{e, static_cast<std::int8_t>(i), amount};
  }
};

}  // namespace swashplate
