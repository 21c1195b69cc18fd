// bcnav-controller: the robot's controller as a process. Composition only: it parses the
// command line, makes the networks, the learner, a board (DDS, loopback or replay: boards.hpp),
// the event log and the controller, runs the loop, and reports. Everything that allocates
// happens here, before the loop starts or after it ends.
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "firmware_like/app/boards.hpp"
#include "firmware_like/app/console.hpp"
#include "firmware_like/app/options.hpp"
#include "firmware_like/control/controller.hpp"
#include "firmware_like/control/realtime.hpp"
#include "hal/common/line_buffered_output.hpp"
#include "hal/common/monotonic.hpp"
#include "hal/common/stop_signal.hpp"
#include "idl/wire/participant.hpp"

namespace {

using namespace bcnav;
using namespace bcnav::fw;

// A weights file must hold exactly the network the command line asks for.
std::optional<std::string> load_weights(nn::Model& model, const std::string& path,
                                        const app::Options& o) {
  nn::Arch in_file;
  if (o.net != nn::Shape::kConv && !nn::read_weights_arch(path, in_file) &&
      nn::describe(in_file) != model.describe()) {
    return "weights file " + path + " holds " + nn::describe(in_file) + ", but --net " +
           nn::to_string(o.net) + " --cells " + cells::to_string(o.controller.labels.kind) +
           " needs " + model.describe();
  }
  if (auto err = model.load(path)) {
    return err->message + " (--net " + std::string(nn::to_string(o.net)) + " --cells " +
           cells::to_string(o.controller.labels.kind) + " is " + model.describe() + ")";
  }
  return std::nullopt;
}

nn::ModelOptions model_options(const app::Options& o) {
  nn::ModelOptions mo = o.model;
  mo.network.seed = o.net_seed;
  mo.network.threads = o.nn_threads;
  mo.network.train = o.train;
  return mo;
}

std::unique_ptr<control::ReplayTrainer> make_replay(const app::Options& o, const nn::Model& net) {
  if (!o.replay) return nullptr;
  auto replay =
      std::make_unique<control::ReplayTrainer>(o.replay_options, net.input_size(), net.outputs(),
                                               cells::is_boundary(o.controller.labels.kind));
  const std::string& file = o.replay_options.file;
  if (!file.empty() && std::ifstream(file).good()) {
    if (auto err = replay->load(file)) throw std::invalid_argument(*err);
  }
  std::printf("[bcnav-controller] %s\n", replay->describe().c_str());
  return replay;
}

std::unique_ptr<control::Learner> make_learner(const app::Options& o, bool threaded) {
  const int outputs = cells::cell_count(o.controller.labels.kind);
  const nn::ModelOptions mo = model_options(o);
  auto master = nn::make_model(o.net, outputs, mo);
  std::printf("[bcnav-controller] network %s\n", master->describe().c_str());
  if (o.net == nn::Shape::kConv) {
    std::string weights = "all 1";
    if (!mo.conv.output_weights.empty()) {
      weights.clear();
      for (const float w : mo.conv.output_weights) {
        char v[16];
        std::snprintf(v, sizeof v, "%s%g", weights.empty() ? "" : " ", static_cast<double>(w));
        weights += v;
      }
    }
    std::printf("[bcnav-controller] optimizer %s, loss %s, cell weights %s\n",
                nn::describe(mo.conv.optimizer).c_str(), nn::to_string(mo.conv.loss),
                weights.c_str());
  }
  if (!o.weights.empty()) {
    if (auto err = load_weights(*master, o.weights, o)) throw std::invalid_argument(*err);
    std::printf("[bcnav-controller] loaded %s (%s, %llu updates)\n", o.weights.c_str(),
                master->describe().c_str(), static_cast<unsigned long long>(master->train_steps()));
  }
  auto replay = make_replay(o, *master);
  const bool int8 = o.controller.inference == control::Inference::kInt8;
  if (!threaded) {
    return std::make_unique<control::InlineLearner>(std::move(master), int8, std::move(replay));
  }
  std::array<std::unique_ptr<nn::Model>, 3> spares;
  for (auto& s : spares) s = nn::make_model(o.net, outputs, mo);
  return std::make_unique<control::ThreadedLearner>(
      std::move(master), std::move(spares), int8,
      [] {
        const control::RealtimeResult r = control::lower_thread_priority();
        if (!r.ok())
          std::fprintf(stderr, "[bcnav-controller] learner thread: %s\n", r.message.data());
      },
      std::move(replay));
}

void write_stats(const std::string& path, const app::Options& o, const control::Controller& c,
                 const control::LearnerStats& ls, double control_s, double wall_s,
                 const std::string& board_field) {
  std::ofstream out(path);
  const control::ControllerSummary& s = c.summary();
  const control::StageStats& st = c.loop_stats();
  out << "{\n"
      << "  \"mode\": \"" << control::to_string(o.controller.mode) << "\",\n"
      << "  \"cells\": \"" << cells::to_string(o.controller.labels.kind) << "\",\n"
      << "  \"infer\": \"" << control::to_string(o.controller.inference) << "\",\n"
      << "  \"policy\": \"" << control::to_string(o.controller.cnn_policy) << "\",\n"
      << "  \"clock\": \"" << (o.lockstep ? "lockstep" : "realtime") << "\",\n"
      << "  \"control_s\": " << control_s << ",\n"
      << "  \"wall_s\": " << wall_s << ",\n"
      << "  \"ticks\": " << s.ticks << ",\n"
      << "  \"frames\": " << s.frames << ",\n"
      << "  \"forwards\": " << s.forwards << ",\n"
      << "  \"training_samples\": " << s.training_samples << ",\n"
      << "  \"trained\": " << ls.samples << ",\n"
      << "  \"dropped_samples\": " << ls.dropped << ",\n"
      << "  \"weight_swaps\": " << ls.weight_swaps << ",\n"
      << "  \"updates\": " << ls.updates << ",\n"
      << "  \"weights_staleness_mean_ms\": " << ls.staleness_mean_ms << ",\n"
      << "  \"weights_staleness_max_ms\": " << ls.staleness_max_ms << ",\n"
      << "  \"mean_frame_loss\": " << (s.loss_count ? s.loss_sum / double(s.loss_count) : 0.0)
      << ",\n"
      << "  \"train_loss_first20\": " << s.train_loss_first << ",\n"
      << "  \"train_loss_last20\": " << s.train_loss_last << ",\n"
      << "  \"interventions\": " << s.interventions << ",\n"
      << "  \"contacts\": " << s.contacts << ",\n"
      << "  \"failsafe_events\": " << s.failsafe_events << ",\n"
      << "  \"failsafe_ticks\": " << s.failsafe_ticks << ",\n"
      << "  \"overruns\": " << st.overruns() << ",\n"
      << "  \"skipped_cycles\": " << st.skipped_cycles() << ",\n"
      << "  \"clock_restarts\": " << s.clock_restarts << ",\n"
      << "  \"drive_digest\": \"" << std::hex << s.drive_digest << std::dec << "\",\n";
  if (!board_field.empty()) out << "  " << board_field << ",\n";
  out << "  \"stages\": {";
  for (std::size_t i = 0; i < st.stage_count(); ++i) {
    const auto& t = st.stage(i);
    out << (i ? ", " : "") << "\"" << st.stage_name(i) << "\": {\"mean_us\": " << t.us.mean()
        << ", \"max_us\": " << t.us.max() << ", \"p99_us\": " << t.histogram.quantile_us(0.99)
        << "}";
  }
  out << "},\n  \"faults\": {";
  bool first = true;
  c.monitor().for_each_count([&](control::Input in, control::Fault f, std::uint64_t n) {
    out << (first ? "" : ", ") << "\"" << control::input_name(in) << ": " << control::fault_name(f)
        << "\": " << n;
    first = false;
  });
  out << "}\n}\n";
}

int run(const app::Options& o) {
  const bool lockstep = o.lockstep;
  const bool threaded_learner = !lockstep;  // lockstep trains inside the tick: reproducible
  auto learner = make_learner(o, threaded_learner);

  const std::unique_ptr<app::OwnedBoard> board =
      app::make_board(o, learner->master().input_width(), learner->master().input_height());
  const hal::Board drivers = board->board();

  app::TeeTelemetry tee(drivers.telemetry);
  hal::Board wired{drivers.clock, drivers.scanner, drivers.camera,
                   drivers.pose,  drivers.contact, drivers.drive,
                   tee,           drivers.link};
  control::EventLog log(o.log_path);

  std::printf(
      "[bcnav-controller] %s board, %s clock, cells %s, %s net, mode %s, CNN policy %s, %s "
      "inference, %s learner, domain %d\n",
      o.board == app::BoardKind::kDds        ? "dds"
      : o.board == app::BoardKind::kLoopback ? "loopback"
                                             : "replay",
      lockstep ? "lockstep" : "realtime", cells::to_string(o.controller.labels.kind),
      nn::to_string(o.net), control::to_string(o.controller.mode),
      control::to_string(o.controller.cnn_policy), control::to_string(o.controller.inference),
      threaded_learner ? "threaded" : "inline", o.domain);
  if (o.controller.mode != control::Mode::kTrainLaser &&
      !cells::is_boundary(o.controller.labels.kind)) {
    std::printf("[bcnav-controller] %s cells say nothing about walls: the laser drives\n",
                cells::to_string(o.controller.labels.kind));
  }
  if (o.controller.mode == control::Mode::kTest && o.weights.empty()) {
    std::printf("[bcnav-controller] warning: testing an untrained network (no --weights)\n");
  }
  std::fflush(stdout);
  if (o.board == app::BoardKind::kDds)
    wire::warn_if_insecure("bcnav-controller", o.secure_dir, o.domain);

  if (const std::optional<int> not_ready = board->wait_until_ready()) return *not_ready;
  std::unique_ptr<nn::Model> untrained;
  if (o.score_untrained) {
    untrained =
        nn::make_model(o.net, cells::cell_count(o.controller.labels.kind), model_options(o));
  }
  control::Controller controller(wired, *learner, log, o.controller, untrained.get());
  std::atomic<bool> stop{false};
  app::Console console(
      tee, o.print_every_s, hal::stop_flag(),
      [&] {
        std::printf("[bcnav-controller] signal: stopping\n");
        std::fflush(stdout);
        stop.store(true);
        // Lockstep: wake the wait for the next tick now. Real time: the loop ends within a
        // period and its last command, a stop, must still go out before the board stops.
        if (lockstep) board->stop();
      },
      [&controller] { return controller.waits(); });
  if (o.rt) {
    const control::RealtimeResult r = control::enable_realtime(o.rt_priority);
    std::printf("[bcnav-controller] --rt: %s\n", r.message.data());
  }

  const std::int64_t wall0 = hal::monotonic_ns();  // the host clock, for the summary only
  const std::int64_t ran_ns = controller.run(stop, static_cast<std::int64_t>(o.duration_s * 1e9));
  const double wall_s = static_cast<double>(hal::monotonic_ns() - wall0) * 1e-9;

  // Leave the robot stopped: the last command it hears is a stop.
  hal::DriveCommand halt;
  halt.stamp_ns = wired.clock.now_ns();
  halt.stop = true;
  if (!lockstep) wired.drive.write(halt);
  learner->stop();
  console.stop();
  board->stop();

  std::printf("\n[bcnav-controller] ran %.2f s of control time in %.2f s wall (%.1fx)\n",
              static_cast<double>(ran_ns) * 1e-9, wall_s,
              wall_s > 0 ? static_cast<double>(ran_ns) * 1e-9 / wall_s : 0.0);
  control::print_table(controller.loop_stats(), stdout);
  const control::ControllerSummary& s = controller.summary();
  const control::LearnerStats ls = learner->stats();
  std::printf(
      "frames %llu, inferences %llu, training samples %llu (trained %llu, dropped %llu), "
      "interventions %u, contacts %u, failsafe %llu times / %llu ticks\n",
      static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.forwards),
      static_cast<unsigned long long>(s.training_samples),
      static_cast<unsigned long long>(ls.samples), static_cast<unsigned long long>(ls.dropped),
      s.interventions, s.contacts, static_cast<unsigned long long>(s.failsafe_events),
      static_cast<unsigned long long>(s.failsafe_ticks));
  if (s.loss_count > 0) {
    std::printf("mean loss per frame (prediction against the laser's labels) %.4f\n",
                s.loss_sum / static_cast<double>(s.loss_count));
  }
  if (ls.samples > 0) {
    std::printf(
        "training loss (before each sample's update): first 20 samples %.4f, last 20 %.4f\n",
        s.train_loss_first, s.train_loss_last);
  }
  std::array<char, 2048> faults{};
  if (controller.monitor().format_counts(faults) > 0)
    std::printf("input faults (episodes; the start-up wait for each first sample is one):\n%s",
                faults.data());
  if (log.enabled()) {
    std::printf("event log %s: %llu records (%llu dropped)\n", o.log_path.c_str(),
                static_cast<unsigned long long>(log.written()),
                static_cast<unsigned long long>(log.dropped()));
  }

