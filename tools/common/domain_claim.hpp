// A DDS domain of this process's own, so that several experiments and tests on one machine
// never share one: a domain is claimed by an exclusive lock on "<tmp>/bcnav-domain-N.lock",
// one file per domain whoever claims it, held until the process exits (the kernel releases it,
// even after a SIGKILL).
#pragma once

namespace bcnav::tools {

// Domains first..last, both included (DDS domain ids are 0..232).
struct DomainRange {
  int first;
  int last;
};

// Who claims which domains on a machine; domains pinned by hand (the docs use 7..9) stay below.
inline constexpr DomainRange kExperimentDomains{30, 99};  // bcnav-experiment --domain auto
inline constexpr DomainRange kTestDomains{100, 199};      // the tests (tests/support)

// The first domain of `range`, searching from `start` and wrapping round, whose lock file this
// process can lock; every claim, in this process too, gets a domain no other claim holds.
// Throws std::runtime_error naming the range when every domain in it is held, and
// std::invalid_argument for a range outside 0..232 or a start outside the range.
int claim_domain(DomainRange range, int start);
// The same, searching from range.first.
int claim_domain(DomainRange range);

}  // namespace bcnav::tools
