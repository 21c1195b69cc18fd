// unused_participant_id (see participant_id.hpp): a scan of the shared-memory folder.
#include "idl/wire/participant_id.hpp"

#include <string>
#include <system_error>

namespace bcnav::wire {

namespace {

// Fast DDS's shared-memory transport: "fastrtps_port<N>" and its listener locks, exclusive
// (_el, a unicast port) or shared (_sl).
bool ever_listened(const std::filesystem::path& shm_dir, int port) {
  const std::string stem = "fastrtps_port" + std::to_string(port);
  std::error_code ec;
  return std::filesystem::exists(shm_dir / (stem + "_el"), ec) ||
         std::filesystem::exists(shm_dir / (stem + "_sl"), ec);
}

}  // namespace

std::optional<int> unused_participant_id(int domain, const UnicastPortRule& rule,
                                         const std::filesystem::path& shm_dir,
                                         const std::set<int>& taken) {
  for (int id = 0; id < kMaxParticipantIds; ++id) {
    if (taken.count(id) != 0) continue;
    const int meta = rule.metatraffic_port(domain, id);
    const int user = rule.user_port(domain, id);
    if (meta > 65535 || user > 65535) break;
    if (!ever_listened(shm_dir, meta) && !ever_listened(shm_dir, user)) return id;
  }
  return std::nullopt;
}

}  // namespace bcnav::wire
