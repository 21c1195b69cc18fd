#include "experiment/domain.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace bcnav::tools::experiment {

int claim_free_domain() {
  for (int domain = 30; domain <= 99; ++domain) {
    const auto lock = std::filesystem::temp_directory_path() /
                      ("bcnav-domain-" + std::to_string(domain) + ".lock");
    const int fd = open(lock.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;  // fd stays open: the lock is held
    close(fd);
  }
  throw std::runtime_error("no free DDS domain in 30..99 (every bcnav-domain-N.lock is held)");
}

}  // namespace bcnav::tools::experiment
