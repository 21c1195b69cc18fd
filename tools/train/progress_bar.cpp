// The stderr progress line (progress_bar.hpp).
#include "tools/train/progress_bar.hpp"

#include <algorithm>
#include <cmath>

namespace bcnav::tools::train {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof buf, "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buf, sizeof buf, "%lldm%02llds", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%llds", s);
  }
  return buf;
}

std::string ProgressBar::line(int epoch, int epochs, int update, int updates, double running_loss,
                              double eta_s, int width) {
  const int done = updates > 0 ? std::clamp((update * width + updates / 2) / updates, 0, width) : 0;
  std::string bar(static_cast<std::size_t>(done), '#');
  bar.append(static_cast<std::size_t>(width - done), '.');
  char buf[160];
  std::snprintf(buf, sizeof buf, "epoch %d/%d [%s] %d/%d loss %.4f ETA %s", epoch, epochs,
                bar.c_str(), update, updates, running_loss, format_duration(eta_s).c_str());
  return buf;
}

ProgressBar::ProgressBar(std::FILE* out, bool enabled, int epochs, int updates_per_epoch)
    : out_(out),
      enabled_(enabled),
      epochs_(epochs),
      updates_(updates_per_epoch),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(int epoch, int update, double running_loss) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const bool last = update + 1 == updates_;
  if (drawn_ && !last && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done = static_cast<double>(epoch - 1) * updates_ + (update + 1);
  const double total = static_cast<double>(epochs_) * updates_;
  const double eta = done > 0 ? elapsed / done * (total - done) : NAN;
  std::fprintf(out_, "\r%s\x1b[K",
               line(epoch, epochs_, update + 1, updates_, running_loss, eta).c_str());
  std::fflush(out_);
}

void ProgressBar::clear() {
  if (!enabled_ || !drawn_) return;
  std::fprintf(out_, "\r\x1b[K");
  std::fflush(out_);
  drawn_ = false;
}

}  // namespace bcnav::tools::train
