# bcnav_process: what bcnav-experiment and the tests share to run bcnav's programs - a child
# process (fork + exec, own process group, parent-death signal, a log) and a DDS domain of
# their own (lock files). No DDS, no bcnav types: the C++ standard library and POSIX only.
add_library(bcnav_process STATIC
  child.cpp          # Child: start, poll, wait, stop, log tail
  domain_claim.cpp)  # claim_domain: a lock-file claimed DDS domain in a range
bcnav_project_target(bcnav_process)
