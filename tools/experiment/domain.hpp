// A DDS domain of the experiment's own, so several experiments (and the tests, which use
// 100..199 with the same scheme in tests/support/child_process.hpp) can run side by side.
#pragma once

namespace bcnav::tools::experiment {

// The first domain in 30..99 whose lock file "<tmp>/bcnav-domain-N.lock" this process can lock
// exclusively; the lock is held until the process exits. Throws std::runtime_error when all
// are taken.
int claim_free_domain();

}  // namespace bcnav::tools::experiment
