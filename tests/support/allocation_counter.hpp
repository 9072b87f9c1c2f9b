#pragma once
// Counts heap allocations of the whole test executable, so a test can assert that a call does
// not allocate: always (allocation_count) and while a test switches it on (gated_allocations,
// for code paths that are entered through callbacks). Every allocation is counted, whoever
// makes it: operator new, and the C family (malloc, calloc, realloc, aligned_alloc,
// posix_memalign), through which Eigen allocates its dynamic temporaries. Include from exactly
// one translation unit per executable: it replaces these functions for the whole process.

#include <Eigen/Core>
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace furrow::testing {

inline std::atomic<long> allocation_count{0};
inline std::atomic<bool> allocation_gate{false};
inline std::atomic<long> gated_allocations{0};

inline void count_allocation() noexcept {
  allocation_count.fetch_add(1, std::memory_order_relaxed);
  if (allocation_gate.load(std::memory_order_relaxed)) {
    gated_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}

/// Allocations made while evaluating `f()`.
template <class F>
long allocations_during(F&& f) {
  const long before = allocation_count.load();
  f();
  return allocation_count.load() - before;
}

/// The negative control of every allocation test: a dynamic Eigen temporary of the kind a
/// regression would bring into a tick path. A counter that misses it could not fail.
inline long allocations_of_an_eigen_temporary() {
  return allocations_during([] {
    const Eigen::VectorXd state = Eigen::VectorXd::Constant(7, 0.5);
    // The storage escapes, so the compiler may not turn the heap block into a stack one.
    asm volatile("" : : "g"(state.data()) : "memory");
  });
}

/// The same, seen through the gate (for tests that count gated_allocations).
inline long gated_allocations_of_an_eigen_temporary() {
  const long before = gated_allocations.load();
  allocation_gate = true;
  (void)allocations_of_an_eigen_temporary();
  allocation_gate = false;
  return gated_allocations.load() - before;
}

}  // namespace furrow::testing

#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer owns malloc; it calls this hook for every allocation instead. The hook is
// declared here because GCC ships no sanitizer/allocator_interface.h (clang's compiler-rt does);
// both sanitizer runtimes define it.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace furrow::testing {
inline void sanitizer_malloc_hook(const volatile void*, std::size_t) {
  count_allocation();
}
inline void sanitizer_free_hook(const volatile void*) {}
inline const int sanitizer_hooks_installed =
    __sanitizer_install_malloc_and_free_hooks(&sanitizer_malloc_hook, &sanitizer_free_hook);
}  // namespace furrow::testing
#else
// glibc's own entry points: the replacements below count and forward to them. A definition in
// the executable takes the place of libc's for every shared library too.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);

void* malloc(std::size_t size) {
  furrow::testing::count_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  furrow::testing::count_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  furrow::testing::count_allocation();
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  furrow::testing::count_allocation();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  furrow::testing::count_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** result, std::size_t alignment, std::size_t size) {
  furrow::testing::count_allocation();
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *result = pointer;
  return 0;
}
void free(void* pointer) {
  __libc_free(pointer);
}
}
#endif

// operator new goes through malloc (counted there, once); the replacements keep it so even
// where a standard library would allocate otherwise. They pair malloc with free by
// construction; GCC cannot see that and warns.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
