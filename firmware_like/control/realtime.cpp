#include "firmware_like/control/realtime.hpp"

#include <fcntl.h>
#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "firmware_like/control/fixed_text.hpp"

namespace bcnav::fw::control {

namespace {

// Both GNU and XSI strerror_r exist; strerrordesc_np is thread-safe and has no variants.
const char* error_text(int err) {
  const char* s = strerrordesc_np(err);
  return s != nullptr ? s : "unknown error";
}

void limit_text(FixedText& t, int resource, const char* unit_name, std::uint64_t unit) {
  rlimit lim{};
  if (getrlimit(resource, &lim) != 0) return;
  t.str(" (limit ");
  if (lim.rlim_cur == RLIM_INFINITY) {
    t.str("unlimited");
  } else {
    t.num(static_cast<std::uint64_t>(lim.rlim_cur) / unit).str(unit_name);
  }
  t.ch(')');
}

// Room that must stay under RLIMIT_MEMLOCK after mlockall(MCL_FUTURE): every later mapping is
// locked too, and past the limit it fails - a new thread's 8 MiB stack first (pthread_create
// returns EAGAIN), then malloc. 64 MiB covers the learner's and the middleware's threads.
constexpr std::uint64_t kLockHeadroomBytes = 64ull << 20;

bool has_cap_ipc_lock() {
  __user_cap_header_struct header{};
  header.version = _LINUX_CAPABILITY_VERSION_3;
  header.pid = 0;
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3]{};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  return (data[CAP_IPC_LOCK / 32].effective & (1u << (CAP_IPC_LOCK % 32))) != 0;
}

// VmLck of /proc/self/status in bytes, or 0 when it cannot be read. open/read into a fixed
// buffer: no stdio.
std::uint64_t locked_bytes() {
  const int fd = open("/proc/self/status", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char buf[4096];
  const ssize_t n = read(fd, buf, sizeof buf - 1);
  close(fd);
  if (n <= 0) return 0;
  buf[n] = '\0';
  const char* line = std::strstr(buf, "VmLck:");
  if (line == nullptr) return 0;
  return std::strtoull(line + 6, nullptr, 10) * 1024;  // "VmLck:   1234 kB"
}

}  // namespace

RealtimeResult enable_realtime(int priority) {
  RealtimeResult r;
  FixedText t(r.message);

  rlimit memlock{};
  getrlimit(RLIMIT_MEMLOCK, &memlock);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.memory_locked = true;
    const std::uint64_t locked = locked_bytes();
    if (memlock.rlim_cur != RLIM_INFINITY && !has_cap_ipc_lock() &&
        locked + kLockHeadroomBytes > memlock.rlim_cur) {
      // Locked, but so close to the limit that the next thread could not be created: undo.
      munlockall();
      r.memory_locked = false;
      r.error = ENOMEM;
      t.str("mlockall undone: ")
          .num(locked >> 10)
          .str(" KiB locked leaves less than ")
          .num(kLockHeadroomBytes >> 20)
          .str(" MiB of the limit for later thread stacks and allocations");
      limit_text(t, RLIMIT_MEMLOCK, " KiB", 1024);
      t.str(": run as root, grant CAP_IPC_LOCK or raise `ulimit -l` (e.g. unlimited); ");
    } else {
      t.str("memory locked; ");
    }
  } else {
    r.error = errno;
    t.str("mlockall failed: ").str(error_text(r.error));
    if (r.error == ENOMEM || r.error == EPERM) {
      limit_text(t, RLIMIT_MEMLOCK, " KiB", 1024);
      t.str(": run as root, grant CAP_IPC_LOCK or raise `ulimit -l` (e.g. unlimited)");
    }
    t.str("; ");
  }

  const int lo = sched_get_priority_min(SCHED_FIFO);
  const int hi = sched_get_priority_max(SCHED_FIFO);
  int err = 0;
  if (priority < lo || priority > hi) {
    err = EINVAL;
  } else {
    sched_param param{};
    param.sched_priority = priority;
    err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  }
  if (err == 0) {
    r.fifo = true;
    r.priority = priority;
    t.str("SCHED_FIFO priority ").num(std::int64_t{priority});
  } else {
    if (r.error == 0) r.error = err;
    t.str("SCHED_FIFO priority ").num(std::int64_t{priority}).str(" failed: ").str(error_text(err));
    if (err == EINVAL) {
      t.str(" (valid ").num(std::int64_t{lo}).str("..").num(std::int64_t{hi}).ch(')');
    } else if (err == EPERM) {
      limit_text(t, RLIMIT_RTPRIO, "", 1);
      t.str(": run as root, grant CAP_SYS_NICE (setcap cap_sys_nice+ep) or raise `ulimit -r`");
    }
    t.str("; normal scheduling");
  }
  return r;
}

RealtimeResult lower_thread_priority(int nice_value) {
  RealtimeResult r;
  FixedText t(r.message);
  sched_param param{};
  param.sched_priority = 0;
  const int err = pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  if (err != 0) {
    r.error = err;
    t.str("SCHED_OTHER failed: ").str(error_text(err)).str("; ");
  }
  // On Linux the nice value belongs to the thread (its tid), not to the whole process.
  const auto tid = static_cast<id_t>(syscall(SYS_gettid));
  if (setpriority(PRIO_PROCESS, tid, nice_value) != 0) {
    if (r.error == 0) r.error = errno;
    t.str("nice ").num(std::int64_t{nice_value}).str(" failed: ").str(error_text(errno));
    if (errno == EACCES || errno == EPERM) {
      t.str(" (a lower niceness than the current one needs CAP_SYS_NICE)");
    }
  } else {
    t.str("SCHED_OTHER nice ").num(std::int64_t{getpriority(PRIO_PROCESS, tid)});
  }
  return r;
}

}  // namespace bcnav::fw::control
