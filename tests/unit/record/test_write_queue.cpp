// The recorder's write queue (tools/record/write_queue) with producer threads standing in for
// the DDS listeners, its own writer thread, drain() and channel additions from a third thread
// (as bcnav-record's main loop does): every sample pushed is written intact, in each producer's
// order, or dropped and counted. Label tsan: ThreadSanitizer checks the hand-over and that the
// single-threaded mcap::Writer is only ever used by one thread at a time.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "idl/mcap/mcap.hpp"
#include "tests/support/temp_files.hpp"
#include "tools/record/write_queue.hpp"

namespace bcnav::tools::record {
namespace {

constexpr int kProducers = 3;
constexpr std::uint32_t kSamples = 3000;

std::vector<std::uint8_t> payload(std::uint16_t channel, std::uint32_t seq) {
  std::vector<std::uint8_t> data(1 + (seq * 37u + channel) % 700u);
  for (std::size_t i = 0; i < data.size(); ++i) {
    data[i] = static_cast<std::uint8_t>(channel * 31u + seq * 7u + i);
  }
  return data;
}

struct Pushed {
  std::uint64_t accepted = 0;
  std::uint64_t refused = 0;
};

// Producer p pushes kSamples on its channel, sequence 1..kSamples.
Pushed produce(WriteQueue& q, std::uint16_t channel) {
  Pushed r;
  for (std::uint32_t seq = 1; seq <= kSamples; ++seq) {
    const std::vector<std::uint8_t> data = payload(channel, seq);
    (q.push(channel, seq, seq * 1000ull, seq * 1000ull, data) ? r.accepted : r.refused) += 1;
    if (seq % 64 == 0) std::this_thread::yield();
  }
  return r;
}

struct ReadBack {
  std::uint64_t messages = 0;
  std::uint64_t damaged_payloads = 0;
  std::uint64_t out_of_order = 0;  // per channel, a sequence not after the one before it
  std::map<std::uint16_t, std::uint64_t> per_channel;
  std::size_t damage = 0;
};

ReadBack read_back(const std::string& path) {
  ReadBack r;
  mcap::Reader reader(path);
  std::map<std::uint16_t, std::uint32_t> last;
  reader.read([&](const mcap::MessageView& m) {
    ++r.messages;
    ++r.per_channel[m.channel_id];
    const std::vector<std::uint8_t> want = payload(m.channel_id, m.sequence);
    r.damaged_payloads += !std::equal(m.data.begin(), m.data.end(), want.begin(), want.end());
    r.out_of_order += m.sequence <= last[m.channel_id];
    last[m.channel_id] = m.sequence;
    return true;
  });
  r.damage = reader.damage().size();
  return r;
}

// Producers and the writer thread at once, drain() and new channels from the main thread:
// with room enough nothing is dropped and the file holds every sample.
TEST(WriteQueueStress, ProducersDrainAndNewChannelsTogetherLoseNothing) {
  const std::string path = test::temp_path("write_queue_stress.mcap");
  std::vector<Pushed> pushed(kProducers);
  QueueStats stats;
  std::vector<std::uint16_t> late_channels;
  {
    mcap::WriterOptions options;
    options.compression = mcap::Compression::kLz4;
    options.chunk_bytes = 64 * 1024;
    mcap::Writer writer(path, options);
    const std::uint16_t schema = writer.add_schema("test::Blob", "omgidl", "struct Blob {};");
    for (int p = 0; p < kProducers; ++p) {
      ASSERT_EQ(writer.add_channel(schema, "blob" + std::to_string(p), "cdr"), p + 1);
    }
    WriteQueue queue(writer, 256u << 20);
    std::vector<std::thread> producers;
    for (int p = 0; p < kProducers; ++p) {
      producers.emplace_back(
          [&, p] { pushed[p] = produce(queue, static_cast<std::uint16_t>(p + 1)); });
    }
    // What bcnav-record's main thread does meanwhile: topics appear, chunks are flushed.
    for (int i = 0; i < 20; ++i) {
      late_channels.push_back(queue.with_writer([&](mcap::Writer& w) {
        return w.add_channel(schema, "late" + std::to_string(i), "cdr");
      }));
      queue.drain();
    }
    for (std::thread& t : producers) t.join();
    queue.stop();
    stats = queue.stats();
    writer.close();
  }
  EXPECT_TRUE(stats.error.empty()) << stats.error;
  std::uint64_t accepted = 0;
  for (const Pushed& p : pushed) {
    EXPECT_EQ(p.refused, 0u);
    accepted += p.accepted;
  }
  EXPECT_EQ(accepted, kProducers * std::uint64_t{kSamples});
  EXPECT_EQ(stats.written, accepted);
  EXPECT_EQ(stats.dropped, 0u);
  ASSERT_EQ(late_channels.size(), 20u);
  EXPECT_EQ(late_channels.front(), kProducers + 1);
  EXPECT_EQ(late_channels.back(), kProducers + 20);

  const ReadBack r = read_back(path);
  EXPECT_EQ(r.damage, 0u);
  EXPECT_EQ(r.messages, accepted);
  EXPECT_EQ(r.damaged_payloads, 0u);
  EXPECT_EQ(r.out_of_order, 0u);
  for (int p = 1; p <= kProducers; ++p)
    EXPECT_EQ(r.per_channel.at(static_cast<std::uint16_t>(p)), kSamples);
}

// A bound too small for the producers: samples are dropped, and the counts add up exactly -
// each push refused is a drop, the file holds exactly the samples written, all intact.
TEST(WriteQueueStress, ABoundTooSmallDropsAndCountsEverySampleItRefuses) {
  const std::string path = test::temp_path("write_queue_bounded.mcap");
  constexpr std::uint64_t kBound = 8 * 1024;
  std::vector<Pushed> pushed(kProducers);
  QueueStats stats;
  {
    mcap::WriterOptions options;
    options.chunk_bytes = 16 * 1024;  // zstd
    mcap::Writer writer(path, options);
    const std::uint16_t schema = writer.add_schema("test::Blob", "omgidl", "struct Blob {};");
    for (int p = 0; p < kProducers; ++p)
      writer.add_channel(schema, "blob" + std::to_string(p), "cdr");
    WriteQueue queue(writer, kBound);
    std::vector<std::thread> producers;
    for (int p = 0; p < kProducers; ++p) {
      producers.emplace_back(
          [&, p] { pushed[p] = produce(queue, static_cast<std::uint16_t>(p + 1)); });
    }
    for (std::thread& t : producers) t.join();
    queue.stop();
    stats = queue.stats();
    writer.close();
  }
  EXPECT_TRUE(stats.error.empty()) << stats.error;
  std::uint64_t accepted = 0;
  std::uint64_t refused = 0;
  for (const Pushed& p : pushed) {
    accepted += p.accepted;
    refused += p.refused;
  }
  EXPECT_EQ(accepted + refused, kProducers * std::uint64_t{kSamples});
  EXPECT_EQ(stats.written, accepted);
  EXPECT_EQ(stats.dropped, refused);
  EXPECT_LE(stats.peak_bytes, kBound);

  const ReadBack r = read_back(path);
  EXPECT_EQ(r.damage, 0u);
  EXPECT_EQ(r.messages, stats.written);
  EXPECT_EQ(r.damaged_payloads, 0u);
  EXPECT_EQ(r.out_of_order, 0u);
}

}  // namespace
}  // namespace bcnav::tools::record
