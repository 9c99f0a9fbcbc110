// Counts every heap allocation while armed, so tests can prove that a
// real-time call allocates nothing, Eigen's and libstdc++'s included.
//
// Two implementations of the same count:
//  - normal builds interpose malloc/calloc/realloc (glibc) and the global
//    operator new;
//  - AddressSanitizer builds cannot: ASan owns malloc and operator new, and
//    memory from __libc_malloc freed through ASan's free is an error. There
//    the count comes from ASan's allocator hooks
//    (__sanitizer_install_malloc_and_free_hooks), which ASan calls for every
//    allocation it serves: malloc, calloc, realloc, aligned allocations and
//    operator new alike. The no-allocation tests thus keep their full
//    strength under ASan (tests/test_realtime.cpp checks the counter sees
//    both malloc and new).
#include "support/alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__)
#define SWASHPLATE_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SWASHPLATE_ASAN 1
#endif
#endif

namespace {
std::atomic<bool> g_armed{false};
std::atomic<std::size_t> g_count{0};
inline void note() noexcept {
  if (g_armed.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#ifdef SWASHPLATE_ASAN

extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
extern "C" void swashplate_test_malloc_hook(const volatile void*, std::size_t) { note(); }
extern "C" void swashplate_test_free_hook(const volatile void*) {}
// Installed before main(): the hooks see allocations from then on.
const int g_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(swashplate_test_malloc_hook, swashplate_test_free_hook);
}  // namespace

#else

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

extern "C" void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  note();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}

void* operator new(std::size_t n) {
  note();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

#endif

namespace swashplate::test {
std::size_t allocations() noexcept { return g_count.load(); }
void arm() noexcept {
#ifdef SWASHPLATE_ASAN
  if (g_hooks_installed == 0) std::abort();  // no count at all would pass every test
#endif
  g_count.store(0);
  g_armed.store(true);
}
void disarm() noexcept { g_armed.store(false); }
}  // namespace swashplate::test
