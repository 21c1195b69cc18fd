// libFuzzer entry point for the MCAP reader: any bytes are read and summarized. The reader may
// refuse the bytes with mcap::Error (empty, not MCAP); anything else - a crash, a sanitizer
// report, another exception, a broken invariant below - is a bug.
//
// Built twice (tests/fuzz/CMakeLists.txt): into test_mcap_reader_fuzz, a gtest that runs it
// over seeded mutations, and with clang into the libFuzzer binary mcap_reader_libfuzzer.
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "idl/mcap/mcap.hpp"

namespace {

// libFuzzer reports an abort with the input that caused it.
void check(bool ok) {
  if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace bcnav::mcap;
  try {
    Reader r(std::vector<std::uint8_t>(data, data + size));
    std::uint64_t delivered = 0;
    std::uint64_t checksum = 0;
    r.read([&](const MessageView& m) {
      // A message is only delivered once its channel is known.
      check(r.channel(m.channel_id) != nullptr);
      for (std::uint8_t b : m.data) checksum += b;  // touches every byte: ASan sees a bad span
      ++delivered;
      return true;
    });
    for (const Damage& d : r.damage()) check(d.offset <= size && !d.what.empty());
    const Summary s = r.summarize();
    // Reading is deterministic: the summary counts what read() delivered.
    check(s.messages == delivered);
    std::uint64_t per_channel = 0;
    for (const ChannelSummary& c : s.channels) per_channel += c.messages;
    check(per_channel == delivered);
    check(!s.finished || s.damage.empty());
    // Keeps the byte loop from being optimised away.
    asm volatile("" : : "r"(checksum));
  } catch (const Error&) {
    // Refused as a whole: fine, as long as it really is not an MCAP file.
    static const std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
    bool magic = size >= 8;
    for (std::size_t i = 0; magic && i < 8; ++i) magic = data[i] == kMagic[i];
    check(!magic);
  }
  return 0;
}
