// Counts heap allocations (malloc, operator new) while armed, so tests can
// prove that a real-time call allocates nothing.
#pragma once

#include <cstddef>

namespace swashplate::test {

// Allocations seen since the last arm().
std::size_t allocations() noexcept;
void arm() noexcept;
void disarm() noexcept;

// RAII: counts allocations in its scope.
struct NoAllocScope {
  NoAllocScope() noexcept { arm(); }
  ~NoAllocScope() { disarm(); }
  std::size_t count() const noexcept { return allocations(); }
};

}  // namespace swashplate::test
