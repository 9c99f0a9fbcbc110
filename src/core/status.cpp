// Names, meanings and classes of the status codes, from core/errors.def.
#include "swashplate/core/status.hpp"

namespace swashplate {

namespace {

// The table's values are 0, 1, 2, ... in order: a code indexes the arrays below.
#define SWASHPLATE_ERROR(id, C_ID, value, exit_class, name, meaning) \
  static_assert(int(Error::id) == value);
#include "swashplate/core/errors.def"
#undef SWASHPLATE_ERROR
constexpr int kCheckOrder[] = {
#define SWASHPLATE_ERROR(id, C_ID, value, exit_class, name, meaning) value,
#include "swashplate/core/errors.def"
#undef SWASHPLATE_ERROR
};
constexpr bool in_order() {
  for (int k = 0; k < kErrorCount; ++k)
    if (kCheckOrder[k] != k) return false;
  return true;
}
static_assert(in_order(), "core/errors.def: values must be 0, 1, 2, ... in order");

struct Entry {
  const char* id;
  const char* name;
  const char* meaning;
  ErrorClass cls;
};

constexpr Entry kTable[] = {
#define SWASHPLATE_ERROR(id, C_ID, value, exit_class, name, meaning) {#id, name, meaning, ErrorClass::exit_class},
#include "swashplate/core/errors.def"
#undef SWASHPLATE_ERROR
};

const Entry* entry(Error e) noexcept {
  const int k = int(e);
  return k >= 0 && k < kErrorCount ? &kTable[k] : nullptr;
}

}  // namespace

const char* to_string(Error e) noexcept {
  const Entry* x = entry(e);
  return x ? x->name : "unknown error";
}

const char* error_id(Error e) noexcept {
  const Entry* x = entry(e);
  return x ? x->id : "unknown";
}

const char* error_meaning(Error e) noexcept {
  const Entry* x = entry(e);
  return x ? x->meaning : "unknown error";
}

ErrorClass error_class(Error e) noexcept {
  const Entry* x = entry(e);
  return x ? x->cls : ErrorClass::mechanism;
}

}  // namespace swashplate
