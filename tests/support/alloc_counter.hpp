// Counts heap allocations - the global operator new and the C allocator (malloc, calloc,
// realloc, aligned_alloc, posix_memalign) - in a test program that links alloc_counter.cpp (it
// replaces them), so a test can assert that a hot path performs no heap allocation.
// Only for binaries built without sanitizers, which interpose the allocator themselves.
#pragma once

#include <cstddef>

namespace bcnav::test {

std::size_t heap_allocations();         // total so far, in this thread and all others
std::size_t thread_heap_allocations();  // total so far, in the calling thread only

// Blocks of at least this size are counted apart as well: glibc gives blocks that large back
// to the kernel when freed, so taking them again and again costs page faults (the MCAP
// writer's and reader's chunk buffers must be reused, not taken per chunk).
inline constexpr std::size_t kLargeBlockBytes = 64 * 1024;
std::size_t large_heap_allocations();  // total so far, in this thread and all others

}  // namespace bcnav::test
