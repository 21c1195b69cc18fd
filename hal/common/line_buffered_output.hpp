// Every long-running bcnav process makes its stdout line-buffered at start. Written to a file
// or a pipe (an experiment's log, a test's), stdout is fully buffered by default: a process
// that is SIGKILLed or crashes loses the end of its log, exactly the lines that say what went
// wrong, and a watcher sees nothing until the buffer fills. One line per write costs a system
// call per status line, nothing on the hot paths (they do not print).
#pragma once

#include <cstdio>

namespace bcnav::hal {

inline void line_buffered_output() {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
}

}  // namespace bcnav::hal
