#include "tools/experiment/run_executor.hpp"

#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "hal/common/stop_signal.hpp"
#include "tools/common/child.hpp"

namespace bcnav::tools::experiment {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string command_line(const std::string& program, const std::vector<std::string>& args) {
  std::string s = program;
  for (const auto& a : args) s += " " + a;
  return s;
}

struct Watch {
  const PlannedRun& run;
  const ExecutorOptions& o;
  std::vector<std::unique_ptr<Child>> children;  // recorder, controller, sim (as started)
  RunResult result;

  std::string where() const {
    return "run " + run.entry.id + " (world " + run.entry.world_path + ")";
  }
  void fail(const Child& c, const std::string& what) {
    result.outcome = RunOutcome::kFailed;
    result.error = c.name() + " (pid " + std::to_string(c.pid()) + ") " + what + " in " + where();
    result.detail = "last lines of " + c.log_path() + ":\n" + c.log_tail();
  }
  void interrupted(const std::string& when) {
    result.outcome = RunOutcome::kInterrupted;
    const int signal = hal::stop_signal();
    result.error = (signal != 0 ? "interrupted (signal " + std::to_string(signal) + ") "
                                : std::string("stopped (another job's run failed) ")) +
                   when + " in " + where();
  }
  // SIGINT lets the recorder close its file and the controller save its weights; what does not
  // exit within the grace is killed.
  void stop_all() {
    for (auto it = children.rbegin(); it != children.rend(); ++it) (*it)->signal(SIGINT);
    for (auto it = children.rbegin(); it != children.rend(); ++it)
      if (!(*it)->wait_for(o.stop_grace)) (*it)->stop(0ms);  // SIGKILL, reaped
  }
  Child& start(const std::string& name, const std::vector<std::string>& args) {
    const std::string program = o.bin_dir + "/" + name;
    const std::string log = (fs::path(o.out_dir) / run.entry.dir / (name + ".log")).string();
    children.push_back(std::make_unique<Child>(name, program, args, o.out_dir, log));
    return *children.back();
  }
  // A child that ended on its own: fine when 0, a failure otherwise.
  bool check_exit(const Child& c) {
    if (!c.exited() || c.status() == 0) return true;
    fail(c, "failed (" + c.describe_status() + ")");
    return false;
  }
};

}  // namespace

