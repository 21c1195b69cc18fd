// Counts calls of the global operator new in a test program that links alloc_counter.cpp (it
// replaces operator new), so a test can assert that a hot path performs no heap allocation.
// Only for binaries built without sanitizers, which interpose the allocator themselves.
#pragma once

#include <cstddef>

namespace bcnav::test {

std::size_t heap_allocations();  // total so far, in this thread and all others

}  // namespace bcnav::test
