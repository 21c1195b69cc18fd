// Counts calls of the global operator new in this test program (alloc_counter.cpp replaces it),
// so a test can assert that a sensor update performs no heap allocation.
#pragma once

#include <cstddef>

namespace bcnav::sim::testing {

std::size_t heap_allocations();  // total so far, in this thread and all others

}  // namespace bcnav::sim::testing
