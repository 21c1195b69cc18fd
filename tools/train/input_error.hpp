// The one error bcnav-train reports as "bad input" (exit code 2): a recording, experiment folder,
// weights file or option the tool cannot use. The message names the file and, where it helps,
// the offset, topic, message or world that was wrong; the command prints it and stops.
#pragma once

#include <stdexcept>

namespace bcnav::tools::train {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace bcnav::tools::train
