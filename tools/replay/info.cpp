// bcnav-replay info: the summary of a recording (mcap::Reader::summarize), for people.
#include <algorithm>
#include <cstdio>
#include <string>

#include "idl/mcap/mcap.hpp"
#include "tools/replay/commands.hpp"

namespace bcnav::tools::replay {

int run_info(const std::string& path) {
  mcap::Summary s;
  try {
    mcap::Reader reader(path);
    s = reader.summarize();
  } catch (const mcap::Error& e) {
    std::fprintf(stderr, "bcnav-replay: cannot read %s: %s\n", path.c_str(), e.what());
    return 1;
  }
  const double span_s =
      s.end_ns > s.start_ns ? static_cast<double>(s.end_ns - s.start_ns) * 1e-9 : 0.0;
  std::printf("file:        %s\n", path.c_str());
  std::printf("library:     %s%s%s\n", s.library.c_str(), s.profile.empty() ? "" : ", profile ",
              s.profile.c_str());
  std::printf("messages:    %llu in %llu chunks\n", static_cast<unsigned long long>(s.messages),
              static_cast<unsigned long long>(s.chunks));
  std::printf("start:       %.9f s (log time)\nend:         %.9f s\nduration:    %.3f s\n",
              static_cast<double>(s.start_ns) * 1e-9, static_cast<double>(s.end_ns) * 1e-9, span_s);
  std::printf("closed:      %s\n", s.finished ? "yes (summary and footer)"
                                              : "no (no valid summary/footer: the "
                                                "recorder did not close it)");
  if (!s.finished) {
    std::printf("recovered:   %llu messages from %llu complete chunks\n",
                static_cast<unsigned long long>(s.messages),
                static_cast<unsigned long long>(s.chunks));
  }
  std::string compression;
  for (const auto& [name, n] : s.chunks_by_compression) {
    compression += (compression.empty() ? "" : ", ") + name + " (" + std::to_string(n) + " chunks)";
  }
  if (compression.empty()) compression = "no chunks";
  std::printf("compression: %s", compression.c_str());
  if (s.chunk_bytes_uncompressed > 0) {
    std::printf(", %.1f MB stored for %.1f MB (%.1fx)",
                static_cast<double>(s.chunk_bytes_compressed) * 1e-6,
                static_cast<double>(s.chunk_bytes_uncompressed) * 1e-6,
                static_cast<double>(s.chunk_bytes_uncompressed) /
                    static_cast<double>(std::max<std::uint64_t>(1, s.chunk_bytes_compressed)));
  }
  std::printf("\n");
  std::printf("topics:\n");
  std::printf("  %-20s %-30s %10s %12s %10s\n", "topic", "type", "messages", "bytes", "rate Hz");
  for (const mcap::ChannelSummary& c : s.channels) {
    std::string type = "(no schema)";
    for (const mcap::Schema& sc : s.schemas) {
      if (sc.id == c.channel.schema_id) type = sc.name;
    }
    const double t = c.last_log_time_ns > c.first_log_time_ns
                         ? static_cast<double>(c.last_log_time_ns - c.first_log_time_ns) * 1e-9
                         : 0.0;
    const double rate = c.messages > 1 && t > 0 ? static_cast<double>(c.messages - 1) / t : 0.0;
    std::printf("  %-20s %-30s %10llu %12llu %10.2f\n", c.channel.topic.c_str(), type.c_str(),
                static_cast<unsigned long long>(c.messages),
                static_cast<unsigned long long>(c.bytes), rate);
  }
  if (s.damage.empty()) {
    std::printf("damage:      none\n");
    return 0;
  }
  std::printf("damage:      %zu place(s)\n", s.damage.size());
  for (const mcap::Damage& d : s.damage) {
    std::printf("  at offset %llu: %s\n", static_cast<unsigned long long>(d.offset),
                d.what.c_str());
  }
  return 2;
}

}  // namespace bcnav::tools::replay