  const app::BoardReport board_report = board->report();
  int code = board_report.exit_code;
  if (control::ReplayTrainer* trainer = learner->replay();
      trainer && !o.replay_options.file.empty()) {
    if (auto err = trainer->save(o.replay_options.file)) {
      std::fprintf(stderr, "[bcnav-controller] cannot save the replay buffer: %s\n", err->c_str());
      code = 1;
    } else {
      std::printf("replay buffer (%d frames of %llu seen) saved to %s\n", trainer->buffer().size(),
                  static_cast<unsigned long long>(trainer->buffer().seen()),
                  o.replay_options.file.c_str());
    }
  }
  if (ls.updates > 0 && threaded_learner) {
    std::printf(
        "learner: %llu updates in %.1f s (%.1f per second), published weights %.0f ms "
        "old on average (at most %.0f ms)\n",
        static_cast<unsigned long long>(ls.updates), wall_s,
        wall_s > 0 ? static_cast<double>(ls.updates) / wall_s : 0.0, ls.staleness_mean_ms,
        ls.staleness_max_ms);
  }
  if (!o.save_weights.empty()) {
    if (auto err = learner->master().save(o.save_weights)) {
      std::fprintf(stderr, "[bcnav-controller] cannot save weights: %s\n", err->message.c_str());
      code = 1;
    } else {
      std::printf("weights saved to %s\n", o.save_weights.c_str());
    }
  }
  if (!o.stats_path.empty())
    write_stats(o.stats_path, o, controller, ls, static_cast<double>(ran_ns) * 1e-9, wall_s,
                board_report.stats_field);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  bcnav::hal::line_buffered_output();
  app::Options options;
  int exit_code = 0;
  if (!app::parse_options(argc, argv, options, exit_code)) return exit_code;
  hal::install_stop_signals();
  try {
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bcnav-controller: %s\n", e.what());
    return 2;
  }
}
