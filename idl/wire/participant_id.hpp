// Which DDS participant id a new bcnav participant takes, so that a process started after a
// crash is reached by the peers that outlived the one that died.
//
// Why this exists: Fast DDS 2.9's shared-memory transport names a participant's unicast ports
// after its participant id (/dev/shm/fastrtps_port<N>). A peer that has written to a port keeps
// it open for as long as it lives. A process killed by SIGKILL leaves its ports behind, their
// listener lock files (fastrtps_port<N>_el) unlocked; the next participant that takes the same
// id finds that "zombie", removes it and creates a new port of the same name. The survivor keeps
// writing into the old one, which nobody reads: the new process never hears it (its
// acknowledgements, so a reliable transient-local clock never reaches it). Fast DDS's own id
// choice takes the dead process's id (eProsima/Fast-DDS issue 5053). So a bcnav participant
// takes an id whose ports no process has ever listened on: ids of processes that died stay
// unused until `fastdds shm clean` removes what they left (docs/reliability.md).
#pragma once

#include <filesystem>
#include <optional>
#include <set>

namespace bcnav::wire {

// How Fast DDS numbers a participant's unicast ports (RTPS 9.6.1.1; PortParameters): the
// defaults are the specification's.
struct UnicastPortRule {
  int base = 7400;              // PB
  int domain_gain = 250;        // DG
  int participant_gain = 2;     // PG
  int metatraffic_offset = 10;  // d1
  int user_offset = 11;         // d3

  int metatraffic_port(int domain, int id) const {
    return base + domain_gain * domain + metatraffic_offset + participant_gain * id;
  }
  int user_port(int domain, int id) const {
    return base + domain_gain * domain + user_offset + participant_gain * id;
  }
};

// Ids that fit one domain's port range under the default rule (the next domain's ports start
// 250 above): a choice beyond this is never made.
inline constexpr int kMaxParticipantIds = 120;

// The lowest id in [0, kMaxParticipantIds) that is not in `taken` (this process's own
// participants), whose ports fit in 16 bits, and for whose two unicast ports `shm_dir` holds no
// listener lock file (<port>_el or <port>_sl: a live listener's or a dead one's). nullopt when
// every id is used that way.
std::optional<int> unused_participant_id(int domain, const UnicastPortRule& rule,
                                         const std::filesystem::path& shm_dir,
                                         const std::set<int>& taken);

}  // namespace bcnav::wire
