// Heap-allocation counter for the no-allocation tests of the 1 kHz paths. Include it in exactly
// one .cpp of a test executable. Every malloc, calloc and realloc of the process is counted
// while armed (C++ operator new ends in malloc, so it is counted too):
// - normal build: this file replaces malloc, calloc and realloc (glibc's __libc_* behind them);
// - ASan / TSan build: a sanitizer owns malloc, so replacing it crashes at start-up; the
//   counter uses the sanitizers' own allocation hook (__sanitizer_install_malloc_and_free_hooks)
//   instead, which sees the same calls.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdlib>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LEGWHEEL_ALLOC_COUNT_BY_SANITIZER_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define LEGWHEEL_ALLOC_COUNT_BY_SANITIZER_HOOK 1
#endif
#endif

namespace legwheel::test {

inline std::atomic<bool> g_alloc_counting{false};
inline std::atomic<long> g_alloc_count{0};

inline void CountAllocation() {
  if (g_alloc_counting.load(std::memory_order_relaxed)) {
    g_alloc_count.fetch_add(1, std::memory_order_relaxed);
  }
}

/// Counts the allocations of its lifetime: `AllocCount counting; ...; counting.count()`.
class AllocCount {
 public:
  AllocCount() {
    g_alloc_count = 0;
    g_alloc_counting = true;
  }
  ~AllocCount() { g_alloc_counting = false; }
  AllocCount(const AllocCount&) = delete;
  AllocCount& operator=(const AllocCount&) = delete;
  /// Stops counting; returns the allocations counted so far.
  long Stop() {
    g_alloc_counting = false;
    return g_alloc_count.load();
  }

  long count() const { return g_alloc_count.load(); }
};

/// How allocations are counted in this build, for the test log.
inline const char* AllocCounterMethod() {
#ifdef LEGWHEEL_ALLOC_COUNT_BY_SANITIZER_HOOK
  return "sanitizer malloc hook";
#else
  return "malloc replacement";
#endif
}

}  // namespace legwheel::test

#ifdef LEGWHEEL_ALLOC_COUNT_BY_SANITIZER_HOOK
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace legwheel::test {
inline void OnSanitizerMalloc(const volatile void*, std::size_t) { CountAllocation(); }
inline void OnSanitizerFree(const volatile void*) {}
// Installed before main: static initialisation of the one including translation unit.
inline const int kSanitizerHookInstalled =
    __sanitizer_install_malloc_and_free_hooks(&OnSanitizerMalloc, &OnSanitizerFree);
}  // namespace legwheel::test

#else
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);

extern "C" void* malloc(std::size_t n) {
  legwheel::test::CountAllocation();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  legwheel::test::CountAllocation();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  legwheel::test::CountAllocation();
  return __libc_realloc(p, n);
}
#endif
