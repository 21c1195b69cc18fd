// bcnav-train as a function: the options parsed, the command run, errors turned into exit codes.
#include <exception>

#include "tools/train/commands.hpp"
#include "tools/train/input_error.hpp"

namespace bcnav::tools::train {

int train_main(int argc, char** argv, std::FILE* out, std::FILE* err) {
  CommandOptions o;
  int code = 0;
  if (!parse_command(argc, argv, o, code, out, err)) return code;
  const char* name = o.eval ? "bcnav-train eval" : "bcnav-train";
  try {
    return o.eval ? run_eval(o, out, err) : run_train(o, out, err);
  } catch (const InputError& e) {
    std::fprintf(err, "%s: %s\n", name, e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(err, "%s: failed: %s\n", name, e.what());
    return 1;
  }
}

}  // namespace bcnav::tools::train
