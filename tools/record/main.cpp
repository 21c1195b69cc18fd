// bcnav-record: records a DDS domain's topics to an MCAP file.
//   bcnav-record [-o FILE] [--domain N] [--topics a,b] [--compression zstd|lz4|none]
//                [--duration S] [--wait S] [--stats FILE]
// Stops on SIGINT/SIGTERM or after --duration, closes the file (summary and footer) and prints
// messages, bytes and losses per topic. Killed outright, it leaves every finished chunk (at
// most a second's worth is lost): `bcnav-replay info FILE` reads them back. When the file
// cannot be written (a full disk) it stops at once, says why naming the file, keeps every
// complete chunk (the MCAP writer cuts off the one that did not fit) and exits with 1.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>

#include "bcnav_version.hpp"
#include "hal/common/line_buffered_output.hpp"
#include "hal/common/stop_signal.hpp"
#include "idl/wire/participant.hpp"
#include "tools/record/recorder.hpp"

namespace {

using namespace bcnav;
using Clock = std::chrono::steady_clock;

std::string default_file_name() {
  std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[64];
  std::strftime(buf, sizeof buf, "bcnav-%Y%m%d-%H%M%S.mcap", &tm);
  return buf;
}

std::string human_bytes(double b) {
  const char* unit[] = {"B", "KiB", "MiB", "GiB"};
  int u = 0;
  while (b >= 1024.0 && u < 3) {
    b /= 1024.0;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", b, unit[u]);
  return buf;
}

void print_report(const std::vector<tools::record::TopicReport>& topics, double seconds,
                  const tools::record::QueueStats& q, const std::string& path,
                  std::uint64_t on_disk) {
  std::printf("%-22s %-30s %9s %11s %9s %6s %7s %7s\n", "topic", "type", "messages", "bytes",
              "rate Hz", "lost", "dropped", "schema");
  std::uint64_t messages = 0;
  std::uint64_t bytes = 0;
  std::uint64_t lost = 0;
  for (const auto& t : topics) {
    const std::uint64_t l = t.lost_middleware + t.lost_gaps;
    std::printf("%-22s %-30s %9llu %11s %9.2f %6llu %7llu %7s\n", t.topic.c_str(),
                t.type_name.c_str(), static_cast<unsigned long long>(t.messages),
                human_bytes(static_cast<double>(t.bytes)).c_str(),
                seconds > 0 ? static_cast<double>(t.messages) / seconds : 0.0,
                static_cast<unsigned long long>(l), static_cast<unsigned long long>(t.dropped),
                t.schema_source.c_str());
    messages += t.messages;
    bytes += t.bytes;
    lost += l + t.dropped;
  }
  std::printf("total: %llu messages, %s of samples, %s on disk in %.1f s -> %s\n",
              static_cast<unsigned long long>(messages),
              human_bytes(static_cast<double>(bytes)).c_str(),
              human_bytes(static_cast<double>(on_disk)).c_str(), seconds, path.c_str());
  if (lost > 0) {
    std::printf(
        "lost: %llu samples (lost = missed by the middleware or sequence gaps, dropped = "
        "write queue full)\n",
        static_cast<unsigned long long>(lost));
  }
  if (q.peak_bytes > 0)
    std::printf("write queue peak: %s\n", human_bytes(static_cast<double>(q.peak_bytes)).c_str());
}

void write_stats(const std::string& path, const std::vector<tools::record::TopicReport>& topics,
                 double seconds, const tools::record::QueueStats& q, std::uint64_t on_disk,
                 std::uint64_t messages_on_disk) {
  std::ofstream out(path);
  out << "{\n  \"seconds\": " << seconds << ",\n  \"bytes_on_disk\": " << on_disk
      << ",\n  \"messages_on_disk\": " << messages_on_disk
      << ",\n  \"queue_dropped\": " << q.dropped << ",\n  \"topics\": [\n";
  for (std::size_t i = 0; i < topics.size(); ++i) {
    const auto& t = topics[i];
    out << "    {\"topic\": \"" << t.topic << "\", \"type\": \"" << t.type_name
        << "\", \"schema_source\": \"" << t.schema_source << "\", \"messages\": " << t.messages
        << ", \"bytes\": " << t.bytes << ", \"lost_middleware\": " << t.lost_middleware
        << ", \"lost_gaps\": " << t.lost_gaps << ", \"dropped\": " << t.dropped << "}"
        << (i + 1 < topics.size() ? ",\n" : "\n");
  }
  out << "  ]\n}\n";
}

std::set<std::string> split(const std::vector<std::string>& items) {
  std::set<std::string> out;
  for (const std::string& item : items) {
    std::size_t start = 0;
    while (start <= item.size()) {
      const std::size_t comma = item.find(',', start);
      const std::string part =
          item.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      if (!part.empty()) out.insert(part);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  bcnav::hal::line_buffered_output();
  CLI::App app{"bcnav-record: record DDS topics to an MCAP file (omgidl schemas, CDR messages)"};
  std::string path;
  int domain = 0;
  std::vector<std::string> topics;
  std::vector<std::string> exclude;
  std::string compression = "zstd";
  std::uint64_t chunk_bytes = 1u << 20;
  double duration_s = 0.0;
  double wait_s = 0.0;
  double type_timeout_s = 3.0;
  std::uint64_t queue_mib = 512;
  std::string stats_path;
  std::string secure_dir;
  bool quiet = false;
  app.add_option("-o,--output", path, "MCAP file to write (default bcnav-<UTC time>.mcap)");
  app.add_option("--domain", domain, "DDS domain id")->capture_default_str();
  app.add_option("--topics", topics, "only these topics (comma-separated or repeated)");
  app.add_option("--exclude", exclude, "never these topics");
  app.add_option("--compression", compression, "chunk compression: zstd, lz4 or none")
      ->capture_default_str();
  app.add_option("--chunk-size", chunk_bytes, "uncompressed bytes per chunk")
      ->capture_default_str();
  app.add_option("--duration", duration_s,
                 "stop this many seconds after the first topic was subscribed (0 = until a "
                 "signal); the wait for topics before that is --wait's")
      ->capture_default_str();
  app.add_option("--wait", wait_s,
                 "give up when no topic appeared after this many seconds (0 = wait until stopped)")
      ->capture_default_str();
  app.add_option("--type-timeout", type_timeout_s, "seconds to wait for a type over TypeLookup")
      ->capture_default_str();
  app.add_option("--queue-mib", queue_mib, "write queue bound; beyond it samples are dropped")
      ->capture_default_str();
  app.add_option("--stats", stats_path, "write the per-topic report as JSON at exit");
  app.add_flag("--quiet", quiet, "no progress lines");
  app.add_option("--secure", secure_dir,
                 "DDS-Security folder (tools/make-secure-dir.sh): authenticate as the recorder "
                 "identity (reads every topic, writes none)");
  CLI11_PARSE(app, argc, argv);
  wire::warn_if_insecure("bcnav-record", secure_dir, domain);

  const auto comp = mcap::parse_compression(compression);
  if (!comp) {
    std::fprintf(stderr, "bcnav-record: unknown --compression '%s' (zstd, lz4 or none)\n",
                 compression.c_str());
    return 2;
  }
  if (path.empty()) path = default_file_name();
  hal::install_stop_signals();

  try {
    tools::introspect::IntrospectionParticipant participant(domain, "bcnav-record", secure_dir,
                                                            "recorder");
    mcap::WriterOptions wo;
    wo.compression = *comp;
    wo.chunk_bytes = chunk_bytes;
    wo.library = std::string("bcnav-record ") + bcnav::kVersion;
    mcap::Writer writer(path, wo);
    writer.add_metadata("bcnav-record", {{"domain", std::to_string(domain)},
                                         {"bcnav_version", bcnav::kVersion},
                                         {"bcnav_revision", bcnav::kRevision},
                                         {"fastdds_version", bcnav::kFastDdsVersion},
                                         {"compression", std::string(mcap::name_of(*comp))}});
    tools::record::WriteQueue queue(writer, queue_mib << 20);
    tools::record::RecorderOptions ro;
    ro.topics = split(topics);
    ro.exclude = split(exclude);
    ro.type_timeout = std::chrono::milliseconds(static_cast<long>(type_timeout_s * 1000));
    tools::record::Recorder recorder(participant, writer, queue, ro);

    if (!quiet)
      std::printf("[bcnav-record] domain %d -> %s (%s)\n", domain, path.c_str(),
                  compression.c_str());
    std::fflush(stdout);
    const auto start = Clock::now();
    auto last_progress = start;
    // --duration is the recording's length, so it counts from the first subscription: a
    // recorder started beside a simulation that takes a while to appear (a loaded machine)
    // still records that long.
    std::optional<Clock::time_point> recording_since;
    std::vector<std::string> notes;
    bool timed_out = false;
    std::string write_error;  // the file could not be written: stop recording
    while (!hal::stop_requested()) {
      if (write_error.empty()) write_error = queue.stats().error;
      if (!write_error.empty()) {
        std::fprintf(stderr, "bcnav-record: %s; stopping\n", write_error.c_str());
        break;
      }
      const auto now = Clock::now();
      const double elapsed = std::chrono::duration<double>(now - start).count();
      if (!recording_since && recorder.subscribed() > 0) recording_since = now;
      if (duration_s > 0 && recording_since &&
          std::chrono::duration<double>(now - *recording_since).count() >= duration_s) {
        break;
      }
      notes.clear();
      try {
        for (const std::string& t : recorder.poll(notes)) {
          if (!quiet) std::printf("[bcnav-record] recording %s\n", t.c_str());
        }
      } catch (const mcap::Error& e) {
        write_error = e.what();  // a schema or channel record that could not be written
        continue;
      }
      for (const std::string& n : notes) std::fprintf(stderr, "[bcnav-record] %s\n", n.c_str());
      if (wait_s > 0 && recorder.subscribed() == 0 && elapsed >= wait_s) {
        timed_out = true;
        break;
      }
      if (!quiet && now - last_progress >= std::chrono::seconds(5)) {
        last_progress = now;
        std::uint64_t m = 0;
        for (const auto& r : recorder.report()) m += r.messages;
        std::printf("[bcnav-record] %.0f s: %zu topics, %llu messages, %s on disk\n", elapsed,
                    recorder.subscribed(), static_cast<unsigned long long>(m),
                    human_bytes(static_cast<double>(writer.bytes_on_disk())).c_str());
      }
      std::fflush(stdout);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    recorder.unsubscribe();
    queue.stop();
    tools::record::QueueStats qs = queue.stats();
    if (qs.error.empty()) qs.error = write_error;
    try {
      writer.close();
    } catch (const mcap::Error& e) {
      if (qs.error.empty()) qs.error = e.what();  // the last chunk or the summary did not fit
    }
    const auto report = recorder.report();
    if (!quiet || timed_out) {
      if (timed_out) {
        std::fprintf(stderr, "bcnav-record: no topic appeared on domain %d within %.1f s\n", domain,
                     wait_s);
      }
    }
    print_report(report, seconds, qs, path, writer.bytes_on_disk());
    if (!stats_path.empty())
      write_stats(stats_path, report, seconds, qs, writer.bytes_on_disk(),
                  writer.messages_on_disk());
    if (!qs.error.empty()) {
      std::fprintf(stderr, "bcnav-record: writing %s failed: %s\n", path.c_str(), qs.error.c_str());
      return 1;
    }
    return timed_out ? 1 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-record: %s\n", e.what());
    return 1;
  }
}
