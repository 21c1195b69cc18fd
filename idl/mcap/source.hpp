// Random access to the bytes of a recording: a file (read on demand, so a recording larger
// than memory can be scanned) or a buffer in memory (tests, fuzzing).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "idl/mcap/records.hpp"

namespace bcnav::mcap::detail {

class Source {
 public:
  virtual ~Source() = default;
  virtual std::uint64_t size() const = 0;
  // Reads exactly n bytes at offset into out (resized); false if they are not all there.
  virtual bool read(std::uint64_t offset, std::uint64_t n, Bytes& out) = 0;
  const std::string& name() const { return name_; }

 protected:
  std::string name_;
};

// Throws Error: "cannot open F: …", "F is empty", "F is not an MCAP file (magic …)".
std::unique_ptr<Source> open_file(const std::string& path);
std::unique_ptr<Source> from_bytes(std::vector<std::uint8_t> bytes);

}  // namespace bcnav::mcap::detail
