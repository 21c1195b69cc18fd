// Printing bcnav-bench nn's results: a readable table on stdout, and JSON for --json.
#pragma once

#include <cstdio>
#include <string>

#include "tools/bench/nn/results.hpp"

namespace bcnav::tools::bench {

void print_machine(std::FILE* out, const MachineInfo& m);
void print_runs(std::FILE* out, const BenchResults& r);
void print_peers(std::FILE* out, const BenchResults& r);
// Returns false if the file could not be written.
bool write_json(const std::string& path, const BenchResults& r);

}  // namespace bcnav::tools::bench
