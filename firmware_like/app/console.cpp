#include "firmware_like/app/console.hpp"

#include <cstdio>

namespace bcnav::fw::app {

void Console::print(const hal::StatusData& s, std::int64_t since_start_ns) {
  std::printf(
      "[bcnav-controller] t=%8.2fs %-11s ticks %llu overruns %llu | train loss %.4f steps %llu | "
      "interventions %u contacts %u%s%s\n",
      static_cast<double>(since_start_ns) * 1e-9, s.mode.data(),
      static_cast<unsigned long long>(s.ticks), static_cast<unsigned long long>(s.overruns),
      static_cast<double>(s.train_loss), static_cast<unsigned long long>(s.train_steps),
      s.interventions, s.contacts, s.failsafe_active ? " | FAILSAFE: " : "",
      s.failsafe_active ? s.failsafe_reason.data() : "");
  std::fflush(stdout);
}

}  // namespace bcnav::fw::app
