#include "tools/experiment/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace bcnav::tools::experiment {

using Clock = std::chrono::steady_clock;

Progress::Progress(double total_sim_s, int total_runs, int lanes, std::FILE* out)
    : out_(out),
      tty_(isatty(fileno(out)) != 0),
      total_sim_s_(total_sim_s),
      total_runs_(total_runs),
      lanes_(static_cast<std::size_t>(std::max(1, lanes))),
      t0_(Clock::now()),
      last_draw_(Clock::now()) {}

double Progress::wall_s() const {
  return std::chrono::duration<double>(Clock::now() - t0_).count();
}

double Progress::sim_done_s() const {
  std::lock_guard lock(mutex_);
  return done_sim_s_;
}

void Progress::start_run(int lane, const PlannedRun& run, int index) {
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
  std::lock_guard lock(mutex_);
  Lane& l = lanes_.at(static_cast<std::size_t>(lane));
  l = Lane{};
  l.active = true;
  l.label = buf;
  l.run_duration_s = e.duration_s;
  draw(true);
}

void Progress::update(int lane, const MonitorSnapshot& s) {
  std::lock_guard lock(mutex_);
  Lane& l = lanes_.at(static_cast<std::size_t>(lane));
  if (s.any_tick) l.run_sim_s = static_cast<double>(s.sim_time_ns) * 1e-9;
  if (s.any_status && s.train_steps > 0) {
    l.loss = s.train_loss;
    l.have_loss = true;
  }
  l.interventions = s.interventions;
  draw(false);
}

void Progress::end_run(int lane, bool done) {
  std::lock_guard lock(mutex_);
  Lane& l = lanes_.at(static_cast<std::size_t>(lane));
  if (done) done_sim_s_ += l.run_duration_s;
  l = Lane{};
}

void Progress::message(const std::string& text) {
  std::lock_guard lock(mutex_);
  clear_locked();
  std::fputs(text.c_str(), stderr);
  std::fflush(stderr);
}

void Progress::clear() {
  std::lock_guard lock(mutex_);
  clear_locked();
}

void Progress::clear_locked() {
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
  double sim = done_sim_s_;
  std::string jobs;
  for (const Lane& l : lanes_) {
    if (!l.active) continue;
    sim += l.run_sim_s;
    char loss[32] = "--";
    if (l.have_loss) std::snprintf(loss, sizeof loss, "%.4f", static_cast<double>(l.loss));
    char b[400];
    std::snprintf(b, sizeof b, "%s%s | run %.0f/%.0f s | loss %s | int %u",
                  jobs.empty() ? "" : " || ", l.label.c_str(), l.run_sim_s, l.run_duration_s, loss,
                  l.interventions);
    jobs += b;
  }
  const double wall = wall_s();
  const double ratio = wall > 0 ? sim / wall : 0;
  std::string eta = "--";
  if (ratio > 0 && sim > 1) {
    const double left = (total_sim_s_ - sim) / ratio;
    char b[32];
    std::snprintf(b, sizeof b, "%dm%02ds", static_cast<int>(left) / 60,
                  static_cast<int>(left) % 60);
    eta = b;
  }
  std::fprintf(out_, "%s%s | total %.0f/%.0f s sim | x%.2f | ETA %s%s", tty_ ? "\r\033[K" : "",
               jobs.c_str(), sim, total_sim_s_, ratio, eta.c_str(), tty_ ? "" : "\n");
  std::fflush(out_);
  drawn_ = tty_;
}

}  // namespace bcnav::tools::experiment
