#include "experiment/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace bcnav::tools::experiment {

using Clock = std::chrono::steady_clock;

Progress::Progress(double total_sim_s, int total_runs, std::FILE* out)
    : out_(out),
      tty_(isatty(fileno(out)) != 0),
      total_sim_s_(total_sim_s),
      total_runs_(total_runs),
      t0_(Clock::now()),
      last_draw_(Clock::now()) {}

double Progress::wall_s() const { return std::chrono::duration<double>(Clock::now() - t0_).count(); }

void Progress::start_run(const PlannedRun& run, int index) {
  const auto& e = run.entry;
  std::string phase;
  if (e.variant == "laser" || e.variant == "blind")
    phase = "baseline";
  else if (e.phase == "train")
    phase = "train cycle " + std::to_string(e.cycle) + "/3";
  else
    phase = "test";
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s seed%llu %s %s run %d/%d", e.variant.c_str(),
                static_cast<unsigned long long>(e.seed), phase.c_str(), e.world.c_str(), index + 1,
                total_runs_);
  label_ = buf;
  run_sim_s_ = 0;
  run_duration_s_ = e.duration_s;
  interventions_ = 0;
  draw(true);
}

void Progress::update(const MonitorSnapshot& s) {
  if (s.any_tick) run_sim_s_ = static_cast<double>(s.sim_time_ns) * 1e-9;
  if (s.any_status && s.train_steps > 0) {
    loss_ = s.train_loss;
    have_loss_ = true;
  }
  interventions_ = s.interventions;
  draw(false);
}

void Progress::end_run(double sim_s) {
  done_sim_s_ += sim_s;
  run_sim_s_ = 0;
}

void Progress::clear() {
  if (tty_ && drawn_) {
    std::fprintf(out_, "\r\033[K");
    std::fflush(out_);
    drawn_ = false;
  }
}

void Progress::draw(bool force) {
  const auto now = Clock::now();
  const auto since = now - last_draw_;
  if (!force && since < (tty_ ? std::chrono::milliseconds(250) : std::chrono::milliseconds(10000)))
    return;
  last_draw_ = now;
  const double sim = done_sim_s_ + run_sim_s_;
  const double wall = wall_s();
  const double ratio = wall > 0 ? sim / wall : 0;
  std::string eta = "--";
  if (ratio > 0 && sim > 1) {
    const double left = (total_sim_s_ - sim) / ratio;
    char b[32];
    std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(left) / 60, static_cast<int>(left) % 60);
    eta = b;
  }
  char loss[32] = "--";
  if (have_loss_) std::snprintf(loss, sizeof loss, "%.4f", static_cast<double>(loss_));
  std::fprintf(out_, "%s%s | run %.0f/%.0f s | total %.0f/%.0f s sim | x%.2f | loss %s | int %u | ETA %s%s",
               tty_ ? "\r\033[K" : "", label_.c_str(), run_sim_s_, run_duration_s_, sim,
               total_sim_s_, ratio, loss, interventions_, eta.c_str(), tty_ ? "" : "\n");
  std::fflush(out_);
  drawn_ = tty_;
}

}  // namespace bcnav::tools::experiment
