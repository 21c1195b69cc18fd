// --rt: real-time scheduling for the control thread, and a lower priority for the learner.
// Both are called once at start-up of their thread, never per tick.
#pragma once

#include <array>

namespace bcnav::fw::control {

struct RealtimeResult {
  bool memory_locked = false;       // mlockall(MCL_CURRENT | MCL_FUTURE) took effect
  bool fifo = false;                // the calling thread runs SCHED_FIFO
  int priority = 0;                 // its SCHED_FIFO priority (0 when not FIFO)
  int error = 0;                    // errno of the first step that failed, 0 when all succeeded
  std::array<char, 384> message{};  // what happened and, on failure, what to do about it

  bool ok() const { return error == 0; }
};

// Locks all current and future memory (no page faults in the loop) and makes the calling thread
// SCHED_FIFO at `priority`. Each step that the process may not take (EPERM, or ENOMEM from
// mlockall when RLIMIT_MEMLOCK is too small) is reported with how to allow it; the thread then
// keeps its normal scheduling. A failed lock does not prevent SCHED_FIFO, and the reverse.
// Note: threads created afterwards inherit SCHED_FIFO; demote them with lower_thread_priority().
RealtimeResult enable_realtime(int priority);

// For the learner thread: SCHED_OTHER at niceness `nice_value` (default +10), whether or not
// the process runs real time. Why not SCHED_FIFO below the loop: the learner computes without
// pause, and a FIFO thread that never sleeps starves every SCHED_OTHER thread on its core -
// the middleware's receive threads among them - while the loop at SCHED_FIFO preempts a
// SCHED_OTHER learner anyway. Lowering is always permitted, so this only fails on a bad value.
RealtimeResult lower_thread_priority(int nice_value = 10);

}  // namespace bcnav::fw::control
