#include "tools/experiment/scheduler.hpp"

#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "hal/common/stop_signal.hpp"
#include "tools/experiment/monitor.hpp"

namespace bcnav::tools::experiment {

namespace fs = std::filesystem;

namespace {

enum class State { kPending, kRunning, kDone, kEnded };  // kEnded: failed or interrupted

class Plan {
 public:
  Plan(const std::vector<PlannedRun>& runs, analysis::Manifest& m, std::string manifest_path,
       const ExecutorOptions& options, Progress& progress)
      : runs_(runs),
        m_(m),
        manifest_path_(std::move(manifest_path)),
        options_(options),
        progress_(progress),
        state_(runs.size(), State::kPending),
        critical_(critical_path_s(runs)) {}

  void job(int lane, int domain) {
    ExecutorOptions o = options_;
    o.domain = domain;
    o.abort = &abort_;
    Monitor monitor(domain, o.secure_dir);
    for (;;) {
      int i = -1;
      {
        std::unique_lock lock(mutex_);
        // Wait for a ready run; give up when nothing is ready and nothing running could make
        // one ready (all done, or the chain ahead of the rest ended), or on a stop.
        changed_.wait(lock, [&] { return stopped() || (i = next_ready()) >= 0 || running_ == 0; });
        if (stopped() || i < 0) return;
        state_[static_cast<std::size_t>(i)] = State::kRunning;
        ++running_;
      }
      const PlannedRun& run = runs_[static_cast<std::size_t>(i)];
      progress_.start_run(lane, run, i);
      const RunResult r = execute_run(run, o, monitor,
                                      [&](const MonitorSnapshot& s) { progress_.update(lane, s); });
      finish(lane, i, r);
    }
  }

  int exit_code() const { return exit_code_; }
  void wake() {
    std::lock_guard lock(mutex_);
    changed_.notify_all();
  }

 private:
  bool stopped() const { return abort_.load() || hal::stop_requested(); }

  // The ready run with the longest chain still waiting for it (ties: the plan's order).
  int next_ready() const {
    int best = -1;
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      if (state_[i] != State::kPending) continue;
      const int dep = runs_[i].depends_on;
      if (dep >= 0 && state_[static_cast<std::size_t>(dep)] != State::kDone) continue;
      if (best < 0 || critical_[i] > critical_[static_cast<std::size_t>(best)]) {
        best = static_cast<int>(i);
      }
    }
    return best;
  }

  // The weights at the end of a training cycle, kept under their cycle's name.
  std::string copy_weights(const PlannedRun& run, const analysis::RunEntry& e) const {
    if (run.copy_weights_to.empty()) return {};
    std::error_code ec;
    const fs::path to = fs::path(options_.out_dir) / run.copy_weights_to;
    fs::create_directories(to.parent_path(), ec);
    fs::copy_file(fs::path(options_.out_dir) / e.weights_out, to,
                  fs::copy_options::overwrite_existing, ec);
    if (!ec) return {};
    return "cannot copy the weights " + e.weights_out + " to " + run.copy_weights_to + ": " +
           ec.message();
  }

  void finish(int lane, int i, const RunResult& r) {
    const PlannedRun& run = runs_[static_cast<std::size_t>(i)];
    std::lock_guard lock(mutex_);
    analysis::RunEntry& e = m_.runs[static_cast<std::size_t>(i)];
    e.wall_s = r.wall_s;
    e.status = r.outcome == RunOutcome::kDone     ? "done"
               : r.outcome == RunOutcome::kFailed ? "failed"
                                                  : "interrupted";
    e.error = r.error;
    e.startup_failures = r.startup_failures;
    for (const std::string& f : r.startup_failures) {
      progress_.message("bcnav-experiment: run " + std::to_string(i + 1) + "/" +
                        std::to_string(runs_.size()) + ": its processes never connected (" + f +
                        "); started it again\n");
    }
    if (r.outcome == RunOutcome::kDone) {
      if (const std::string err = copy_weights(run, e); !err.empty()) {
        e.status = "failed";
        e.error = err;
      }
    }
    const bool done = e.status == "done";
    state_[static_cast<std::size_t>(i)] = done ? State::kDone : State::kEnded;
    --running_;
    progress_.end_run(lane, done);
    if (e.status == "failed") {
      progress_.message("bcnav-experiment: run " + std::to_string(i + 1) + "/" +
                        std::to_string(runs_.size()) + " failed: " + e.error + "\n" + r.detail);
      exit_code_ = 1;
      abort_.store(true);  // stop the other jobs: the experiment ends here
    } else if (e.status == "interrupted") {
      if (exit_code_ == 0 && hal::stop_requested()) exit_code_ = 130;
      if (hal::stop_requested()) {
        progress_.message("bcnav-experiment: " + e.error + "; children stopped\n");
      }
    }
    analysis::write_manifest(m_, manifest_path_);
    changed_.notify_all();
  }

  const std::vector<PlannedRun>& runs_;
  analysis::Manifest& m_;
  const std::string manifest_path_;
  const ExecutorOptions& options_;
  Progress& progress_;

  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<State> state_;            // under mutex_
  const std::vector<double> critical_;  // critical_path_s of each run
  int running_ = 0;                     // under mutex_
  int exit_code_ = 0;                   // under mutex_ (read after the jobs joined)
  std::atomic<bool> abort_{false};
};

}  // namespace

int run_plan(const std::vector<PlannedRun>& runs, analysis::Manifest& m,
             const std::string& manifest_path, const ExecutorOptions& options,
             const std::vector<int>& domains, Progress& progress) {
  Plan plan(runs, m, manifest_path, options, progress);
  std::vector<std::thread> jobs;
  for (std::size_t lane = 0; lane < domains.size(); ++lane) {
    jobs.emplace_back([&plan, lane, d = domains[lane]] { plan.job(static_cast<int>(lane), d); });
  }
  // Ctrl-C wakes a job that waits for a run to become ready only through this poll: the
  // signal handler cannot notify a condition variable.
  std::atomic<bool> joined{false};
  std::thread waker([&] {
    while (!joined.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (hal::stop_requested()) plan.wake();
    }
  });
  for (auto& j : jobs) j.join();
  joined.store(true);
  waker.join();
  if (plan.exit_code() == 0 && hal::stop_requested()) return 130;
  return plan.exit_code();
}

}  // namespace bcnav::tools::experiment
