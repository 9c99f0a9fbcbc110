// The registry of stacks (stacks/registry.hpp): everything here follows
// from SWASHPLATE_STACKS.
#include "swashplate/stacks/registry.hpp"

#include <array>
#include <utility>

#include "stack_detail.hpp"

namespace swashplate::stacks {

namespace {

template <std::size_t... I>
AnyParams make(std::size_t index, std::index_sequence<I...>) {
  AnyParams out;
  ((index == I ? (void)out.template emplace<I>() : (void)0), ...);
  return out;
}

#define SWASHPLATE_STACK_NAME(s) s::kName,
constexpr std::string_view kNames[] = {SWASHPLATE_STACKS(SWASHPLATE_STACK_NAME)};
#undef SWASHPLATE_STACK_NAME
#define SWASHPLATE_STACK_LABEL(s) s::kLabel,
constexpr std::string_view kLabels[] = {SWASHPLATE_STACKS(SWASHPLATE_STACK_LABEL)};
#undef SWASHPLATE_STACK_LABEL

}  // namespace

AnyParams default_params(FlightStack s) {
  return make(std::size_t(s), std::make_index_sequence<std::variant_size_v<AnyParams>>{});
}

std::string_view name(FlightStack s) noexcept {
  return std::size_t(s) < std::size(kNames) ? kNames[std::size_t(s)] : std::string_view("?");
}

std::string_view label(FlightStack s) noexcept {
  return std::size_t(s) < std::size(kLabels) ? kLabels[std::size_t(s)] : std::string_view("?");
}

std::optional<FlightStack> stack_named(std::string_view n) noexcept {
  for (int i = 0; i < kStackCount; ++i)
    if (kNames[i] == n) return FlightStack(i);
  return std::nullopt;
}

ParamList parameter_list(FlightStack s) {
  return std::visit([](const auto& p) { return detail::describe(parameters(p)); }, default_params(s));
}

std::string stack_names() {
  std::string out;
  for (int i = 0; i < kStackCount; ++i) {
    if (i) out += i + 1 == kStackCount ? " or " : ", ";
    out += kNames[i];
  }
  return out;
}

}  // namespace swashplate::stacks
