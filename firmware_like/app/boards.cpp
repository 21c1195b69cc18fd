#include "firmware_like/app/boards.hpp"

#include <chrono>
#include <cstdio>
#include <string>

#include "hal/common/stop_signal.hpp"
#include "hal/dds/dds_board.hpp"
#include "hal/loopback/loopback_board.hpp"
#include "hal/replay/mcap_source.hpp"
#include "hal/replay/replay_board.hpp"

namespace bcnav::fw::app {
namespace {

// --hal dds: the simulation (or a robot) over the wire. In lockstep, nothing happens before
// the simulation's clock arrives.
class OwnedDdsBoard final : public OwnedBoard {
 public:
  explicit OwnedDdsBoard(const hal::dds::DdsBoardOptions& options)
      : dds_(options), options_(options) {}

  hal::Board board() override { return dds_.board(); }

  std::optional<int> wait_until_ready() override {
    if (!options_.lockstep) return std::nullopt;
    std::printf("[bcnav-controller] waiting for the simulation's clock on domain %d...\n",
                options_.domain);
    std::fflush(stdout);
    hal::Clock& clock = dds_.board().clock;
    int waited = 0;
    while (!hal::stop_requested() && clock.sleep_until(0) == hal::Wake::kTimedOut) {
      if (++waited % 10 == 0) {
        std::printf(
            "[bcnav-controller] still no simulation clock after %d s (is bcnav-sim "
            "running on domain %d?)\n",
            waited, options_.domain);
        std::fflush(stdout);
      }
    }
    if (hal::stop_requested()) {
      std::printf("[bcnav-controller] signal before the simulation started: nothing to do\n");
      return 0;
    }
    return std::nullopt;
  }

  void stop() override { dds_.stop(); }

  // What the wire delivered: per sensor topic the samples received and those missing by
  // header.seq (the lossy-wire promise: what did not arrive is counted), and failed writes.
  BoardReport report() override {
    static constexpr const char* kNames[hal::dds::kSensorTopics] = {"scan", "pose", "camera",
                                                                    "contact", "clock"};
    const hal::dds::DdsBoardStats st = dds_.stats();
    std::string json = "\"wire\": {";
    std::string line = "[bcnav-controller] wire:";
    for (std::size_t i = 0; i < hal::dds::kSensorTopics; ++i) {
      json += std::string(i ? ", " : "") + "\"" + kNames[i] +
              "\": {\"received\": " + std::to_string(st.received[i]) +
              ", \"seq_gaps\": " + std::to_string(st.seq_gaps[i]) +
              ", \"seq_resets\": " + std::to_string(st.seq_resets[i]) + "}";
      line += std::string(" ") + kNames[i] + " " + std::to_string(st.received[i]) + " (missing " +
              std::to_string(st.seq_gaps[i]) + ")";
    }
    json += ", \"sim_restarts\": " + std::to_string(st.sim_restarts) +
            ", \"failed_writes\": " + std::to_string(st.failed_writes) + "}";
    std::printf("%s, simulation restarts %llu, failed writes %llu\n", line.c_str(),
                static_cast<unsigned long long>(st.sim_restarts),
                static_cast<unsigned long long>(st.failed_writes));
    return {.exit_code = 0, .stats_field = json};
  }

 private:
  hal::dds::DdsBoard dds_;
  hal::dds::DdsBoardOptions options_;
};

// --hal loopback: the simulation in this process.
class OwnedLoopbackBoard final : public OwnedBoard {
 public:
  explicit OwnedLoopbackBoard(const hal::loopback::LoopbackBoardOptions& options)
      : loopback_(options) {}

  hal::Board board() override { return loopback_.board(); }
  void stop() override { loopback_.stop(); }

 private:
  hal::loopback::LoopbackBoard loopback_;
};

// --hal replay: a recorded lockstep run, whose drive commands the controller's are compared
// with.
class OwnedReplayBoard final : public OwnedBoard {
 public:
  OwnedReplayBoard(const std::string& recording, std::chrono::milliseconds patience)
      : recording_(recording),
        replay_(std::make_unique<bcnav::hal::replay::McapSource>(recording),
                hal::replay::ReplayBoardOptions{.patience = patience}) {}

  hal::Board board() override { return replay_.board(); }

  // The controller takes its period from the clock: wait for the recording's first tick.
  std::optional<int> wait_until_ready() override {
    hal::Clock& clock = replay_.board().clock;
    hal::Wake w = hal::Wake::kTimedOut;
    while (!hal::stop_requested() && (w = clock.sleep_until(0)) == hal::Wake::kTimedOut) {
    }
    if (w == hal::Wake::kReached) return std::nullopt;
    const hal::replay::ReplayBoardResult r = replay_.result();
    std::fprintf(stderr, "[bcnav-controller] replay of %s: %s\n", recording_.c_str(),
                 r.error ? r.error->c_str() : "stopped before the first tick");
    print_damage(r, stderr);
    return 2;
  }

  void stop() override { replay_.stop(); }

  BoardReport report() override {
    const hal::replay::ReplayBoardResult r = replay_.result();
    print_damage(r, stdout);
    std::printf("%s\n", r.report.line().c_str());
    std::string json = r.report.json();
    json.insert(json.size() - 1,
                ", \"finished\": " + std::string(r.finished ? "true" : "false") +
                    ", \"damage\": " + std::to_string(r.damage.size()) +
                    ", \"repeated_ticks\": " + std::to_string(r.repeated_ticks) +
                    ", \"incomplete_ticks\": " + std::to_string(r.incomplete_ticks));
    BoardReport out{.exit_code = 0, .stats_field = "\"replay\": " + json};
    if (r.error) {
      std::fprintf(stderr, "[bcnav-controller] replay stopped: %s\n", r.error->c_str());
      out.exit_code = 2;
    } else if (r.report.diverged()) {
      out.exit_code = 3;  // scripts tell "replayed, differs" from "could not replay" (2)
    }
    return out;
  }

 private:
  void print_damage(const hal::replay::ReplayBoardResult& r, std::FILE* to) const {
    for (const auto& d : r.damage) {
      std::fprintf(to, "[bcnav-controller] recording %s damaged at offset %llu: %s\n",
                   recording_.c_str(), static_cast<unsigned long long>(d.offset), d.what.c_str());
    }
  }

  std::string recording_;
  hal::replay::ReplayBoard replay_;
};

}  // namespace

std::unique_ptr<OwnedBoard> make_board(const Options& o, int camera_width, int camera_height) {
  const auto patience = std::chrono::milliseconds(static_cast<long>(o.lockstep_patience_s * 1000));
  switch (o.board) {
    case BoardKind::kDds:
      return std::make_unique<OwnedDdsBoard>(
          hal::dds::DdsBoardOptions{.domain = o.domain,
                                    .lockstep = o.lockstep,
                                    .lockstep_patience = patience,
                                    .secure_dir = o.secure_dir});
    case BoardKind::kReplay:
      return std::make_unique<OwnedReplayBoard>(o.recording, patience);
    case BoardKind::kLoopback:
      break;
  }
  return std::make_unique<OwnedLoopbackBoard>(
      hal::loopback::LoopbackBoardOptions{.world = o.world,
                                          .spawn = o.spawn,
                                          .seed = o.sim_seed,
                                          .camera_width = camera_width,
                                          .camera_height = camera_height,
                                          .patience = patience});
}

}  // namespace bcnav::fw::app
