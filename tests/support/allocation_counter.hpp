#pragma once
// Counts heap allocations of the whole test executable, so a test can assert that a call does
// not allocate: always (allocation_count) and while a test switches it on (gated_allocations,
// for code paths that are entered through callbacks). Include from exactly one translation unit
// per executable: it replaces the global operator new.

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace furrow::testing {

inline std::atomic<long> allocation_count{0};
inline std::atomic<bool> allocation_gate{false};
inline std::atomic<long> gated_allocations{0};

/// Allocations made while evaluating `f()`.
template <class F>
long allocations_during(F&& f) {
  const long before = allocation_count.load();
  f();
  return allocation_count.load() - before;
}

}  // namespace furrow::testing

// The replacements pair malloc with free by construction; GCC cannot see that and warns.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  furrow::testing::allocation_count.fetch_add(1);
  if (furrow::testing::allocation_gate.load()) furrow::testing::gated_allocations.fetch_add(1);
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
