// Counts heap allocations for the real-time tests: replaces the global operator new/delete (C++
// allocations) and, with glibc, wraps malloc/calloc/realloc/aligned_alloc (C allocations, e.g.
// MuJoCo's own code). The counters always run; a test compares them before and after the calls
// it checks. Include this header in exactly one source file of a test executable: it defines the
// global allocation functions.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace ahqp::test_support {

struct AllocationCounts {
  long cpp = 0;  ///< operator new (every form)
  long c = 0;    ///< malloc, calloc, realloc, aligned_alloc
};

inline std::atomic<long> g_cpp_allocations{0};
inline std::atomic<long> g_c_allocations{0};

/// Allocations since the program started.
inline AllocationCounts allocation_counts() {
  return {g_cpp_allocations.load(std::memory_order_relaxed),
          g_c_allocations.load(std::memory_order_relaxed)};
}

inline AllocationCounts operator-(const AllocationCounts& a, const AllocationCounts& b) {
  return {a.cpp - b.cpp, a.c - b.c};
}

}  // namespace ahqp::test_support

// glibc's real allocator entry points; the wrappers count and forward.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);

void* malloc(std::size_t size) {
  ahqp::test_support::g_c_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ahqp::test_support::g_c_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  ahqp::test_support::g_c_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  ahqp::test_support::g_c_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
}

// operator new goes to glibc directly, so a C++ allocation is not counted as a C one too.
void* operator new(std::size_t size) {
  ahqp::test_support::g_cpp_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __libc_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, std::align_val_t align) {
  ahqp::test_support::g_cpp_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = __libc_memalign(a, size == 0 ? a : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return operator new(size, align);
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
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
