#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string_view>
#include <thread>

#include "firmware_like/control/realtime.hpp"

namespace bcnav::fw::control {
namespace {

// mlockall(MCL_FUTURE) and SCHED_FIFO are process-wide side effects: each case runs in a forked
// child so the test binary itself stays unlocked and normally scheduled. The test may or may not
// have the privilege, so it asserts that what enable_realtime() reports is what happened.
template <class F>
int in_child(F&& body) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    // Never return into gtest in the child: it would run the remaining tests there.
    try {
      _exit(body());
    } catch (...) {
      _exit(99);
    }
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

bool sanitized() {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  return true;
#else
  return false;
#endif
}

bool has(const RealtimeResult& r, const char* part) {
  return std::string_view(r.message.data()).find(part) != std::string_view::npos;
}

TEST(Realtime, ResultMatchesTheThreadsScheduling) {
  // The sanitizers reserve terabytes of shadow memory that mlockall would try to lock.
  if (sanitized()) GTEST_SKIP() << "mlockall under a sanitizer";
  const int rc = in_child([] {
    const RealtimeResult r = enable_realtime(10);
    std::fprintf(stderr, "enable_realtime(10): %s\n", r.message.data());
    if (r.message[0] == '\0') return 1;
    const int policy = sched_getscheduler(0);
    if (r.fifo != (policy == SCHED_FIFO)) return 2;
    sched_param p{};
    sched_getparam(0, &p);
    if (r.fifo && (r.priority != 10 || p.sched_priority != 10)) return 3;
    if (r.ok() != (r.fifo && r.memory_locked)) return 4;
    if (!r.fifo && !(has(r, "ulimit -r") || has(r, "failed"))) return 5;
    if (!r.memory_locked && !has(r, "mlockall")) return 6;
    if (r.memory_locked && !has(r, "memory locked")) return 7;
    // Whatever happened, the process can still start threads (MCL_FUTURE locks their stacks).
    // The learner thread: demoted to SCHED_OTHER, nice 10, whatever the loop got.
    int child = 0;
    std::thread learner([&] {
      const RealtimeResult l = lower_thread_priority(10);
      std::fprintf(stderr, "lower_thread_priority(10): %s\n", l.message.data());
      const auto tid = static_cast<id_t>(syscall(SYS_gettid));
      if (!l.ok())
        child = 8;
      else if (sched_getscheduler(0) != SCHED_OTHER)
        child = 9;
      else if (getpriority(PRIO_PROCESS, tid) != 10)
        child = 10;
    });
    learner.join();
    if (child != 0) return child;
    // The loop thread keeps its own scheduling.
    if (r.fifo && sched_getscheduler(0) != SCHED_FIFO) return 11;
    return 0;
  });
  EXPECT_EQ(rc, 0);
}

TEST(Realtime, InvalidPriorityFallsBackWithAMessage) {
  if (sanitized()) GTEST_SKIP() << "mlockall under a sanitizer";
  const int rc = in_child([] {
    const RealtimeResult r = enable_realtime(1000);
    std::fprintf(stderr, "enable_realtime(1000): %s\n", r.message.data());
    if (r.fifo || r.ok()) return 1;
    if (sched_getscheduler(0) != SCHED_OTHER) return 2;
    if (!has(r, "valid 1..99")) return 3;
    if (!has(r, "normal scheduling")) return 4;
    return 0;
  });
  EXPECT_EQ(rc, 0);
}

TEST(Realtime, LowerPriorityWithoutRealtime) {
  // In a thread of this process: the nice value is the thread's own, nothing else changes.
  RealtimeResult r;
  int policy = -1;
  int nice_value = -100;
  std::thread t([&] {
    r = lower_thread_priority(5);
    policy = sched_getscheduler(0);
    nice_value = getpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)));
  });
  t.join();
  EXPECT_EQ(policy, SCHED_OTHER);
  if (r.ok()) {
    EXPECT_EQ(nice_value, 5);
    EXPECT_TRUE(has(r, "nice 5")) << r.message.data();
  } else {
    EXPECT_TRUE(has(r, "failed")) << r.message.data();
  }
}

}  // namespace
}  // namespace bcnav::fw::control
