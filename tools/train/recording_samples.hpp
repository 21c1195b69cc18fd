// One recording turned into training samples exactly as the controller forms them: for each
// camera frame, the labels cells::compute_labels gives on the newest scan and the newest pose
// stamped at or before the frame (in a lockstep recording: the same tick's). The frame is
// brought to the network's input size by area averaging when the camera was larger. A frame
// whose scan or pose is missing, older than the input monitor would accept, or malformed (the
// monitor's own checks: NaN, negative or absurd ranges, ray count, geometry, a non-finite
// pose) is left out and counted, as the controller would not have labelled it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "firmware_like/cells/labels.hpp"
#include "hal/replay/message_source.hpp"
#include "tools/train/sample_set.hpp"

namespace bcnav::tools::train {

struct SampleOptions {
  fw::cells::LabelConfig labels{};
  // At most this many frames per simulated second (kept frames at least 1/HZ apart); 0 = all.
  double frame_rate_hz = 0.0;
  // A scan or pose older than this (seconds before the frame) gives no label: the controller's
  // input monitor calls a scan or pose stale after 2 periods, 0.1 s at the default 20 Hz.
  double max_age_s = 0.1;
  // Damage in the file (a bad chunk, an undecodable message) is an error unless allowed; then
  // what is readable is used and each damage becomes a warning.
  bool allow_damage = false;
};

struct RecordingStats {
  std::string path;
  std::string world;
  int camera_frames = 0;          // decoded camera messages (duplicated stamps counted once)
  int samples = 0;                // added to the set
  int skipped_rate = 0;           // thinned by frame_rate_hz
  int skipped_no_input = 0;       // no scan or pose at or before the frame
  int skipped_stale = 0;          // the newest scan or pose older than max_age_s
  int skipped_invalid_label = 0;  // the input monitor or compute_labels refused the scan/pose
  int duplicate_frames = 0;       // a second camera message with a stamp already seen
  int source_width = 0, source_height = 0;  // of the recorded frames (the first one)
  bool resized = false;                     // area-averaged to the input size
  // The controller's own recorded targets (bcnav/activations of the same cell kind, matched by
  // stamp) against the labels computed here: a check that the samples are what it trained on.
  int recorded_targets_compared = 0;
  int recorded_targets_differing = 0;  // any cell more than 1e-5 apart
  double span_s = 0.0;                 // simulated seconds from the first to the last sample
  std::vector<std::string> warnings;   // damage passed over with allow_damage
};

// Reads `source` (named by source.name() in every message) and appends its samples, under
// `world`, to `set` (whose side and cells give the input size and the cell count). Throws
// InputError naming the file and the offset, topic or message: a missing or non-MCAP file,
// damage (unless allowed), no bcnav/camera, bcnav/scan or bcnav/pose messages, a camera frame
// that is not RGB8 or cannot be area-averaged to the input size, a cell count that does not
// match the label kind.
RecordingStats add_recording_samples(hal::replay::MessageSource& source, const std::string& world,
                                     const SampleOptions& options, SampleSet& set);
// The same for an MCAP file.
RecordingStats add_recording_samples(const std::string& path, const std::string& world,
                                     const SampleOptions& options, SampleSet& set);

}  // namespace bcnav::tools::train
