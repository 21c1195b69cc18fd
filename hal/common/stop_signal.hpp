// The host's request to stop: SIGINT or SIGTERM sets one process-wide flag that every bcnav
// process (the controller, the simulation, the tools) polls from its own loop. The handler
// only stores to a lock-free atomic, which is all a signal handler may safely do.
#pragma once

#include <atomic>
#include <csignal>

namespace bcnav::hal {

namespace detail {
inline std::atomic<bool> g_stop_requested{false};
inline std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
extern "C" inline void on_stop_signal(int signo) {
  g_stop_signal.store(signo);
  g_stop_requested.store(true);
}
}  // namespace detail

// Installs the handler for SIGINT and SIGTERM. Call once, from main, before starting threads.
inline void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = detail::on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

inline bool stop_requested() {
  return detail::g_stop_requested.load();
}
// The flag itself, for loops that take a stop flag (sim::Node::run, the controller's wait).
inline std::atomic<bool>& stop_flag() {
  return detail::g_stop_requested;
}
// The signal that asked to stop (SIGINT, SIGTERM), 0 if none.
inline int stop_signal() {
  return detail::g_stop_signal.load();
}
// Tests and tools that drive a stop themselves.
inline void request_stop() {
  detail::g_stop_requested.store(true);
}

}  // namespace bcnav::hal
