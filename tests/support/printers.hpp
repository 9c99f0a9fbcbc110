// gtest printers for the core's small types, so failures read as names and numbers.
#pragma once

#include <ostream>

#include "swashplate/core/status.hpp"
#include "swashplate/core/types.hpp"

namespace swashplate {

inline void PrintTo(Error e, std::ostream* os) { *os << to_string(e); }

inline const char* closure_name(Closure c) { return c == Closure::exact ? "exact" : "paper"; }
inline void PrintTo(Closure c, std::ostream* os) { *os << closure_name(c); }

template <class T>
void PrintTo(const Status<T>& s, std::ostream* os) {
  *os << to_string(s.error) << " (index " << int(s.index) << ", amount " << s.amount << ")";
}

template <class T>
void PrintTo(const PlatePose<T>& x, std::ostream* os) {
  *os << "(h " << x.h << ", alpha " << x.alpha << ", beta " << x.beta << ")";
}

template <class T>
std::ostream& operator<<(std::ostream& os, const Status<T>& s) {
  PrintTo(s, &os);
  return os;
}
template <class T>
std::ostream& operator<<(std::ostream& os, const PlatePose<T>& x) {
  PrintTo(x, &os);
  return os;
}

}  // namespace swashplate