namespace {

RunResult execute_attempt(const PlannedRun& run, const ExecutorOptions& o, Monitor& monitor,
                          const RunTicker& ticker) {
  const auto t0 = Clock::now();
  Watch w{run, o, {}, {}};
  const fs::path dir = fs::path(o.out_dir) / run.entry.dir;
  fs::create_directories(dir);
  {
    std::ofstream cmds(dir / "commands.txt");
    cmds << "# run in " << fs::absolute(o.out_dir).string() << ", in this order\n";
    if (!run.record_args.empty()) cmds << command_line("bcnav-record", run.record_args) << "\n";
    cmds << command_line("bcnav-controller", run.controller_args) << "\n";
    cmds << command_line("bcnav-sim", run.sim_args) << "\n";
  }
  monitor.reset();
  auto finish = [&]() {
    w.stop_all();
    w.result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    return w.result;
  };

  try {
    Child* rec = run.record_args.empty() ? nullptr : &w.start("bcnav-record", run.record_args);
    Child& ctl = w.start("bcnav-controller", run.controller_args);

    // The recorder must be recording the controller's topics (its readers matched the
    // controller's writers) before the simulation starts, or their first samples would be
    // missing from the file.
    if (rec != nullptr) {
      const auto deadline = Clock::now() + o.recorder_ready_within;
      for (;;) {
        const std::string text = read_all(rec->log_path());
        if (text.find("recording bcnav/drive") != std::string::npos &&
            text.find("recording bcnav/activations") != std::string::npos &&
            text.find("recording bcnav/status") != std::string::npos)
          break;
        if (o.stopping()) {
          w.interrupted("while waiting for the recorder");
          return finish();
        }
        for (Child* c : {rec, &ctl}) {
          if (c->poll()) {
            if (!w.check_exit(*c)) return finish();
            w.fail(*c, "exited early (" + c->describe_status() + ")");
            return finish();
          }
        }
        if (Clock::now() > deadline) {
          w.fail(*rec, "was not recording the controller's topics within " +
                           std::to_string(o.recorder_ready_within.count()) + " s");
          w.result.never_connected = true;
          return finish();
        }
        std::this_thread::sleep_for(50ms);
      }
    }
    Child& sim = w.start("bcnav-sim", run.sim_args);
    const auto sim_started = Clock::now();
    std::optional<Clock::time_point> first_exit;

    for (;;) {
      std::this_thread::sleep_for(100ms);
      const MonitorSnapshot s = monitor.snapshot();
      if (ticker) ticker(s);
      if (o.stopping()) {
        w.interrupted("at " + std::to_string(static_cast<double>(s.sim_time_ns) * 1e-9) +
                      " s simulated");
        return finish();
      }
      const bool sim_done = sim.poll(), ctl_done = ctl.poll();
      if (!w.check_exit(sim) || !w.check_exit(ctl)) return finish();
      if (rec != nullptr && rec->poll()) {
        w.fail(*rec, "exited before the run ended (" + rec->describe_status() + ")");
        return finish();
      }
      if (sim_done && ctl_done) break;
      const auto now = Clock::now();
      // One ended cleanly, the other should follow within moments (same duration).
      if (sim_done || ctl_done) {
        if (!first_exit) first_exit = now;
        if (now - *first_exit > o.hang_after) {
          Child& other = sim_done ? ctl : sim;
          w.fail(other,
                 "did not exit within " + std::to_string(o.hang_after.count()) + " s of its peer");
          return finish();
        }
        continue;
      }
      if (!s.any_tick) {
        if (now - sim_started > o.first_tick_within) {
          w.fail(sim, "sent no tick within " + std::to_string(o.first_tick_within.count()) + " s");
          w.result.never_connected = true;
          return finish();
        }
        continue;
      }
      if (now - s.last_progress > o.hang_after) {
        const std::string stuck = " for " + std::to_string(o.hang_after.count()) + " s at tick " +
                                  std::to_string(s.last_tick);
        // Lockstep: the simulation waits for the answer to its tick; the controller waits for
        // the next tick. Whoever owes the other a message is the one that hangs.
        if (!s.any_answer || s.last_answered < s.last_tick)
          w.fail(ctl, "hangs: no answer to the simulation's tick" + stuck);
        else
          w.fail(sim, "hangs: tick answered but no new tick" + stuck);
        w.result.never_connected = !s.any_answer;  // not one tick answered: never connected
        return finish();
      }
    }

    if (rec != nullptr) {
      // The simulation waited for its last samples to be acknowledged; the recorder's listener
      // may still be queueing them on a loaded machine: a moment, then it closes the file.
      std::this_thread::sleep_for(1s);
      rec->signal(SIGINT);
      if (!rec->wait_for(o.recorder_stop_within)) {
        w.fail(*rec, "did not exit within " + std::to_string(o.recorder_stop_within.count()) +
                         " s of SIGINT");
        return finish();
      }
      if (!w.check_exit(*rec)) return finish();
    }
  } catch (const std::exception& e) {
    w.result.outcome = RunOutcome::kFailed;
    w.result.error = std::string(e.what()) + " in " + w.where();
    return finish();
  }
  return finish();
}

// Moves what a failed attempt left in the run's folder into <dir>/attempt-<n>/, so the next
// attempt starts clean and the failed one's logs are kept.
void keep_attempt(const fs::path& dir, int n) {
  const fs::path keep = dir / ("attempt-" + std::to_string(n));
  std::error_code ec;
  fs::create_directories(keep, ec);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("attempt-", 0) == 0) continue;
    if (name == "commands.txt") continue;  // the next attempt writes the same
    fs::rename(e.path(), keep / name, ec);
  }
}

}  // namespace

RunResult execute_run(const PlannedRun& planned, const ExecutorOptions& o, Monitor& monitor,
                      const RunTicker& ticker) {
  const PlannedRun run = o.domain >= 0 ? on_domain(planned, o.domain) : planned;
  std::vector<std::string> failures;
  double wall_s = 0;
  for (int attempt = 1;; ++attempt) {
    RunResult r = execute_attempt(run, o, monitor, ticker);
    wall_s += r.wall_s;
    const bool again = r.outcome == RunOutcome::kFailed && r.never_connected &&
                       attempt < o.startup_attempts && !o.stopping();
    if (!again) {
      r.wall_s = wall_s;
      r.startup_failures = std::move(failures);
      return r;
    }
    failures.push_back(r.error);
    keep_attempt(fs::path(o.out_dir) / run.entry.dir, attempt);
  }
}

}  // namespace bcnav::tools::experiment
