// The flight stacks the library knows, in one list: the FlightStack enum,
// the variant of their parameters and their names all come from
// SWASHPLATE_STACKS. Adding a stack is its header and source in stacks/
// (its law, its one parameter table, its text, its setup procedure: the
// functions ardupilot.hpp declares), its #include below and its entry in
// the list.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "swashplate/stacks/ardupilot.hpp"
#include "swashplate/stacks/px4.hpp"
#include "swashplate/stacks/rotorflight.hpp"

// X(namespace) for every stack, in FlightStack's order.
#define SWASHPLATE_STACKS(X) X(ardupilot) X(px4) X(rotorflight)

namespace swashplate {

enum class FlightStack : unsigned char {
#define SWASHPLATE_STACK_ENUM(s) s,
  SWASHPLATE_STACKS(SWASHPLATE_STACK_ENUM)
#undef SWASHPLATE_STACK_ENUM
};

namespace stacks {

namespace registry_detail {
template <class... T>
struct List {};
// The list's types without its final void (the macro's trailing comma).
template <class L, class... Done>
struct Strip;
template <class... Done>
struct Strip<List<void>, Done...> {
  using type = std::variant<Done...>;
};
template <class H, class... T, class... Done>
struct Strip<List<H, T...>, Done...> {
  using type = typename Strip<List<T...>, Done..., H>::type;
};
#define SWASHPLATE_STACK_TYPE(s) s::Params,
using AnyParams = typename Strip<List<SWASHPLATE_STACKS(SWASHPLATE_STACK_TYPE) void>>::type;
#undef SWASHPLATE_STACK_TYPE
}  // namespace registry_detail

// One stack's parameters: its index is the stack (FlightStack).
using AnyParams = registry_detail::AnyParams;
inline constexpr int kStackCount = int(std::variant_size_v<AnyParams>);

inline FlightStack stack_of(const AnyParams& p) noexcept { return FlightStack(p.index()); }
// The stack's default parameters.
AnyParams default_params(FlightStack s);
// "ardupilot", "px4", "rotorflight" (kName), and "ArduPilot", ... (kLabel).
std::string_view name(FlightStack s) noexcept;
std::string_view label(FlightStack s) noexcept;
// The stack of that name, if any.
std::optional<FlightStack> stack_named(std::string_view name) noexcept;
// The stack's parameter table for people (`swash stack-params`).
ParamList parameter_list(FlightStack s);
// The names of every stack, "a, b or c".
std::string stack_names();

}  // namespace stacks

}  // namespace swashplate
