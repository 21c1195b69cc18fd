// One run as the analysis sees it: what the robot did and what the controller predicted, read
// back from the run's MCAP recording (pose, drive, contacts, activations) and the controller's
// event log (training losses, interventions). Times are simulated seconds from the run's first
// tick.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace bcnav::tools::analysis {

inline constexpr int kMaxCells = 24;

struct PoseSample {  // bcnav/pose, every tick
  double t_s = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  double forward_mps = 0;
};

struct DriveSample {  // bcnav/drive, every tick
  double t_s = 0;
  double linear_mps = 0, angular_rps = 0;
  bool stop = false;
};

struct ContactEvent {  // bcnav/contact with phase CONTACT_BEGIN
  double t_s = 0;
  double x_m = 0, y_m = 0;  // the contact point
  std::uint32_t surface_id = 0;
};

struct FrameSample {  // bcnav/activations, every camera frame; pose of the same tick
  double t_s = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  int count = 0;  // cells used
  std::array<float, kMaxCells> predicted{};
  std::array<float, kMaxCells> target{};
  float loss = 0;  // mean squared error over the cells, as the controller computed it
};

struct TrainSample {  // event log "train" rows: loss of each training sample before its update
  double t_s = 0;
  double loss = 0;
  double untrained_loss = 0;  // v3; 0 unless the controller ran with --score-untrained
  std::uint64_t samples = 0;  // samples trained so far in this run
};

struct Track {
  std::string cells;  // "b8", "b12", "b24", "g24", "hd12"
  int cell_count = 0;
  double duration_s = 0;  // simulated time from the first to the last tick
  std::vector<PoseSample> poses;
  std::vector<DriveSample> drives;
  std::vector<ContactEvent> contacts;
  std::vector<FrameSample> frames;
  std::vector<TrainSample> training;
  int interventions = 0;                     // safety-layer take-overs (event log)
  std::vector<double> intervention_times_s;  // when each intervention row was logged
  int logged_contacts = -1;  // the controller's own count (last event-log contact row's v0);
                             // -1 when the log has no contact row; a cross-check of contacts
  std::int64_t t0_ns = 0;    // stamp of the first tick/pose: every t_s is relative to it
  std::string recording;     // the files it was read from (for messages)
  std::string event_log;
  std::vector<std::string> damage;  // anything the recording reader reported, with offsets
};

// Reads `recording` (MCAP) and, when not empty, `event_log` (CSV). Throws std::runtime_error
// naming the file and what is wrong when the recording cannot be read at all; damage that
// still leaves messages readable goes into Track::damage.
Track load_track(const std::string& recording, const std::string& event_log);

}  // namespace bcnav::tools::analysis
