// The experiment's generated training worlds (--generated-train-worlds N: instead of the
// paper's five; --add-generated-train-worlds N: after them): written to <out>/worlds/ before
// the plan is made, so that the runs, the manifest and the dry run name the files.
#pragma once

#include <string>
#include <vector>

#include "tools/experiment/protocol.hpp"

namespace bcnav::tools::experiment {

// Writes c.generated.count worlds of the set c.generated.seed to c.generated.dir (named
// gen_<seed>_<i>.yaml, as `bcnav-world generate` names them) and puts the files into
// c.train_worlds: instead of the list (mode "replace") or after it ("add"); records them in
// c.generated.files. The worlds keep away from the colours of c.test_worlds (those that load),
// so the test worlds' textures stay novel. Returns one line per world for the terminal. Throws
// std::invalid_argument for a bad mode or count, std::runtime_error when a world cannot be
// generated or written.
std::vector<std::string> generate_train_worlds(Config& c);

}  // namespace bcnav::tools::experiment
