// bcnav-controller's command line, parsed into one struct.
#pragma once

#include <cstdint>
#include <string>

#include "firmware_like/control/controller.hpp"
#include "firmware_like/nn/model.hpp"

namespace bcnav::fw::app {

enum class BoardKind : std::uint8_t { kDds, kLoopback, kReplay };

struct Options {
  BoardKind board = BoardKind::kDds;
  bool lockstep = true;  // --clock lockstep|realtime (loopback is always lockstep)
  int domain = 0;
  std::string secure_dir{};  // --secure: DDS-Security as the "controller" identity (dds board)
  double duration_s = 0.0;   // control time; 0 = until SIGINT/SIGTERM
  double lockstep_patience_s = 1.0;

  control::ControllerConfig controller{};
  nn::Shape net = nn::Shape::kPaper;
  int nn_threads = 1;
  std::string weights;       // load before starting
  std::string save_weights;  // save at exit
  std::uint64_t net_seed = 1;
  nn::TrainOptions train{};  // SGD: the authors' lr 0.001, Nesterov momentum 0.9, 2 passes
  // --net conv: its input size, batch, optimizer and loss (the paper's nets train with SGD).
  nn::ModelOptions model{};
  // Replay: each training sample goes into a buffer and training is minibatches drawn from it
  // (replay.buffer.capacity 0 = off: the paper's one sample at a time).
  bool replay = false;
  control::ReplayOptions replay_options{};

  bool rt = false;
  int rt_priority = 50;

  std::string log_path;          // event log CSV
  bool score_untrained = false;  // an untrained copy scores every training frame (the log's v3)
  std::string stats_path;        // summary JSON at exit
  double print_every_s = 5.0;

  // Loopback only: the simulated robot in-process.
  std::string world;
  int spawn = 0;
  std::uint32_t sim_seed = 1;

  // Replay only: the recorded lockstep run (MCAP) whose ticks drive the controller.
  std::string recording;
};

// Parses argv; on --help or an error prints and returns the exit code in `exit_code` (and
// false).
bool parse_options(int argc, char** argv, Options& out, int& exit_code);

}  // namespace bcnav::fw::app
