#include "tests/support/alloc_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

// glibc's own allocator entry points, under the names it exports for exactly this use.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
}

namespace {
std::atomic<std::size_t> g_allocations{0};
// Initial-exec TLS: reading it never allocates (a dynamically loaded TLS block might).
thread_local std::size_t t_allocations __attribute__((tls_model("initial-exec"))) = 0;

std::atomic<std::size_t> g_large_allocations{0};

void count_allocation(std::size_t bytes) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  ++t_allocations;
  if (bytes >= bcnav::test::kLargeBlockBytes) {
    g_large_allocations.fetch_add(1, std::memory_order_relaxed);
  }
}

void* counted_alloc(std::size_t n) {
  // operator new goes through malloc below, which counts it.
  if (void* p = std::malloc(n == 0 ? 1 : n)) {
    return p;
  }
  throw std::bad_alloc();
}
}  // namespace

namespace bcnav::test {
std::size_t heap_allocations() {
  return g_allocations.load(std::memory_order_relaxed);
}
std::size_t thread_heap_allocations() {
  return t_allocations;
}
std::size_t large_heap_allocations() {
  return g_large_allocations.load(std::memory_order_relaxed);
}
}  // namespace bcnav::test

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return std::malloc(n == 0 ? 1 : n);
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

// The C allocator too, so memory taken with malloc (by C code, or by a library's own
// containers) is counted as well as operator new.
extern "C" {
void* malloc(std::size_t n) {
  count_allocation(n);
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) {
  count_allocation(count * n);
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) {
  count_allocation(n);
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) {
  count_allocation(n);
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  count_allocation(n);
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  count_allocation(n);
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}
