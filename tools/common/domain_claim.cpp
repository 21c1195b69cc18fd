#include "tools/common/domain_claim.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace bcnav::tools {

namespace {

std::string describe(DomainRange range) {
  return std::to_string(range.first) + ".." + std::to_string(range.last);
}

}  // namespace

int claim_domain(DomainRange range, int start) {
  if (range.first < 0 || range.last > 232 || range.first > range.last) {
    throw std::invalid_argument("DDS domain range " + describe(range) + " is not within 0..232");
  }
  if (start < range.first || start > range.last) {
    throw std::invalid_argument("DDS domain " + std::to_string(start) + " is not in " +
                                describe(range));
  }
  const auto dir = std::filesystem::temp_directory_path();
  const int count = range.last - range.first + 1;
  for (int i = 0; i < count; ++i) {
    const int domain = range.first + (start - range.first + i) % count;
    const auto lock = dir / ("bcnav-domain-" + std::to_string(domain) + ".lock");
    // O_CLOEXEC: a child must not inherit the lock, or it would outlive this process's claim.
    const int fd = open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    // flock() locks belong to the open file description: a second open() of the same file in
    // this process is refused too, so two claims here never get the same domain.
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;  // fd stays open: the lock is held
    close(fd);
  }
  throw std::runtime_error("no free DDS domain in " + describe(range) + ": every " +
                           (dir / "bcnav-domain-N.lock").string() +
                           " is held by a running process");
}

int claim_domain(DomainRange range) {
  return claim_domain(range, range.first);
}

}  // namespace bcnav::tools
