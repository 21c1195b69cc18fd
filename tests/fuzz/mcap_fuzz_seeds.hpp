// Seed recordings for fuzzing the MCAP reader: small valid files of each chunk compression
// written by the project's Writer, and a recording whose writer was killed mid-chunk.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace bcnav::mcap::fuzz {

// Named seeds; `scratch_dir` holds the Writer's temporary files.
std::vector<std::pair<std::string, std::vector<std::uint8_t>>> seeds(
    const std::string& scratch_dir);

}  // namespace bcnav::mcap::fuzz
